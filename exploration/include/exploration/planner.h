#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "exploration/frontier.h"
#include "exploration/navigation_grid.h"
#include "exploration/path_planner.h"
#include "exploration/strategy.h"
#include "mapper/occupancy_grid.h"

namespace rbpf::exploration {

enum class DecisionStatus { kGoal, kComplete, kNoReachableGoal };
const char* ToString(DecisionStatus s);

// Why a ranked candidate was not taken.
enum class Rejection {
  kNone,        // usable (taken, or ranked below the one taken)
  kSetAside,    // a goal near it was set aside (set_aside_why says why that goal ended)
  kNoExactPath  // OMPL found no exact path to it
};

// A candidate as ranked, and what became of it.
struct RankedCandidate {
  Candidate candidate;
  Rejection rejected = Rejection::kNone;
  std::string set_aside_why;  // with kSetAside: how the goal set aside ended ("aborted-stuck", ...)
  bool usable() const { return rejected == Rejection::kNone; }
  // As decisions.jsonl writes it: "" (usable), "set-aside: <why>", "no-exact-path".
  std::string RejectionText() const;
};

// The answer to "where next?".
struct Decision {
  DecisionStatus status = DecisionStatus::kComplete;
  std::vector<RankedCandidate> ranked;  // best score first
  int chosen = -1;                      // index into ranked, -1 if none
  std::vector<Eigen::Vector2d> path;    // OMPL path of the chosen one (robot -> goal)
  size_t frontiers = 0, reachable_frontiers = 0;
  // Frontiers left unreachable only because every goal that serves them was tried and set aside
  // (it failed, or was reached without resolving the frontier: a slot the laser cannot see
  // into, a gap in a wall) while the map around it has not changed.
  size_t frontiers_tried = 0;
  // A traversable cell near the robot to plan from, not boxed in there by what the sensors see
  // (the map alone would let the robot reach a frontier the costmap with them does not), and
  // not cut off from where it has been (see cut_off).
  bool placed = true;
  // Most of the places the robot has been (the path of the particle whose map was given, else
  // its positions at earlier decisions) are unreachable from where it is:
  // it drove from there, so the costmap is what shuts it in (a gap between furniture and a
  // wall that the inflation closes, walls the map shows twice where it stands). Checked only
  // when no goal was found; such a decision says nothing about what is left to explore.
  bool cut_off = false;
  double seconds = 0.0;  // wall time of the decision
  const Candidate* best() const {
    return chosen >= 0 ? &ranked[static_cast<size_t>(chosen)].candidate : nullptr;
  }
};

struct PlannerConfig {
  double robot_radius_m = 0.18;
  double safety_margin_m = 0.15;       // extra inflation for planning
  double obstacle_clearance_m = 0.21;  // cells closer to what the sensors see are blocked
  FrontierOptions frontier;
  PathPlannerOptions path;
  int path_attempts = 30;           // candidates tried in rank order before giving up
  double set_aside_window_m = 1.0;  // a set-aside goal returns when this window around it changes
};

// The decision layer a robot's own goal planner can call: given the filter's map and pose,
// returns ranked candidates with their paths and a status. It keeps the goals set aside after
// failures (no exact path, blocked, stuck); such a goal is skipped while the map within
// set_aside_window_m of it is unchanged (its count of known cells changed by fewer than 20) and
// comes back when it changes, so a goal is never banned forever.
class ExplorationPlanner {
 public:
  ExplorationPlanner(const PlannerConfig& config, std::unique_ptr<Strategy> strategy);

  // plan_path = false: rank only (no OMPL path; the loop's check between decisions), and the
  // information-gain strategies skip their gains and rank by path length. `filter`: the
  // particles and the sensor, for the information-gain strategies (the frontier strategies
  // ignore it).
  Decision Decide(const mapper::OccupancyGrid& map, const Pose2& robot, bool plan_path = true,
                  const FilterState* filter = nullptr);

  // What the robot's sensors see now (map frame, e.g. the last scans' endpoints at the current
  // pose estimate): obstacles of the next decisions' costmap besides the map's occupied cells.
  void SetObstacles(std::vector<Eigen::Vector2d> map_points) { obstacles_ = std::move(map_points); }

  // Sets a goal aside (after it failed), with the map of the last decision as its reference.
  void SetAside(const Eigen::Vector2d& goal, const std::string& why);
  size_t set_aside_count() const { return set_aside_.size(); }
  // Brings back every goal set aside after a failure (all but those reached without resolving
  // their frontier), whether or not the map around it changed; returns how many.
  size_t ForgetFailures();

  const Strategy& strategy() const { return *strategy_; }
  const PlannerConfig& config() const { return config_; }
  // The last decision's map, costmap and frontiers (valid until the next Decide).
  const MapSnapshot& snapshot() const { return snapshot_; }
  const Costmap& costmap() const { return costmap_; }
  const std::vector<Frontier>& frontiers() const { return frontiers_; }

 private:
  long KnownAround(const Eigen::Vector2d& p) const;
  struct SetAsideGoal {
    Eigen::Vector2d goal;
    long known;
    std::string why;
  };

  PlannerConfig config_;
  std::unique_ptr<Strategy> strategy_;
  MapSnapshot snapshot_;
  Costmap costmap_;
  std::vector<Frontier> frontiers_;
  std::vector<SetAsideGoal> set_aside_;
  std::vector<Eigen::Vector2d> obstacles_;
  // Robot positions at the decisions, >= 1 m apart (the last 2000-4000).
  std::vector<Eigen::Vector2d> visited_;
  std::uint32_t decisions_ = 0;
};

}  // namespace rbpf::exploration
