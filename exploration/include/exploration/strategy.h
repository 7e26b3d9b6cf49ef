#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "exploration/entropy.h"
#include "exploration/frontier.h"
#include "mapper/laser_scan.h"
#include "mapper/options.h"

namespace rbpf::exploration {

// What a candidate action is for (Stachniss et al., RSS 2005): exploring a frontier, closing a
// loop, or revisiting a known place.
enum class CandidateType { kFrontier, kLoopClosing, kRevisit };
const char* ToString(CandidateType t);  // "frontier", "loop-closing", "revisit"

// One candidate action: where to go, what it costs, and the terms of the strategy's score.
struct Candidate {
  CandidateType type = CandidateType::kFrontier;
  int frontier = -1;  // index into the decision's frontiers
  Eigen::Vector2i goal_cell{-1, -1};
  Pose2 goal;           // goal pose (heading: into the unknown)
  double path_m = 0.0;  // exact path length from the robot (wavefront)
  double score = 0.0;   // larger is better
  // The strategy's terms as logged in decisions.jsonl (name, value), in its order.
  std::vector<std::pair<std::string, double>> terms;
  // The expected map information gain [bits] where the strategy predicts one (NaN otherwise):
  // the loop compares it with the realized drop of the map entropy.
  double predicted_map_gain_bits = std::numeric_limits<double>::quiet_NaN();
};

// A candidate at a goal cell of `map`: goal at the cell centre with `heading`, path cost `cost`.
Candidate CandidateAt(const MapSnapshot& map, CandidateType type, int frontier,
                      const Eigen::Vector2i& cell, double heading, double cost);

// The laser as the planner models it for simulated observations.
struct SensorModel {
  std::vector<double> angles_rad;  // beam directions in the robot frame
  double max_range_m = 8.0;
};
// The laser of `scan` as the strategies simulate it: its beam directions, and its range capped
// at the filter's usable range (that range alone when the scan states none).
SensorModel SensorOf(const mapper::LaserScan& scan, double max_usable_range_m);

// The filter as the information-gain strategies see it: every particle (map, weight, pose, path)
// and the sensor. The frontier strategies need only the best map.
struct FilterState {
  std::vector<ParticleView> particles;
  SensorModel sensor;
  const mapper::MapperOptions* mapper = nullptr;  // its likelihood model (ig's trajectory term)
};

// What a strategy sees when it ranks.
struct DecisionInput {
  const MapSnapshot* map = nullptr;
  const Costmap* costmap = nullptr;
  const Wavefront* wavefront = nullptr;
  const std::vector<Frontier>* frontiers = nullptr;
  Pose2 robot;
  const FilterState* filter = nullptr;  // null: best map only
  bool ranking_only = false;            // a check between decisions: the cheap tier suffices
};

// A way to choose among exploration goals. The information-gain planner implements it too.
class Strategy {
 public:
  virtual ~Strategy() = default;
  virtual std::string name() const = 0;
  // One candidate per reachable frontier (or other action), with its score.
  virtual std::vector<Candidate> Candidates(const DecisionInput& input) const = 0;
  // How long the robot may make no progress toward a goal before it is given up [s].
  virtual double progress_timeout_s() const = 0;
  // Whether a clearly better candidate between decisions replaces the current goal. The
  // information-gain strategies execute the chosen action (Stachniss et al. 2005): the gain of a
  // goal falls as the robot approaches it and sees its surroundings on the way, so comparing it
  // with untouched goals would preempt every goal before it is reached.
  virtual bool preempts() const { return true; }
};

// Yamauchi 1997: the nearest frontier by path distance (score = -path length).
std::unique_ptr<Strategy> MakeFrontierStrategy(double progress_timeout_s);

// explore_lite (m-explore, Hörner 2016), its published cost with its defaults:
// cost = potential_scale * min_distance * resolution - gain_scale * size_cells * resolution,
// where min_distance is the straight-line distance from the robot to the frontier's nearest cell
// (in metres; explore_lite multiplies it by the resolution once more, and so do we, as
// published), size_cells the cluster's cell count; the lowest cost wins (score = -cost); the goal
// is the frontier's centroid, here the reachable cell nearest to it.
struct ExploreLiteParams {
  double potential_scale = 1e-3, gain_scale = 1.0, progress_timeout_s = 30.0;
};
std::unique_ptr<Strategy> MakeExploreLiteStrategy(const ExploreLiteParams& params);

}  // namespace rbpf::exploration
