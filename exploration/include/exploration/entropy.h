#pragma once

#include <vector>

#include "mapper/occupancy_grid.h"

namespace rbpf::exploration {

// Binary entropy of one cell, in bits, from its quantized log-odds.
double CellEntropyBits(std::int8_t log_odds);

// Map entropy H(m) = -sum_c [p log2 p + (1 - p) log2 (1 - p)] over the cells of `region`
// (Stachniss et al., RSS 2005, eq. 5), in bits; never-observed cells count 1 bit each. The
// clamping of the log-odds (occupancy.min/max, 0.12 and 0.97 by default) keeps a certain cell at
// 0.53 and 0.19 bits rather than 0: a fully mapped area keeps a floor of entropy.
double MapEntropyBits(const mapper::OccupancyGrid& grid, const mapper::CellBox& region);

// Sum_i w_i H(m_i) over several grids (weights summing to 1). Tiles shared between grids are
// evaluated once.
double WeightedMapEntropyBits(const std::vector<const mapper::OccupancyGrid*>& grids,
                              const std::vector<double>& weights, const mapper::CellBox& region);

}  // namespace rbpf::exploration
