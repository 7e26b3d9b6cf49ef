#pragma once

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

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
constexpr int kTileBits = 4;
constexpr int kTileSize = 1 << kTileBits;  // 16 x 16 cells per tile
constexpr int kTileMask = kTileSize - 1;

struct Tile {
  Tile() { live.fetch_add(1, std::memory_order_relaxed); }
  Tile(const Tile& other) : cells(other.cells) { live.fetch_add(1, std::memory_order_relaxed); }
  Tile& operator=(const Tile&) = default;
  ~Tile() { live.fetch_sub(1, std::memory_order_relaxed); }
  std::array<GridCell, kTileSize * kTileSize> cells{};
  // The index in `cells` of grid cell (i, j) (cells are stored row by row).
  static constexpr int Index(int i, int j) {
    return ((j & kTileMask) << kTileBits) | (i & kTileMask);
  }
  // The cell of this tile holding grid cell (i, j) (the tile must be the one holding it).
  const GridCell& At(int i, int j) const { return cells[static_cast<size_t>(Index(i, j))]; }
  GridCell& At(int i, int j) { return cells[static_cast<size_t>(Index(i, j))]; }
  // Tiles alive in the process (all grids), for memory statistics.
  static inline std::atomic<long> live{0};
};

// Tiles are grouped in chunks of kChunkSize x kChunkSize tiles (12.8 m square at 0.05 m). A grid
// holds its chunks by shared pointer too: copying a grid copies the chunk pointers only, and
// writing a tile first clones its chunk if another grid holds it (kChunkSize² tile pointers).
constexpr int kChunkBits = 4;
constexpr int kChunkSize = 1 << kChunkBits;
constexpr int kChunkMask = kChunkSize - 1;

struct TileChunk {
  std::array<std::shared_ptr<Tile>, kChunkSize * kChunkSize> tiles;
  // The slot of tile (ti, tj) (tile indices: cell index >> kTileBits) in its chunk.
  static size_t Slot(int ti, int tj) {
    return static_cast<size_t>(((tj & kChunkMask) << kChunkBits) | (ti & kChunkMask));
  }
};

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
  const GridCell& At(int i, int j) const {
    const Tile* t = TileAt(i, j);
    return t ? t->At(i, j) : kUnknown;
  }
  const GridCell& At(const Eigen::Array2i& c) const { return At(c.x(), c.y()); }

  // The tile holding cell (i, j), or nullptr if none is allocated there.
  const Tile* TileAt(int i, int j) const {
    const int ti = i >> kTileBits, tj = j >> kTileBits;
    const int cx = (ti >> kChunkBits) - chunk_x0_;
    const int cy = (tj >> kChunkBits) - chunk_y0_;
    if (static_cast<unsigned>(cx) >= static_cast<unsigned>(chunks_w_) ||
        static_cast<unsigned>(cy) >= static_cast<unsigned>(chunks_h_))
      return nullptr;
    const TileChunk* c = chunks_[static_cast<size_t>(cy * chunks_w_ + cx)].get();
    return c ? c->tiles[TileChunk::Slot(ti, tj)].get() : nullptr;
  }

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

  // Recomputes the likelihood field of every cell within field_radius of `changed` cells.
  void RepairField(const std::vector<Eigen::Array2i>& changed);

  // Bounding box of the cells that were ever observed (empty box if none).
  CellBox KnownBounds() const;

  // Tiles allocated in this grid, and a visitor over them (for sharing statistics).
  size_t TileCount() const;
  template <class F>
  void ForEachTile(F&& f) const {
    ForEachTileAt([&](const Tile* t, int, int) { f(t); });
  }
  // The same with the index of the tile's first cell: f(tile, cell_x0, cell_y0), in row-major
  // order of the tiles (rows of tiles bottom to top, each left to right).
  template <class F>
  void ForEachTileAt(F&& f) const {
    for (int cy = 0; cy < chunks_h_; ++cy)
      for (int row = 0; row < kChunkSize; ++row)
        for (int cx = 0; cx < chunks_w_; ++cx) {
          const TileChunk* c = chunks_[static_cast<size_t>(cy * chunks_w_ + cx)].get();
          if (!c) continue;
          const int tj = (cy + chunk_y0_) * kChunkSize + row;  // may be < 0: no shifts
          for (int col = 0; col < kChunkSize; ++col) {
            const int ti = (cx + chunk_x0_) * kChunkSize + col;
            if (const Tile* t = c->tiles[TileChunk::Slot(ti, tj)].get())
              f(t, ti * kTileSize, tj * kTileSize);  // may be < 0
          }
        }
  }

  // The traversal used for beams: all cells of the 8-connected digital line from a to b
  // (Bresenham), both ends included, in order from a.
  static void TraceLine(const Eigen::Array2i& a, const Eigen::Array2i& b,
                        std::vector<Eigen::Array2i>* cells);

 private:
  friend class TileCursor;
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

}  // namespace rbpf::mapper
