// Frontiers (frontier.cpp) and the wavefront and costmap (navigation_grid.cpp) against brute force.
#include "exploration/frontier.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "exploration/navigation_grid.h"
#include "exploration/test_maps.h"

namespace rbpf::exploration {
namespace {

using testing::Draw;
using testing::RandomMap;

TEST(Frontier, CellsMatchABruteForceScan) {
  std::mt19937 rng(4);
  const MapSnapshot m = RandomMap(rng, 40, 30);
  const auto cells = FrontierCells(m);
  size_t k = 0;
  for (int r = 0; r < m.height; ++r)
    for (int c = 0; c < m.width; ++c) {
      bool f = m.state[m.Index(c, r)] == CellState::kFree;
      bool unknown_next = false;
      for (auto [dc, dr] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int nc = c + dc, nr = r + dr;
        const bool unknown = nc < 0 || nr < 0 || nc >= m.width || nr >= m.height ||
                             m.state[m.Index(nc, nr)] == CellState::kUnknown;
        unknown_next = unknown_next || unknown;
      }
      if (f && unknown_next) {
        ASSERT_LT(k, cells.size());
        EXPECT_EQ(cells[k], Eigen::Vector2i(c, r));
        ++k;
      }
    }
  EXPECT_EQ(k, cells.size());
}

TEST(Wavefront, CostsMatchBruteForceShortestPaths) {
  std::mt19937 rng(9);
  const MapSnapshot m = RandomMap(rng, 24, 18);
  const Costmap cm = InflatedCostmap(m, 0.0);  // no inflation: every free cell is safe
  Eigen::Vector2i src(-1, -1);
  for (int i = 0; i < m.width * m.height && src.x() < 0; ++i)
    if (cm.Traversable(i % m.width, i / m.width)) src = {i % m.width, i / m.width};
  const Wavefront wf = ComputeWavefront(cm, src);
  // Bellman-Ford relaxation over the same 8-connected graph.
  const size_t n = m.state.size();
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  d[m.Index(src.x(), src.y())] = 0.0;
  for (size_t it = 0; it < n; ++it) {
    bool changed = false;
    for (int r = 0; r < m.height; ++r)
      for (int c = 0; c < m.width; ++c) {
        if (!cm.Passable(c, r) || !std::isfinite(d[m.Index(c, r)])) continue;
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            if (!dc && !dr) continue;
            if (!cm.Passable(c + dc, r + dr)) continue;
            if (dc && dr && (!cm.Passable(c + dc, r) || !cm.Passable(c, r + dr))) continue;
            const double nd = d[m.Index(c, r)] + (dc && dr ? M_SQRT2 : 1.0) * m.resolution;
            if (nd < d[m.Index(c + dc, r + dr)] - 1e-9) {
              d[m.Index(c + dc, r + dr)] = nd;
              changed = true;
            }
          }
      }
    if (!changed) break;
  }
  for (size_t i = 0; i < n; ++i) {
    if (std::isinf(d[i]))
      EXPECT_TRUE(std::isinf(wf.cost_m[i]));
    else
      EXPECT_NEAR(wf.cost_m[i], d[i], 1e-4);
  }
}

TEST(Frontier, GapsNarrowerThanTheRobotDoNotMakeAFrontierReachable) {
  // Left room known; a 2-cell slit in the wall; the unknown beyond it is seen through the slit.
  std::vector<std::string> rows;
  for (int r = 0; r < 40; ++r) {
    std::string row = "#" + std::string(29, '.') + "#" + std::string(20, ' ');
    if (r == 0 || r == 39) row = std::string(51, '#');
    if (r >= 19 && r <= 20) row[30] = '.', row[31] = '.', row[32] = '.';  // the slit, seen through
    rows.push_back(row);
  }
  const MapSnapshot m = Draw(rows);
  const Costmap cm = InflatedCostmap(m, 0.18, 0.1);
  const Wavefront wf = ComputeWavefront(cm, NearestTraversable(cm, {10, 20}, 10));
  const auto fs = FindFrontiers(wf, m.Center(10, 20), FrontierOptions{});
  for (const auto& f : fs) EXPECT_FALSE(f.reachable());
}

TEST(Costmap, ObstaclePointsBlockTheCellsWithinTheirClearance) {
  // The obstacle layer against brute force: the map's costmap, with every cell whose centre is
  // closer than the clearance to the centre of a point's cell blocked; clearances the map's.
  std::mt19937 rng(12);
  const MapSnapshot m = RandomMap(rng, 40, 30);
  std::vector<Eigen::Vector2d> points;
  std::uniform_real_distribution<double> x(-0.2, 2.2), y(-0.2, 1.7);  // some off the map
  for (int i = 0; i < 25; ++i) points.emplace_back(x(rng), y(rng));
  const double clearance = 0.21;
  const Costmap with = InflatedCostmap(m, 0.1, 0.05, points, clearance);
  Costmap ref = InflatedCostmap(m, 0.1, 0.05);
  for (int r = 0; r < m.height; ++r)
    for (int c = 0; c < m.width; ++c)
      for (const Eigen::Vector2d& p : points) {
        const Eigen::Vector2i q = m.CellOf(p);
        if (m.Inside(q.x(), q.y()) && (m.Center(c, r) - m.Center(q.x(), q.y())).norm() < clearance)
          ref.level[m.Index(c, r)] = 0;
      }
  EXPECT_EQ(with.level, ref.level);
  EXPECT_EQ(with.clearance_m, ref.clearance_m);
  EXPECT_NE(with.level, InflatedCostmap(m, 0.1, 0.05).level);
}

}  // namespace
}  // namespace rbpf::exploration
