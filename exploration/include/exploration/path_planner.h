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
  // With a guide path (the wavefront's shortest grid path to the goal): OMPL first plans among
  // the states within this distance of it, so that the path takes the guide's way around the
  // obstacles; a tree grown over the whole map takes the first way it connects, which on a map
  // with loops is often the long way round (a shortcut cannot change the way round). Then, if
  // that fails, anywhere. 0: anywhere only.
  double guide_tube_m = 1.0;
};

// Plans the path the robot drives with OMPL (RRT-Connect, Kuffner & LaValle, ICRA 2000) in the
// plane, valid on safe cells (then, if that fails, on tight cells too), motions checked every
// half cell. Only exact
// solutions are accepted (OMPL also reports approximate ones as success). The solution is
// interpolated every two cells and shortened by taking, from each state, the farthest later
// state in straight-line sight
// (checked exactly: SegmentFree). Seeded per call (the planner's and the sampler's RNG), so
// a plan depends only on its inputs, never on what was planned before in the process.
// `guide`: see PathPlannerOptions::guide_tube_m (empty: none).
// Returns the polyline from `start` to `goal`, or nullopt.
std::optional<std::vector<Eigen::Vector2d>> PlanPath(
    const Costmap& costmap, const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
    const PathPlannerOptions& options, const std::vector<Eigen::Vector2d>& guide = {});

// Whether the straight segment a-b stays on safe (or, with tight_ok, passable) cells: every cell
// it passes through is checked (an exact grid traversal, finer than any sampling).
bool SegmentFree(const Costmap& costmap, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                 bool tight_ok = false);

}  // namespace rbpf::exploration
