#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "exploration/navigation_grid.h"

namespace rbpf::exploration {

// A frontier (Yamauchi, "A frontier-based approach for autonomous exploration", CIRA 1997):
// a cluster of known free cells with an unknown 4-neighbour. Cells closer than cluster_gap_m
// (Chebyshev) belong to the same cluster: far from the robot the free space of a scan is a comb
// of single rays whose tips are not 8-connected, and as 8-connected clusters each tip would fall
// below the minimum size, hiding the frontier at the end of every long corridor.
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
  bool goals_set_aside = false;  // it had goal cells, but all of them were excluded
  bool reachable() const { return nearest_goal.x() >= 0; }
  // Unreachable only because every goal serving it was set aside (tried).
  bool tried() const { return goals_set_aside && !reachable(); }
};

struct FrontierOptions {
  double min_size_m = 0.5;  // smaller clusters are ignored (explore_lite's min_frontier_size)
  // A goal may be this far beyond the inflation (radius + margin) from the frontier cell it serves:
  // the robot must physically get to the frontier, so unknown space seen through a gap narrower
  // than the robot does not count as reachable.
  double reach_extra_m = 0.1;
  double cluster_gap_m = 0.15;
  // Unknown regions smaller than this are holes (unseen cells between rays, the inside of
  // furniture), not unexplored space: their borders are no frontier [m^2].
  double min_unknown_area_m2 = 0.25;
};

// All frontier cells of `map`, by definition (no hole filter): for tests.
std::vector<Eigen::Vector2i> FrontierCells(const MapSnapshot& map);

// Clusters, sizes, goals and costs; clusters below min_size_m are dropped. Sorted by the
// position of their first cell (deterministic).
// Goal cells within 0.5 m of an `excluded` point (goals set aside) are not used.
std::vector<Frontier> FindFrontiers(const Wavefront& wavefront, const Eigen::Vector2d& robot,
                                    const FrontierOptions& options,
                                    const std::vector<Eigen::Vector2d>& excluded = {});

}  // namespace rbpf::exploration
