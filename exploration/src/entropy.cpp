#include "exploration/entropy.h"

#include <array>
#include <cmath>
#include <unordered_map>

namespace rbpf::exploration {

namespace {

const std::array<double, 256>& EntropyLut() {
  static const std::array<double, 256> lut = [] {
    std::array<double, 256> t{};
    for (int v = -128; v <= 127; ++v) {
      const double p = 1.0 / (1.0 + std::exp(-v / mapper::kLogOddsScale));
      double h = 0.0;
      if (p > 0.0 && p < 1.0) h = -(p * std::log2(p) + (1.0 - p) * std::log2(1.0 - p));
      t[static_cast<size_t>(v + 128)] = h;
    }
    return t;
  }();
  return lut;
}

// Sum over the tile's cells inside `region` of (1 - h): the information the tile holds.
double TileInformation(const mapper::Tile& t, int x0, int y0, const mapper::CellBox& region) {
  const auto& lut = EntropyLut();
  double info = 0.0;
  for (int j = 0; j < mapper::kTileSize; ++j) {
    const int y = y0 + j;
    if (y < region.min.y() || y > region.max.y()) continue;
    for (int i = 0; i < mapper::kTileSize; ++i) {
      const int x = x0 + i;
      if (x < region.min.x() || x > region.max.x()) continue;
      const mapper::GridCell& c = t.cells[static_cast<size_t>((j << mapper::kTileBits) | i)];
      info += 1.0 - lut[static_cast<size_t>(c.log_odds + 128)];
    }
  }
  return info;
}

double RegionCells(const mapper::CellBox& region) {
  if (region.empty()) return 0.0;
  return static_cast<double>(region.max.x() - region.min.x() + 1) *
         static_cast<double>(region.max.y() - region.min.y() + 1);
}

}  // namespace

double CellEntropyBits(std::int8_t log_odds) {
  return EntropyLut()[static_cast<size_t>(log_odds + 128)];
}

double MapEntropyBits(const mapper::OccupancyGrid& grid, const mapper::CellBox& region) {
  return WeightedMapEntropyBits({&grid}, {1.0}, region);
}

double WeightedMapEntropyBits(const std::vector<const mapper::OccupancyGrid*>& grids,
                              const std::vector<double>& weights, const mapper::CellBox& region) {
  std::unordered_map<const mapper::Tile*, double> cache;
  const double cells = RegionCells(region);
  double sum = 0.0;
  for (size_t k = 0; k < grids.size(); ++k) {
    double info = 0.0;
    grids[k]->ForEachTileAt([&](const mapper::Tile* t, int x0, int y0) {
      if (x0 + mapper::kTileSize <= region.min.x() || x0 > region.max.x() ||
          y0 + mapper::kTileSize <= region.min.y() || y0 > region.max.y())
        return;
      auto it = cache.find(t);
      if (it == cache.end()) it = cache.emplace(t, TileInformation(*t, x0, y0, region)).first;
      info += it->second;
    });
    sum += weights[k] * (cells - info);
  }
  return sum;
}

}  // namespace rbpf::exploration
