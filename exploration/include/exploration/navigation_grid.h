#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

#include "mapper/occupancy_grid.h"
#include "mapper/pose2.h"

namespace rbpf::exploration {

using mapper::Pose2;

enum class CellState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

// A dense copy of (part of) an estimated map, in three states: a cell is known when it was
// observed and |p - 0.5| >= knownThreshold (sim/metrics.h uses the same rule); known cells are
// free (p < 0.5) or occupied. Cell (c, r) covers origin + [c, c+1) x [r, r+1) * resolution.
struct MapSnapshot {
  int width = 0, height = 0;
  double resolution = 0.05;
  Eigen::Vector2d origin{0.0, 0.0};
  std::vector<CellState> state;

  bool Inside(int c, int r) const { return c >= 0 && r >= 0 && c < width && r < height; }
  size_t Index(int c, int r) const {
    return static_cast<size_t>(r) * static_cast<size_t>(width) + static_cast<size_t>(c);
  }
  CellState At(int c, int r) const {
    return Inside(c, r) ? state[Index(c, r)] : CellState::kUnknown;
  }
  Eigen::Vector2i CellOf(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::floor((p.x() - origin.x()) / resolution)),
            static_cast<int>(std::floor((p.y() - origin.y()) / resolution))};
  }
  Eigen::Vector2d Center(int c, int r) const {
    return origin + Eigen::Vector2d((c + 0.5) * resolution, (r + 0.5) * resolution);
  }
};

// Squared distance [cells^2] from every cell's centre to the centre of the nearest cell that
// holds one of `points` (map frame); empty when none lies on the map.
std::vector<float> SquaredCellDistanceTo(const MapSnapshot& map,
                                         const std::vector<Eigen::Vector2d>& points);

// The observed part of `grid` plus `margin` cells of unknown around it.
MapSnapshot SnapshotOf(const mapper::OccupancyGrid& grid, int margin = 3,
                       double known_threshold = mapper::kKnownThreshold);

// Where the robot's centre may be, in two tiers: a cell is safe when it is known free and its
// centre is at least radius + margin + half a cell from every occupied cell centre (the map
// inflated by the robot radius and a safety margin for pose error and path following), tight
// when it clears only radius + margin/2 + half a cell. Paths prefer safe cells (tight ones cost
// tight_penalty times their length), so the robot still gets out of, and through, places where
// only the robot itself fits. Unknown cells are never traversable: paths run through known free
// space only. `obstacles` (map frame) are what the sensors see now, the obstacle layer of a
// ROS/nav2 costmap: a cell whose centre is closer than `obstacle_clearance_m` to one (to the
// centre of its cell) is blocked too, so that a path is not planned through a wall the map or
// the pose estimate has a few centimetres off. They only block where the robot could not pass
// them (the follower keeps that clearance from the scans' hits); the tiers and `clearance_m`
// stay the map's, so the noise of single hits does not close a door the map holds open.
struct Costmap {
  const MapSnapshot* map = nullptr;
  double radius_m = 0.18, margin_m = 0.0;
  double tight_penalty = 4.0;
  std::vector<std::uint8_t> level;  // 0 blocked, 1 tight, 2 safe
  std::vector<float> clearance_m;   // distance from the cell centre to the nearest occupied centre

  bool Traversable(int c, int r) const {  // safe
    return map->Inside(c, r) && level[map->Index(c, r)] == 2;
  }
  bool Passable(int c, int r) const {  // safe or tight
    return map->Inside(c, r) && level[map->Index(c, r)] != 0;
  }
};
Costmap InflatedCostmap(const MapSnapshot& map, double radius_m, double margin_m = 0.0,
                        const std::vector<Eigen::Vector2d>& obstacles = {},
                        double obstacle_clearance_m = 0.0);

// Exact shortest path costs on the 8-connected grid of passable cells (edge lengths res and
// res * sqrt 2, times tight_penalty when entering a tight cell; a diagonal step needs both cells
// beside it passable), from one source to all cells at once: Dijkstra's algorithm. On a costmap
// without tight cells the costs are exact path lengths.
struct Wavefront {
  const Costmap* costmap = nullptr;
  Eigen::Vector2i source{0, 0};
  std::vector<float> cost_m;  // +inf where unreachable
  std::vector<std::int32_t> parent;

  float Cost(int c, int r) const {
    return costmap->map->Inside(c, r) ? cost_m[costmap->map->Index(c, r)]
                                      : std::numeric_limits<float>::infinity();
  }
  // The grid path from the source to (c, r), cell centres; empty if unreachable.
  std::vector<Eigen::Vector2d> PathTo(int c, int r) const;
};

// Where to start a wavefront near `cell`: `cell` if it is safe, else the nearest safe cell
// within 2 max_cells, else the nearest passable cell within max_cells; (-1, -1) if none.
Eigen::Vector2i NearestTraversable(const Costmap& costmap, const Eigen::Vector2i& cell,
                                   int max_cells);

Wavefront ComputeWavefront(const Costmap& costmap, const Eigen::Vector2i& source);

}  // namespace rbpf::exploration
