// The suggest-only call: a ROS-layout occupancy grid into the planner's grid (in the frame of
// the grid's origin), one decision without path planning, the goals back in the map frame.
#include "exploration/suggest.h"

#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include "exploration/options.h"
#include "mapper/error.h"
#include "mapper/occupancy_grid.h"

namespace rbpf::exploration {

using mapper::InputError;

Suggestion Suggest(const MapMessage& map, const mapper::Pose2& robot,
                   const SuggestOptions& options) {
  if (map.width <= 0 || map.height <= 0 || map.width > 100000 || map.height > 100000)
    throw InputError("map: width and height must be 1..100000, got " + std::to_string(map.width) +
                     " x " + std::to_string(map.height));
  if (!(map.resolution > 0.0) || !std::isfinite(map.resolution))
    throw InputError("map: resolution must be a positive number of metres");
  const size_t cells = static_cast<size_t>(map.width) * static_cast<size_t>(map.height);
  if (map.data.size() != cells)
    throw InputError("map: " + std::to_string(map.data.size()) + " cells for " +
                     std::to_string(map.width) + " x " + std::to_string(map.height));
  if (options.strategy == "ig" || options.strategy == "ig-map")
    throw InputError("strategy '" + options.strategy +
                     "' needs the filter's particles; Suggest takes a map alone: use frontier "
                     "or explore-lite, or StreamingExplorer with the scans");
  ExplorerOptions explorer;
  explorer.strategy = options.strategy;
  explorer.planner = options.planner;
  std::unique_ptr<Strategy> strategy = MakeStrategy(explorer);  // InputError for an unknown one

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
  grid.SetProbabilities({0, 0}, map.width, map.height, p);

  ExplorationPlanner planner(options.planner, std::move(strategy));
  // The planner works in the grid's frame: its origin at the lower-left corner of cell (0, 0).
  const mapper::Pose2 map_T_grid = map.origin;
  const Decision d = planner.Decide(grid, map_T_grid.inverse() * robot, /*plan_path=*/false);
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
