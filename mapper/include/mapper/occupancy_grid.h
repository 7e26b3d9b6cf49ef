#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "mapper/grid_ray.h"
#include "mapper/pose2.h"

namespace rbpf::mapper {

// One cell in two bytes: quantized log-odds, and one byte holding an "observed" flag (bit 7) and
// the likelihood field (bits 0-6: squared distance, in cells², from this cell's centre to the
// nearest occupied cell within the field radius; kFar if none).
struct GridCell {
  static constexpr std::uint8_t kFar = 127;
  static constexpr std::uint8_t kKnownBit = 0x80;
  std::int8_t log_odds = 0;  // log-odds * kLogOddsScale
  std::uint8_t field = kFar;
  bool occupied() const { return log_odds > 0; }
  bool known() const { return (field & kKnownBit) != 0; }
  std::uint8_t dist2() const { return field & 0x7f; }
  void set_dist2(int d2) { field = static_cast<std::uint8_t>((field & kKnownBit) | d2); }
};
static_assert(sizeof(GridCell) == 2, "cells are packed");

constexpr double kLogOddsScale = 20.0;  // 0.05 log-odds steps; int8 spans +-6.35

// A cell is known when it was observed and |p - 0.5| >= kKnownThreshold: one beam through it
// (p = 0.4) or ending in it (p = 0.7) makes it known. The planner's map snapshot and the
// simulator's coverage both count known cells by it.
constexpr double kKnownThreshold = 0.05;
// The |log_odds| (in cell units) from which an observed cell is known at `threshold`.
inline double KnownLogOdds(double threshold = kKnownThreshold) {
  return std::log((0.5 + threshold) / (0.5 - threshold)) * kLogOddsScale;
}
// The grid stores its cells in square blocks of kBlockSize x kBlockSize cells, row by row; copies
// of a grid share a block until one of them writes in it. CellReader, ForEachBlock and CellBlock
// below read the grid block by block.
constexpr int kBlockBits = 4;
constexpr int kBlockSize = 1 << kBlockBits;
constexpr int kBlockMask = kBlockSize - 1;
// The bytes of one block's storage (for memory statistics).
constexpr size_t kBlockBytes = kBlockSize * kBlockSize * sizeof(GridCell);
// The index in its block of grid cell (i, j).
constexpr int BlockIndex(int i, int j) {
  return ((j & kBlockMask) << kBlockBits) | (i & kBlockMask);
}

// A read-only view of one block: cells (x0, y0) to (x0 + kBlockSize - 1, y0 + kBlockSize - 1).
// Views of the block a grid and its copy share have the same id().
class CellBlock {
 public:
  CellBlock(const GridCell* cells, int x0, int y0) : cells_(cells), x0_(x0), y0_(y0) {}
  const void* id() const { return cells_; }
  int x0() const { return x0_; }
  int y0() const { return y0_; }
  // Grid cell (x0 + di, y0 + dj), 0 <= di, dj < kBlockSize.
  const GridCell& Local(int di, int dj) const {
    return cells_[static_cast<size_t>((dj << kBlockBits) | di)];
  }

 private:
  const GridCell* cells_;
  int x0_, y0_;
};

struct Tile;  // the storage of one block (mapper-internal)
struct TileChunk;

// Inclusive box of cell indices.
struct CellBox {
  Eigen::Array2i min{0, 0};
  Eigen::Array2i max{-1, -1};
  bool empty() const { return (max < min).any(); }
};

struct GridParams {
  double resolution_m = 0.05;
  double p_hit = 0.7, p_miss = 0.4, p_min = 0.12, p_max = 0.97;
  int field_radius = 2;  // cells; the likelihood field reaches this far (Chebyshev window)
};
// The largest field radius: squared distances up to 2r² must fit below GridCell::kFar.
constexpr int kMaxFieldRadius = 7;
static_assert(2 * kMaxFieldRadius * kMaxFieldRadius < GridCell::kFar, "distances fit the field");

// A log-odds occupancy grid that grows as needed, stored in fixed-size tiles that copies of the
// grid share copy-on-write (Grisetti et al. 2007, Sec. V; OctoMap's clamped log-odds update).
// Copying a grid copies chunk pointers only; writing a cell clones its chunk iff it is shared,
// then its tile iff it is shared. The two levels keep a copy's cost (resampling copies particles)
// and each particle's directory small however large the map grows.
// Cell (i, j) covers [i, i+1) x [j, j+1) * resolution in the world frame.
//
// Thread safety: distinct grids may be written concurrently even when they share tiles.
class OccupancyGrid {
 public:
  explicit OccupancyGrid(const GridParams& params);

  double resolution() const { return resolution_; }
  const GridParams& params() const { return params_; }
  // The update as cells store it (log-odds * kLogOddsScale, rounded): a hit adds hit_step(), a
  // miss adds miss_step(), and the result is clamped to [min_log_odds(), max_log_odds()].
  int hit_step() const { return hit_; }
  int miss_step() const { return miss_; }
  int min_log_odds() const { return min_; }
  int max_log_odds() const { return max_; }

  Eigen::Array2i WorldToCell(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::floor(p.x() * inv_resolution_)),
            static_cast<int>(std::floor(p.y() * inv_resolution_))};
  }
  Eigen::Vector2d CellCenter(const Eigen::Array2i& c) const {
    return {(c.x() + 0.5) * resolution_, (c.y() + 0.5) * resolution_};
  }

  // What At() returns where no tile is allocated: never observed.
  static const GridCell kUnknown;

  // The cell, or an unknown cell if nothing was ever written there. Never allocates.
  const GridCell& At(int i, int j) const;
  const GridCell& At(const Eigen::Array2i& c) const { return At(c.x(), c.y()); }

  // The cells of the block holding cell (i, j) (BlockIndex order), or nullptr if nothing was
  // ever written in that block.
  const GridCell* BlockCells(int i, int j) const;

  // Occupancy probability; 0.5 for unknown cells.
  double Probability(int i, int j) const;

  // Integrates one scan (endpoints in the world frame) from `origin` (laser position):
  // cells along each beam become freer, the endpoint cell of a `hit` beam more occupied, then
  // the likelihood field is repaired around every cell whose occupancy flipped.
  // Beams that are not hits (no return, or clipped at the usable range) only clear free space.
  void IntegrateScan(const Eigen::Vector2d& origin, const std::vector<Eigen::Vector2d>& endpoints,
                     const std::vector<bool>& hit);

  // Integrates hits only (no free-space update): each endpoint cell becomes more occupied.
  void IntegrateHits(const std::vector<Eigen::Vector2d>& endpoints);

  // Sets the cells of the `width` x `height` rectangle whose lower-left cell is `corner` from
  // occupancy probabilities, row by row from the bottom (row-major, as a ROS
  // nav_msgs/OccupancyGrid stores its cells): a probability in [0, 1] makes a cell known with
  // the clamped log-odds of that probability; NaN leaves it as it is. The likelihood field is
  // repaired around every cell whose occupancy flipped. For maps from another SLAM system.
  void SetProbabilities(const Eigen::Array2i& corner, int width, int height,
                        const std::vector<float>& probabilities);

  // Recomputes the likelihood field of every cell within field_radius of `changed` cells.
  void RepairField(const std::vector<Eigen::Array2i>& changed);

  // Bounding box of the cells that were ever observed (empty box if none).
  CellBox KnownBounds() const;

  // Blocks allocated in this grid, and a visitor over them in row-major order (rows of blocks
  // bottom to top, each left to right). A block not visited holds only unknown cells.
  size_t BlockCount() const;
  void ForEachBlock(const std::function<void(const CellBlock&)>& f) const;

  // The traversal used for beams: all cells of the 8-connected digital line from a to b
  // (Bresenham), both ends included, in order from a.
  static void TraceLine(const Eigen::Array2i& a, const Eigen::Array2i& b,
                        std::vector<Eigen::Array2i>* cells);

 private:
  friend class TileCursor;
  friend struct GridStorage;  // src/tile.h
  void EnsureCovers(const Eigen::Array2i& min_cell, const Eigen::Array2i& max_cell);
  // The tile (ti, tj) owned by this grid (its chunk and itself cloned if shared, or created);
  // the grid must cover it.
  Tile* OwnTile(int ti, int tj);

  GridParams params_;
  double resolution_;
  double inv_resolution_;
  int hit_, miss_, min_, max_;
  int chunk_x0_ = 0, chunk_y0_ = 0, chunks_w_ = 0, chunks_h_ = 0;  // in chunks
  std::vector<std::shared_ptr<TileChunk>> chunks_;
};

// Reads cells of one grid as At() does, looking the block up again only when a read leaves the
// block of the last one: for walks that stay mostly within a block (rays, windows). The grid
// must not be written while the reader is in use.
class CellReader {
 public:
  explicit CellReader(const OccupancyGrid& grid) : grid_(&grid) {}
  const GridCell& At(int i, int j) {
    if ((i >> kBlockBits) != bi_ || (j >> kBlockBits) != bj_) {
      bi_ = i >> kBlockBits;
      bj_ = j >> kBlockBits;
      cells_ = grid_->BlockCells(i, j);
    }
    return cells_ ? cells_[static_cast<size_t>(BlockIndex(i, j))] : OccupancyGrid::kUnknown;
  }

 private:
  const OccupancyGrid* grid_;
  int bi_ = std::numeric_limits<int>::min(), bj_ = 0;
  const GridCell* cells_ = nullptr;
};

// Walks the cells a ray from (ox, oy) along (dx, dy) (cell units; GridRay) enters, in order, the
// start cell left out, while they are entered at t <= tmax: f(i, j, cell) per cell, which
// returns false to stop there. Returns the number of cells visited.
template <class F>
long WalkRay(const OccupancyGrid& grid, double ox, double oy, double dx, double dy, double tmax,
             F&& f) {
  GridRay ray(ox, oy, dx, dy);
  CellReader reader(grid);
  long cells = 0;
  while (ray.exit_t() <= tmax) {
    ray.Step();
    ++cells;
    if (!f(ray.i(), ray.j(), reader.At(ray.i(), ray.j()))) break;
  }
  return cells;
}

}  // namespace rbpf::mapper
