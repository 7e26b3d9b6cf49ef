#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "exploration/navigation_grid.h"

namespace rbpf::exploration {

// A frontier (Yamauchi, "A frontier-based approach for autonomous exploration", CIRA 1997):
// an 8-connected cluster of known free cells with an unknown 4-neighbour.
struct Frontier {
  std::vector<Eigen::Vector2i> cells;
  double size_m = 0.0;                 // cells * resolution
  Eigen::Vector2d centroid{0.0, 0.0};  // mean of the cell centres
  double heading = 0.0;                // mean direction from the cells into the unknown
  double min_distance_m = 0.0;         // straight-line distance from the robot to the nearest cell
  // Goals: traversable cells reachable from the robot within `reach` of a cluster cell; the one
  // with the shortest path, and the one nearest the centroid. (-1, -1) if there is none.
  Eigen::Vector2i nearest_goal{-1, -1}, centroid_goal{-1, -1};
  double nearest_cost_m = std::numeric_limits<double>::infinity();
  double centroid_cost_m = std::numeric_limits<double>::infinity();
  bool reachable() const { return nearest_goal.x() >= 0; }
};

struct FrontierOptions {
  double min_size_m = 0.5;  // smaller clusters are ignored (explore_lite's min_frontier_size)
  // A goal may be this far beyond the inflation (radius + margin) from the frontier cell it serves: the robot
  // must physically get to the frontier, so unknown space seen through a gap narrower than the
  // robot does not count as reachable.
  double reach_extra_m = 0.1;
};

// All frontier cells of `map` (for tests: the brute-force definition).
std::vector<Eigen::Vector2i> FrontierCells(const MapSnapshot& map);

// Clusters, sizes, goals and costs; clusters below min_size_m are dropped. Sorted by the
// position of their first cell (deterministic).
std::vector<Frontier> FindFrontiers(const Wavefront& wavefront, const Eigen::Vector2d& robot,
                                    const FrontierOptions& options);

}  // namespace rbpf::exploration
