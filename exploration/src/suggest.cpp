// The suggest-only call: a ROS-layout occupancy grid into the planner's grid (in the frame of
// the grid's origin), one decision without path planning, the goals back in the map frame.
#include "exploration/suggest.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <utility>

#include "exploration/options.h"
#include "mapper/error.h"
#include "mapper/occupancy_grid.h"
#include "mapper/trajectory_tree.h"

namespace rbpf::exploration {

using mapper::InputError;

namespace {

void CheckCovariance(const Eigen::Matrix3d& c) {
  if (!c.allFinite() || (c - c.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + c.norm()))
    throw InputError("covariance: must be finite and symmetric");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(c);
  if (eig.eigenvalues().minCoeff() < -1e-12 * (1.0 + c.norm()))
    throw InputError("covariance: must be positive semi-definite (an eigenvalue is " +
                     std::to_string(eig.eigenvalues().minCoeff()) + ")");
}

// `robot` itself (the pose the actions are planned from: the strategies simulate them in each
// particle's frame relative to the first), then options.particles - 1 samples of
// N(robot, covariance): robot + V sqrt(L) z, z standard normal (V L V' the covariance's
// eigendecomposition, so a singular covariance samples too).
std::vector<mapper::Pose2> SamplePoses(const mapper::Pose2& robot, const Eigen::Matrix3d& c,
                                       const SuggestOptions& options) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(c);
  const Eigen::Matrix3d a =
      eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<mapper::Pose2> poses = {robot};
  for (int k = 1; k < options.particles; ++k) {
    Eigen::Vector3d z;
    for (int i = 0; i < 3; ++i) z[i] = normal(rng);
    const Eigen::Vector3d d = a * z;
    poses.push_back(
        {robot.x + d.x(), robot.y + d.y(), mapper::NormalizeAngle(robot.theta + d.z())});
  }
  return poses;
}

}  // namespace

mapper::OccupancyGrid GridOf(const MapMessage& map, const Eigen::Vector2i& cell_offset) {
  if (map.width <= 0 || map.height <= 0 || map.width > 100000 || map.height > 100000)
    throw InputError("map: width and height must be 1..100000, got " + std::to_string(map.width) +
                     " x " + std::to_string(map.height));
  if (!(map.resolution > 0.0) || !std::isfinite(map.resolution))
    throw InputError("map: resolution must be a positive number of metres");
  const size_t cells = static_cast<size_t>(map.width) * static_cast<size_t>(map.height);
  if (map.data.size() != cells)
    throw InputError("map: " + std::to_string(map.data.size()) + " cells for " +
                     std::to_string(map.width) + " x " + std::to_string(map.height));
  std::vector<float> p(cells);
  for (size_t k = 0; k < cells; ++k) {
    const int v = map.data[k];
    if (v < -1 || v > 100)
      throw InputError("map: cell " + std::to_string(k) + " is " + std::to_string(v) +
                       ", not -1 (unknown) or 0..100");
    p[k] = v < 0 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(v) / 100.0f;
  }
  mapper::GridParams params;
  params.resolution_m = map.resolution;
  mapper::OccupancyGrid grid(params);
  grid.SetProbabilities(cell_offset.array(), map.width, map.height, p);
  return grid;
}

Suggestion Suggest(const MapMessage& map, const mapper::Pose2& robot,
                   const SuggestOptions& options) {
  mapper::OccupancyGrid grid = GridOf(map);
  const bool ig = options.strategy == "ig" || options.strategy == "ig-map";
  if (ig && (options.sensor.angles_rad.empty() || !(options.sensor.max_range_m > 0.0)))
    throw InputError(
        "strategy '" + options.strategy +
        "' needs the laser: SuggestOptions::sensor (beam angles and a positive range)");
  if (options.covariance) CheckCovariance(*options.covariance);
  if (options.covariance && (options.particles < 1 || options.particles > 10000))
    throw InputError("particles must be 1..10000, got " + std::to_string(options.particles));
  ExplorerOptions explorer;
  explorer.strategy = options.strategy;
  explorer.planner = options.planner;
  explorer.ig = options.ig;
  std::unique_ptr<Strategy> strategy = MakeStrategy(explorer);  // InputError for an unknown one

  ExplorationPlanner planner(options.planner, std::move(strategy));
  // The planner works in the grid's frame: its origin at the lower-left corner of cell (0, 0).
  const mapper::Pose2 map_T_grid = map.origin;
  const mapper::Pose2 robot_in_grid = map_T_grid.inverse() * robot;
  if (!ig) {
    const Decision d = planner.Decide(grid, robot_in_grid, /*plan_path=*/false);
    return SuggestionOf(d, map_T_grid, options.max_goals);
  }
  // The information-gain strategies weigh a cloud of poses on the map: the pose alone, or samples
  // of its Gaussian, each a one-node trajectory with the map as its own.
  std::vector<mapper::Pose2> poses = {robot};
  if (options.covariance) poses = SamplePoses(robot, *options.covariance, options);
  std::vector<std::shared_ptr<const mapper::TrajectoryNode>> nodes;
  FilterState filter;
  filter.sensor = options.sensor;
  const mapper::MapperOptions likelihood = LoadExplorationMapperOptions("", {});
  filter.mapper = &likelihood;
  for (const mapper::Pose2& pose : poses) {
    const mapper::Pose2 in_grid = map_T_grid.inverse() * pose;
    nodes.push_back(std::make_shared<const mapper::TrajectoryNode>(in_grid, 0, nullptr));
    filter.particles.push_back(
        {&grid, 1.0 / static_cast<double>(poses.size()), in_grid, nodes.back().get()});
  }
  const Decision d = planner.Decide(grid, robot_in_grid, /*plan_path=*/true, &filter);
  return SuggestionOf(d, map_T_grid, options.max_goals);
}

Suggestion SuggestionOf(const Decision& d, const mapper::Pose2& map_T_grid, size_t max_goals) {
  Suggestion s;
  s.status = ToString(d.status);
  s.frontiers = d.frontiers;
  for (const RankedCandidate& r : d.ranked) {
    if (!r.usable()) continue;
    if (s.goals.size() >= max_goals) break;
    SuggestedGoal g;
    g.goal = map_T_grid * r.candidate.goal;
    g.type = ToString(r.candidate.type);
    g.score = r.candidate.score;
    g.path_m = r.candidate.path_m;
    g.terms = r.candidate.terms;
    s.goals.push_back(std::move(g));
  }
  if (s.goals.empty()) {
    if (d.status == DecisionStatus::kComplete)
      s.reason = d.frontiers == 0 ? "no frontier on the map" : "no frontier of useful size left";
    else if (!d.placed)
      s.reason = "no traversable cell near the robot to plan from";
    else
      s.reason = std::to_string(d.frontiers) + " frontiers, none reachable from the robot";
  }
  return s;
}

}  // namespace rbpf::exploration
