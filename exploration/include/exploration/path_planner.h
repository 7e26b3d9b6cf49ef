#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "exploration/navigation_grid.h"

namespace rbpf::exploration {

struct PathPlannerOptions {
  unsigned int max_iterations = 20000;  // RRT-Connect iterations before giving up
  std::uint32_t seed = 1;
};

// Plans the path the robot drives with OMPL (RRT-Connect, Kuffner & LaValle, ICRA 2000) in the
// plane, valid where the costmap is traversable, motions checked every half cell. Only exact
// solutions are accepted (OMPL also reports approximate ones as success). The solution is
// shortened by taking, from each vertex, the farthest later vertex in straight-line sight
// (checked at half-cell resolution). Seeded per call (the planner's and the sampler's RNG), so
// a plan depends only on its inputs, never on what was planned before in the process.
// Returns the polyline from `start` to `goal`, or nullopt.
std::optional<std::vector<Eigen::Vector2d>> PlanPath(const Costmap& costmap,
                                                     const Eigen::Vector2d& start,
                                                     const Eigen::Vector2d& goal,
                                                     const PathPlannerOptions& options);

// Whether the straight segment a-b stays on traversable cells, sampled every half cell.
bool SegmentFree(const Costmap& costmap, const Eigen::Vector2d& a, const Eigen::Vector2d& b);

}  // namespace rbpf::exploration
