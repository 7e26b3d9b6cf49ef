#include "mapper/occupancy_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>

namespace rbpf::mapper {
namespace {

GridParams Params() {
  GridParams p;
  p.resolution_m = 0.05;
  p.field_radius = 2;
  return p;
}

TEST(OccupancyGrid, CopyIsIndependentAndSharesUntouchedTiles) {
  OccupancyGrid a(Params());
  a.IntegrateScan({0.0, 0.0}, {{3.0, 0.0}, {0.0, 3.0}}, {true, true});
  OccupancyGrid b = a;
  size_t shared = 0;
  a.ForEachBlock([&](const CellBlock& ta) {
    b.ForEachBlock([&](const CellBlock& tb) { shared += ta.id() == tb.id(); });
  });
  EXPECT_EQ(shared, a.BlockCount());  // a copy shares every tile

  const Eigen::Array2i hit = a.WorldToCell({3.0, 0.0});
  const auto before = a.At(hit).log_odds;
  b.IntegrateScan({0.0, 0.0}, {{3.0, 0.0}}, {true});  // writes into b only
  EXPECT_EQ(a.At(hit).log_odds, before);
  EXPECT_GT(b.At(hit).log_odds, before);
  size_t shared_after = 0;
  a.ForEachBlock([&](const CellBlock& ta) {
    b.ForEachBlock([&](const CellBlock& tb) { shared_after += ta.id() == tb.id(); });
  });
  EXPECT_LT(shared_after, shared);  // the written tiles were cloned...
  EXPECT_GT(shared_after, 0u);      // ...the others are still shared
}

TEST(OccupancyGrid, SaturatedFreeSpaceIsNotWrittenSoItsTilesStayShared) {
  OccupancyGrid a(Params());
  // Non-hit beams of 2 m along +x: free space only; 20 passes take it to the clamping bound.
  for (int k = 0; k < 20; ++k) a.IntegrateScan({0.0, 0.0}, {{2.0, 0.0}}, {false});
  OccupancyGrid b = a;
  b.IntegrateScan({0.0, 0.0}, {{2.0, 0.0}}, {false});  // changes nothing...
  size_t shared = 0;
  a.ForEachBlock([&](const CellBlock& ta) {
    b.ForEachBlock([&](const CellBlock& tb) { shared += ta.id() == tb.id(); });
  });
  EXPECT_EQ(shared, a.BlockCount());  // ...so nothing was cloned

  // A hit ends on a saturated free cell, and a later beam of the same scan crosses it: the beam
  // sees the cell the hit just raised (not the shared tile's old value) and lowers it again.
  OccupancyGrid c = a, d = a;
  const Eigen::Array2i x = a.WorldToCell({1.0, 0.0});
  c.IntegrateScan({0.0, 0.0}, {{1.0, 0.0}, {2.0, 0.0}}, {true, false});
  d.IntegrateScan({0.0, 0.0}, {{1.0, 0.0}}, {true});
  EXPECT_GT(d.At(x).log_odds, a.At(x).log_odds);
  EXPECT_LT(c.At(x).log_odds, d.At(x).log_odds);  // the miss was applied after the hit
  EXPECT_EQ(a.At(x).log_odds, b.At(x).log_odds);  // and neither touched the shared original
}

TEST(OccupancyGrid, GrowsInEveryDirection) {
  OccupancyGrid g(Params());
  g.IntegrateScan({0.0, 0.0}, {{-40.0, -30.0}, {55.0, 2.0}, {1.0, 70.0}}, {true, true, true});
  EXPECT_TRUE(g.At(g.WorldToCell({-40.0, -30.0})).occupied());
  EXPECT_TRUE(g.At(g.WorldToCell({55.0, 2.0})).occupied());
  EXPECT_TRUE(g.At(g.WorldToCell({1.0, 70.0})).occupied());
  EXPECT_FALSE(g.At(g.WorldToCell({27.5, 1.0})).occupied());
  EXPECT_TRUE(g.At(g.WorldToCell({27.5, 1.0})).known());
  EXPECT_FALSE(g.At(g.WorldToCell({-200.0, 300.0})).known());  // outside: unknown, no allocation
}

TEST(OccupancyGrid, ForEachBlockNamesEachBlocksFirstCellAlsoBelowZero) {
  OccupancyGrid g(Params());
  // Beams long enough to cross several chunks (kChunkSize tiles) in each direction.
  g.IntegrateScan({0.0, 0.0}, {{-24.0, -13.0}, {25.0, 12.0}, {3.0, -30.0}}, {true, true, true});
  // Brute force: the cell (x0 + i, y0 + j) read through At() (and through a CellReader) is the
  // block's cell (i, j), and the blocks come in row-major order (rows bottom to top, each left to
  // right), whatever the chunks. Cells of no block read as unknown.
  size_t tiles = 0;
  bool negative = false;
  std::pair<int, int> previous{std::numeric_limits<int>::min(), 0};
  std::set<std::pair<int, int>> blocks;
  g.ForEachBlock([&](const CellBlock& b) {
    const int x0 = b.x0(), y0 = b.y0();
    EXPECT_LT(previous, std::make_pair(y0, x0));
    previous = {y0, x0};
    blocks.insert({x0, y0});
    ++tiles;
    EXPECT_EQ(x0 % kBlockSize, 0);
    EXPECT_EQ(y0 % kBlockSize, 0);
    negative = negative || x0 < 0 || y0 < 0;
    for (int j = 0; j < kBlockSize; ++j)
      for (int i = 0; i < kBlockSize; ++i) {
        EXPECT_EQ(g.At(x0 + i, y0 + j).log_odds, b.Local(i, j).log_odds);
        EXPECT_EQ(&g.At(x0 + i, y0 + j), &b.Local(i, j));
      }
  });
  CellReader reader(g);
  const CellBox box = g.KnownBounds();
  for (int j = box.min.y() - 20; j <= box.max.y() + 20; j += 3)
    for (int i = box.min.x() - 20; i <= box.max.x() + 20; i += 7) {
      EXPECT_EQ(&reader.At(i, j), &g.At(i, j));
      const auto block = std::make_pair(i & ~kBlockMask, j & ~kBlockMask);
      if (!blocks.count(block)) {
        EXPECT_EQ(&g.At(i, j), &OccupancyGrid::kUnknown);
      }
    }
  EXPECT_EQ(tiles, g.BlockCount());
  EXPECT_TRUE(negative);
}

// Brute force for IntegrateScan on a grid whose chunks and tiles are shared with a copy: each
// beam, in order, updates the cells TraceLine gives (a hit's endpoint as a hit, the others as
// free unless at the lower bound and known), through tiles and chunks, and the copy is untouched.
TEST(OccupancyGrid, IntegrateScanUpdatesTheTracedCellsOnly) {
  // The default bounds, and a lower bound that rounds to log-odds 0 (an unknown cell's value).
  for (double p_min : {0.12, 0.499}) {
    GridParams params = Params();
    params.p_min = p_min;
    OccupancyGrid base(params);
    if (p_min > 0.4) {
      ASSERT_EQ(base.min_log_odds(), 0);
    }
    base.IntegrateScan({0.3, -0.2}, {{12.0, 3.0}, {-9.0, 14.0}, {2.0, -20.0}}, {true, true, false});
    for (int k = 0; k < 25; ++k)
      base.IntegrateScan({0.3, -0.2}, {{6.0, 1.0}}, {false});  // saturate
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> d(-500, 500);  // cells: up to 25 m, across chunks
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::Array2i o(d(rng) / 20, d(rng) / 20);
      // Some origins on a tile's last or first column and row (the walk crosses tile edges at
      // once).
      if (trial % 4 == 1) o = {(o.x() & ~kBlockMask) + kBlockMask, o.y() & ~kBlockMask};
      if (trial % 4 == 2) o = {o.x() & ~kBlockMask, (o.y() & ~kBlockMask) + kBlockMask};
      std::vector<Eigen::Array2i> ends;
      std::vector<Eigen::Vector2d> world;
      std::vector<bool> hit;
      for (int b = 0; b < 40; ++b) {
        ends.emplace_back(o.x() + d(rng), o.y() + d(rng));
        world.push_back(base.CellCenter(ends.back()));
        hit.push_back(b % 3 != 0);
      }
      // Axis-aligned and diagonal beams in all eight directions, and a one-cell beam.
      for (const auto& [u, v] : {std::pair{37, 0},
                                 {-37, 0},
                                 {0, 37},
                                 {0, -37},
                                 {37, 37},
                                 {-37, 37},
                                 {37, -37},
                                 {-37, -37},
                                 {1, 0}}) {
        ends.emplace_back(o.x() + u, o.y() + v);
        world.push_back(base.CellCenter(ends.back()));
        hit.push_back((u + v) % 2 != 0);
      }
      ends.emplace_back(o.x() + 120, o.y() + 5);  // along the saturated stretch and beyond
      world.push_back(base.CellCenter(ends.back()));
      hit.push_back(false);

      // Expected cells: (log-odds, known), starting from the base grid.
      std::map<std::pair<int, int>, std::pair<int, bool>> expected;
      const auto cell = [&](const Eigen::Array2i& c) -> std::pair<int, bool>& {
        auto it = expected.find({c.x(), c.y()});
        if (it == expected.end())
          it = expected
                   .emplace(std::make_pair(c.x(), c.y()),
                            std::make_pair(int{base.At(c).log_odds}, base.At(c).known()))
                   .first;
        return it->second;
      };
      std::vector<Eigen::Array2i> line;
      for (size_t b = 0; b < ends.size(); ++b) {
        OccupancyGrid::TraceLine(o, ends[b], &line);
        if (hit[b]) line.pop_back();
        for (const Eigen::Array2i& c : line) {
          auto& [l, known] = cell(c);
          if (l == base.min_log_odds() && known) continue;
          l = std::max(l + base.miss_step(), base.min_log_odds());
          known = true;
        }
        if (hit[b]) {
          auto& [l, known] = cell(ends[b]);
          l = std::min(l + base.hit_step(), base.max_log_odds());
          known = true;
        }
      }

      OccupancyGrid copy = base;
      const OccupancyGrid before = base;
      copy.IntegrateScan(base.CellCenter(o), world, hit);
      for (const auto& [c, v] : expected) {
        EXPECT_EQ(copy.At(c.first, c.second).log_odds, v.first) << c.first << "," << c.second;
        EXPECT_EQ(copy.At(c.first, c.second).known(), v.second) << c.first << "," << c.second;
        EXPECT_EQ(base.At(c.first, c.second).log_odds, before.At(c.first, c.second).log_odds);
      }
      // Nothing else changed: every tile of the copy that differs from the base's holds only
      // expected changes (checked cell by cell above); count the known cells as a cross-check.
      size_t known_copy = 0, known_base = 0;
      const auto known_in = [](const CellBlock& b) {
        size_t n = 0;
        for (int j = 0; j < kBlockSize; ++j)
          for (int i = 0; i < kBlockSize; ++i) n += b.Local(i, j).known();
        return n;
      };
      copy.ForEachBlock([&](const CellBlock& b) { known_copy += known_in(b); });
      base.ForEachBlock([&](const CellBlock& b) { known_base += known_in(b); });
      size_t newly_known = 0;
      for (const auto& [c, v] : expected)
        newly_known += v.second && !base.At(c.first, c.second).known();
      EXPECT_EQ(known_copy, known_base + newly_known);
    }
  }
}

TEST(OccupancyGrid, WorldCellRoundTrip) {
  OccupancyGrid g(Params());
  for (double x : {-3.01, -0.001, 0.0, 0.024, 0.051, 7.5}) {
    const Eigen::Array2i c = g.WorldToCell({x, -x});
    const Eigen::Vector2d center = g.CellCenter(c);
    EXPECT_LE(std::abs(center.x() - x), 0.025 + 1e-12);
    EXPECT_EQ((g.WorldToCell(center) == c).all(), true);
  }
}

TEST(OccupancyGrid, NonHitBeamsOnlyClear) {
  OccupancyGrid g(Params());
  g.IntegrateScan({0.0, 0.0}, {{5.0, 0.0}}, {false});
  const Eigen::Array2i end = g.WorldToCell({5.0, 0.0});
  EXPECT_TRUE(g.At(end).known());
  EXPECT_LT(g.At(end).log_odds, 0);
  EXPECT_EQ(g.At(end).dist2(), GridCell::kFar);
}

TEST(OccupancyGrid, LogOddsClampAndProbability) {
  OccupancyGrid g(Params());
  for (int k = 0; k < 50; ++k) g.IntegrateScan({0.0, 0.0}, {{1.0, 0.0}}, {true});
  const Eigen::Array2i c = g.WorldToCell({1.0, 0.0});
  EXPECT_NEAR(g.Probability(c.x(), c.y()), 0.97, 1e-3);
  const Eigen::Array2i f = g.WorldToCell({0.5, 0.0});
  EXPECT_NEAR(g.Probability(f.x(), f.y()), 0.12, 1e-3);
  EXPECT_DOUBLE_EQ(g.Probability(1000, 1000), 0.5);
}

// Oracle: the digital line visits one cell per step of the major axis, 8-connected, and each
// cell's minor coordinate is a nearest integer to the exact line there.
TEST(OccupancyGrid, TraceLineMatchesBruteForce) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> d(-40, 40);
  std::vector<Eigen::Array2i> cells;
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Array2i a(d(rng), d(rng)), b(d(rng), d(rng));
    OccupancyGrid::TraceLine(a, b, &cells);
    const Eigen::Array2i delta = b - a;
    const int n = std::max(std::abs(delta.x()), std::abs(delta.y()));
    ASSERT_EQ(static_cast<int>(cells.size()), n + 1);
    EXPECT_TRUE((cells.front() == a).all());
    EXPECT_TRUE((cells.back() == b).all());
    const bool x_major = std::abs(delta.x()) >= std::abs(delta.y());
    for (int k = 0; k <= n; ++k) {
      const Eigen::Array2i c = cells[static_cast<size_t>(k)];
      if (k > 0) {
        EXPECT_LE((c - cells[static_cast<size_t>(k - 1)]).abs().maxCoeff(), 1);
      }
      const double t = n == 0 ? 0.0 : static_cast<double>(k) / n;
      const double exact_minor = x_major ? a.y() + t * delta.y() : a.x() + t * delta.x();
      const int major = x_major ? c.x() : c.y();
      const int expected_major =
          x_major ? a.x() + (delta.x() >= 0 ? k : -k) : a.y() + (delta.y() >= 0 ? k : -k);
      EXPECT_EQ(major, expected_major);
      const int minor = x_major ? c.y() : c.x();
      EXPECT_LE(std::abs(minor - exact_minor), 0.5 + 1e-9) << "trial " << trial << " k " << k;
    }
  }
}

// The incrementally repaired likelihood field equals a from-scratch computation, for field radii
// from 0 to the largest (the row-mask repair of freed cells depends on the radius).
TEST(OccupancyGrid, SetProbabilitiesSetsKnownCellsAndRepairsTheField) {
  OccupancyGrid g(Params());
  // 30 x 20 cells from cell (-7, 4): random probabilities, a quarter unknown (NaN); then a
  // second pass over part of it flips cells both ways.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int w = 30, h = 20;
  const Eigen::Array2i corner(-7, 4);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<float> p(static_cast<size_t>(w * h));
    for (float& v : p) v = u(rng) < 0.25f ? std::nanf("") : u(rng);
    OccupancyGrid before = g;
    g.SetProbabilities(corner, w, h, p);
    for (int row = 0; row < h; ++row)
      for (int col = 0; col < w; ++col) {
        const float v = p[static_cast<size_t>(row * w + col)];
        const GridCell& c = g.At(corner.x() + col, corner.y() + row);
        if (std::isnan(v)) {
          EXPECT_EQ(c.known(), before.At(corner.x() + col, corner.y() + row).known());
          EXPECT_EQ(c.log_odds, before.At(corner.x() + col, corner.y() + row).log_odds);
          continue;
        }
        EXPECT_TRUE(c.known());
        const double q = std::clamp(static_cast<double>(v), 1e-6, 1.0 - 1e-6);
        const long want = std::clamp<long>(std::lround(std::log(q / (1 - q)) * kLogOddsScale),
                                           g.min_log_odds(), g.max_log_odds());
        EXPECT_EQ(c.log_odds, want);
      }
  }
  // The likelihood field is what brute force says.
  const int r = g.params().field_radius;
  for (int j = corner.y() - 3; j < corner.y() + h + 3; ++j)
    for (int i = corner.x() - 3; i < corner.x() + w + 3; ++i) {
      int best = GridCell::kFar;
      for (int dj = -r; dj <= r; ++dj)
        for (int di = -r; di <= r; ++di)
          if (g.At(i + di, j + dj).occupied()) best = std::min(best, di * di + dj * dj);
      ASSERT_EQ(g.At(i, j).dist2(), best) << i << "," << j;
    }
  EXPECT_THROW(g.SetProbabilities(corner, 2, 2, {0.5f}), std::invalid_argument);
}

TEST(OccupancyGrid, FieldMatchesBruteForce) {
  for (int radius : {2, 0, 1, 4, kMaxFieldRadius}) {
    GridParams params = Params();
    params.field_radius = radius;
    OccupancyGrid g(params);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (int scan = 0; scan < 40; ++scan) {
      std::vector<Eigen::Vector2d> ends;
      std::vector<bool> hits;
      for (int k = 0; k < 30; ++k) {
        ends.emplace_back(u(rng), u(rng));
        hits.push_back(k % 5 != 0);
      }
      g.IntegrateScan({u(rng) * 0.2, u(rng) * 0.2}, ends, hits);
    }
    const int r = g.params().field_radius;
    const Eigen::Array2i lo = g.WorldToCell({-3.5, -3.5}), hi = g.WorldToCell({3.5, 3.5});
    int occupied = 0;
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) {
        int best = GridCell::kFar;
        for (int dj = -r; dj <= r; ++dj)
          for (int di = -r; di <= r; ++di)
            if (g.At(i + di, j + dj).occupied()) best = std::min(best, di * di + dj * dj);
        ASSERT_EQ(g.At(i, j).dist2(), best) << i << "," << j << " radius " << radius;
        occupied += g.At(i, j).occupied();
      }
    EXPECT_GT(occupied, 100);
  }
  GridParams too_far = Params();
  too_far.field_radius = kMaxFieldRadius + 1;
  EXPECT_THROW(OccupancyGrid{too_far}, std::invalid_argument);
}

}  // namespace
}  // namespace rbpf::mapper
