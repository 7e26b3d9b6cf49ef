#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "exploration/frontier.h"

namespace rbpf::exploration {

// One candidate action: where to go, what it costs, and the terms of the strategy's score.
struct Candidate {
  std::string type = "frontier";
  int frontier = -1;  // index into the decision's frontiers
  Eigen::Vector2i goal_cell{-1, -1};
  Pose2 goal;           // goal pose (heading: into the unknown)
  double path_m = 0.0;  // exact path length from the robot (wavefront)
  double score = 0.0;   // larger is better
  std::vector<std::pair<std::string, double>> terms;
};

// What a strategy sees when it ranks.
struct DecisionInput {
  const MapSnapshot* map = nullptr;
  const Costmap* costmap = nullptr;
  const Wavefront* wavefront = nullptr;
  const std::vector<Frontier>* frontiers = nullptr;
  Pose2 robot;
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
