#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "exploration/entropy.h"
#include "exploration/goal_supervisor.h"
#include "exploration/information_gain.h"
#include "exploration/options.h"
#include "exploration/planner.h"
#include "loop/run_record.h"
#include "mapper/consistency.h"
#include "mapper/options.h"
#include "mapper/rbpf.h"
#include "mapper/settings.h"
#include "sim/carmen_writer.h"
#include "sim/metrics.h"
#include "sim/simulator.h"
#include "sim/world.h"

// The simulated exploration loop: the decision library (exploration/) driving the simulator
// (sim/) through SimNavigation, and the run's record.
namespace rbpf::loop {

using exploration::Decision;
using exploration::ExplorerOptions;
using exploration::Termination;

struct CoverageMilestone {
  double coverage = 0.0;
  double distance_m = -1.0, time_s = -1.0;  // -1: not reached
};

struct ExplorationResult {
  Termination termination = Termination::kBudget;  // set when the run ends
  // At the end: frontiers left on the best particle's map, and how many of them were tried
  // (every goal serving them set aside; `complete` then means "nothing left untried").
  std::size_t frontiers_left = 0, frontiers_tried = 0;
  double coverage = 0.0, distance_m = 0.0, time_s = 0.0;
  long decisions = 0, collisions = 0;
  long escapes = 0;  // escapes (SimNavigation's ContactRecovery) run
  // Spearman rank correlation of the executed goals' predicted map gain with the drop of the
  // weighted map entropy while each was pursued (NaN when fewer than 3 goals had a prediction).
  double gain_rank_correlation = 0.0;
  std::size_t gain_pairs = 0;
  double ate_rmse_m = 0.0, map_accuracy = 0.0, map_entropy_bits = 0.0;
  double map_entropy_bits_per_m2 = 0.0, trajectory_entropy_bits = 0.0, joint_entropy_bits = 0.0;
  double decision_time_p50_s = 0.0, decision_time_p95_s = 0.0, wall_s = 0.0;
  // The filter's stated pose uncertainty against its real error at every mapper update
  // (RbpfSlam::PoseEstimate against the true pose, mapper/consistency.h).
  mapper::ConsistencyReport consistency;
  std::vector<CoverageMilestone> milestones;  // 0.90, 0.95, 0.99
  std::uint64_t seed = 0;
  std::string strategy;
};

struct ProgressInfo {
  // fraction: of the budget used (distance or simulated time, whichever is further along); a run
  // that completes stops before it is used up, so the time left it implies is an upper bound.
  double coverage, distance_m, time_s, fraction;
  Pose2 goal;
  bool has_goal;
};

// One exploration run in the simulator: the robot starts with an empty map at the world's start
// pose; every scan goes to the RBPF; the strategy picks goals on the best particle's map; the
// follower drives the OMPL path on the estimated pose (best particle at the last update, chained
// with odometry since); the goal is replaced when reached, when it fails (set aside), when its
// frontier is gone, or when a clearly better goal appears (hysteresis); the run stops with an
// explicit reason. Everything is driven by the seed: the same seed gives the same run.
class ExplorationRun {
 public:
  ExplorationRun(const sim::World& world, const mapper::MapperOptions& mapper,
                 const ExplorerOptions& options, std::uint64_t seed);
  ~ExplorationRun();

  // With a frames directory, one PNG per decision is written there: the map as the planner saw
  // it, every candidate (grey, set-aside ones red), the chosen goal and its path (blue).
  void SetFramesDir(const std::string& dir) { frames_dir_ = dir; }
  // Records the sensor stream as a CARMEN log (ODOM, FLASER or ROBOTLASER1, TRUEPOS) that
  // Write() saves as log.clf with truth.txt beside it: rbpf-slam replays the run's data with
  // other mapper parameters, rbpf-eval scores it. `header`: comment lines for the log.
  void RecordLog(const std::vector<std::string>& header);

  // A flag another thread or a signal handler sets to end the run where it is (termination
  // `interrupted`); the results so far can then be written as usual.
  void SetStopFlag(const std::atomic<bool>* stop) { stop_ = stop; }

  ExplorationResult Run(const std::function<void(const ProgressInfo&)>& progress = nullptr);

  // Writes summary.json, entropy.csv, consistency.csv, decisions.jsonl, map.pgm + map.yaml,
  // final.png into dir, and entropy.png and nees.png when gnuplot is installed (returns false
  // when it is not).
  bool Write(const std::string& dir, const ExplorationResult& result) const;

  const mapper::RbpfSlam& slam() const { return *slam_; }
  const std::string& decisions_jsonl() const { return record_.decisions_jsonl(); }
  const std::string& entropy_csv() const { return record_.entropy_csv(); }

 private:
  void LogDecision(const Decision& d, const std::string& reason, const Pose2& robot, long number);
  void WriteFrame(const Decision& d, const Pose2& robot, long number) const;
  void RecordUpdate(const sim::SimScan& scan);
  std::vector<Pose2> BestPath() const;  // the best particle's path, one pose per update
  // That path and the truth at the same updates: the last k of each, k the shorter's length.
  struct PathPairs {
    std::vector<Pose2> truth, estimate;
    std::vector<double> times_s;  // simulated time of each pair's update
  };
  PathPairs BestPathWithTruth() const;
  // Its ATE against the truth at the updates, and the alignment of that ATE (the estimated
  // map's frame in the world, in which coverage and map accuracy are scored).
  struct PathFit {
    double ate_rmse_m = 0.0;
    Pose2 world_T_map;
  };
  PathFit BestPathFit() const;

  const sim::World& world_;
  ExplorerOptions options_;
  std::uint64_t seed_;
  std::unique_ptr<sim::Simulator> sim_;
  std::unique_ptr<mapper::RbpfSlam> slam_;
  std::unique_ptr<exploration::ExplorationPlanner> planner_;
  sim::ReachableArea reachable_;
  mapper::CellBox region_;
  RunRecord record_;
  std::vector<Pose2> truth_at_update_, true_path_;
  // Simulated time of each mapper update [s], one per entry of truth_at_update_.
  std::vector<double> update_times_;
  exploration::FilterUncertainty last_uncertainty_;
  mapper::ConsistencyTrack consistency_;
  std::string frames_dir_;
  const std::atomic<bool>* stop_ = nullptr;
  std::unique_ptr<sim::CarmenLogWriter> log_;
  double last_coverage_ = 0.0;
};

}  // namespace rbpf::loop
