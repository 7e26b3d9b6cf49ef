// The occupancy grid's storage: tiles of cells, grouped in chunks, both shared copy-on-write
// between copies of a grid (occupancy_grid.h says how). Mapper-internal: code outside the mapper
// reads a grid through OccupancyGrid::At, CellReader, WalkRay and ForEachBlock.
#pragma once

#include <array>
#include <atomic>
#include <memory>

#include "mapper/occupancy_grid.h"

namespace rbpf::mapper {

constexpr int kTileBits = kBlockBits;
constexpr int kTileSize = kBlockSize;  // 16 x 16 cells per tile
constexpr int kTileMask = kBlockMask;

struct Tile {
  Tile() { live.fetch_add(1, std::memory_order_relaxed); }
  Tile(const Tile& other) : cells(other.cells) { live.fetch_add(1, std::memory_order_relaxed); }
  Tile& operator=(const Tile&) = default;
  ~Tile() { live.fetch_sub(1, std::memory_order_relaxed); }
  std::array<GridCell, kTileSize * kTileSize> cells{};
  // The index in `cells` of grid cell (i, j) (cells are stored row by row).
  static constexpr int Index(int i, int j) { return BlockIndex(i, j); }
  // The cell of this tile holding grid cell (i, j) (the tile must be the one holding it).
  const GridCell& At(int i, int j) const { return cells[static_cast<size_t>(Index(i, j))]; }
  GridCell& At(int i, int j) { return cells[static_cast<size_t>(Index(i, j))]; }
  // Tiles alive in the process (all grids), for memory statistics.
  static inline std::atomic<long> live{0};
};

static_assert(sizeof(Tile) == kBlockBytes, "a tile holds its cells only");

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

// The mapper's access to a grid's tiles.
struct GridStorage {
  // The tile holding cell (i, j), or nullptr if none is allocated there.
  static const Tile* TileAt(const OccupancyGrid& g, int i, int j) {
    const int ti = i >> kTileBits, tj = j >> kTileBits;
    const int cx = (ti >> kChunkBits) - g.chunk_x0_;
    const int cy = (tj >> kChunkBits) - g.chunk_y0_;
    if (static_cast<unsigned>(cx) >= static_cast<unsigned>(g.chunks_w_) ||
        static_cast<unsigned>(cy) >= static_cast<unsigned>(g.chunks_h_))
      return nullptr;
    const TileChunk* c = g.chunks_[static_cast<size_t>(cy * g.chunks_w_ + cx)].get();
    return c ? c->tiles[TileChunk::Slot(ti, tj)].get() : nullptr;
  }

  // f(tile, cell_x0, cell_y0) for every allocated tile, with the index of its first cell, in
  // row-major order of the tiles (rows of tiles bottom to top, each left to right).
  template <class F>
  static void ForEachTileAt(const OccupancyGrid& g, F&& f) {
    for (int cy = 0; cy < g.chunks_h_; ++cy)
      for (int row = 0; row < kChunkSize; ++row)
        for (int cx = 0; cx < g.chunks_w_; ++cx) {
          const TileChunk* c = g.chunks_[static_cast<size_t>(cy * g.chunks_w_ + cx)].get();
          if (!c) continue;
          const int tj = (cy + g.chunk_y0_) * kChunkSize + row;  // may be < 0: no shifts
          for (int col = 0; col < kChunkSize; ++col) {
            const int ti = (cx + g.chunk_x0_) * kChunkSize + col;
            if (const Tile* t = c->tiles[TileChunk::Slot(ti, tj)].get())
              f(t, ti * kTileSize, tj * kTileSize);  // may be < 0
          }
        }
  }
};

}  // namespace rbpf::mapper
