#include "mapper/grid_ray.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "mapper/occupancy_grid.h"

namespace rbpf::mapper {
namespace {

// Oracle: march along the ray in steps far below a cell and record each cell entered. Rays whose
// march passes within a step of a cell corner are skipped (there the march may cut the corner).
std::vector<std::pair<int, int>> MarchedCells(double ox, double oy, double dx, double dy,
                                              double tmax, bool* near_corner) {
  std::vector<std::pair<int, int>> cells;
  const double step = 1e-4 / std::hypot(dx, dy);
  std::pair<int, int> last{static_cast<int>(std::floor(ox)), static_cast<int>(std::floor(oy))};
  *near_corner = false;
  for (double t = step; t <= tmax; t += step) {
    const double x = ox + t * dx, y = oy + t * dy;
    const std::pair<int, int> c{static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y))};
    if (c == last) continue;
    if (c.first != last.first && c.second != last.second) *near_corner = true;
    const double fx = x - std::round(x), fy = y - std::round(y);
    if (std::abs(fx) < 1e-3 && std::abs(fy) < 1e-3) *near_corner = true;
    cells.push_back(c);
    last = c;
  }
  return cells;
}

TEST(GridRay, VisitsTheCellsADenseMarchEntersInOrder) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-20.0, 20.0), ang(-M_PI, M_PI), len(0.5, 12.0);
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double ox = pos(rng), oy = pos(rng), a = ang(rng), tmax = len(rng);
    // Directions of any length: t is in units of |d|.
    const double scale = trial % 2 ? 1.0 : 0.37;
    const double dx = scale * std::cos(a), dy = scale * std::sin(a);
    bool near_corner = false;
    const auto expected = MarchedCells(ox, oy, dx, dy, tmax, &near_corner);
    if (near_corner) continue;
    ++checked;
    GridRay ray(ox, oy, dx, dy);
    std::vector<std::pair<int, int>> got;
    double last_t = 0.0;
    while (ray.exit_t() <= tmax) {
      const double t = ray.exit_t();
      EXPECT_GE(t, last_t);
      last_t = t;
      ray.Step();
      got.emplace_back(ray.i(), ray.j());
      // The ray enters the cell at t: the point there lies on the cell's boundary.
      const double x = ox + t * dx, y = oy + t * dy;
      EXPECT_GE(x, ray.i() - 1e-9);
      EXPECT_LE(x, ray.i() + 1 + 1e-9);
      EXPECT_GE(y, ray.j() - 1e-9);
      EXPECT_LE(y, ray.j() + 1 + 1e-9);
    }
    // The march may miss the last cell when it is entered within a step of tmax.
    ASSERT_GE(got.size(), expected.size());
    ASSERT_LE(got.size(), expected.size() + 1);
    for (size_t k = 0; k < expected.size(); ++k) EXPECT_EQ(got[k], expected[k]) << k;
  }
  EXPECT_GT(checked, 350);
}

TEST(GridRay, AxisAlignedAndCornerRays) {
  GridRay right(0.5, 0.5, 1.0, 0.0);  // along +x: never steps in y
  for (int k = 1; k <= 5; ++k) {
    EXPECT_DOUBLE_EQ(right.exit_t(), k - 0.5);
    right.Step();
    EXPECT_EQ(right.i(), k);
    EXPECT_EQ(right.j(), 0);
  }
  GridRay down(2.5, 2.5, 0.0, -2.0);  // along -y, |d| = 2: half a cell is t = 0.25
  EXPECT_DOUBLE_EQ(down.exit_t(), 0.25);
  down.Step();
  EXPECT_EQ(down.i(), 2);
  EXPECT_EQ(down.j(), 1);
  GridRay diagonal(0.5, 0.5, 1.0, 1.0);  // through the corner (1, 1)
  EXPECT_TRUE(diagonal.at_corner());
  diagonal.StepDiagonal();
  EXPECT_EQ(diagonal.i(), 1);
  EXPECT_EQ(diagonal.j(), 1);
  EXPECT_TRUE(diagonal.at_corner());
  GridRay still(3.2, 4.7, 0.0, 0.0);  // no direction: never leaves its cell
  EXPECT_TRUE(std::isinf(still.exit_t()));
}

// A ray from a cell corner's diagonal whose edge parameters tie in floating point: the first
// step goes along y, as the planner's simulated scans always stepped (its decisions are
// reproduced byte for byte only with the same rounding of the first edge parameters).
TEST(GridRay, AnExactTieStepsAlongYFirst) {
  GridRay ray(82.571067811865504, 222.5710678118655, 0.70710678118654757, 0.70710678118654746);
  EXPECT_TRUE(ray.at_corner());
  ray.Step();
  EXPECT_EQ(ray.i(), 82);
  EXPECT_EQ(ray.j(), 223);
}

TEST(WalkRay, ReadsTheGridsCellsAlongTheRayAndStopsWhereAsked) {
  GridParams params;
  OccupancyGrid g(params);
  g.IntegrateScan({0.0, 0.0}, {{2.0, 0.0}}, {true});  // free to 2 m, a wall cell at 2 m
  const Eigen::Array2i wall = g.WorldToCell({2.0, 0.0});
  std::vector<Eigen::Array2i> seen;
  const long n = WalkRay(g, 0.5, 0.5, 1.0, 0.0, 100.0, [&](int i, int j, const GridCell& c) {
    seen.emplace_back(i, j);
    EXPECT_EQ(&c, &g.At(i, j));
    return !c.occupied();
  });
  ASSERT_EQ(n, static_cast<long>(seen.size()));
  EXPECT_EQ((seen.back() == wall).all(), true);  // stopped on the wall
  EXPECT_EQ(seen.front().x(), 1);                // the start cell is left out
  // Past the map: unknown cells, up to tmax.
  const long far = WalkRay(g, 0.5, 0.5, 0.0, 1.0, 30.0, [&](int, int, const GridCell& c) {
    return !c.known() || !c.occupied();
  });
  EXPECT_EQ(far, 30);
}

}  // namespace
}  // namespace rbpf::mapper
