// The OMPL path planner (ompl_path_planner.cpp): collision-free, guided, exact segment checks.
#include "exploration/path_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "exploration/navigation_grid.h"
#include "exploration/test_maps.h"

namespace rbpf::exploration {
namespace {

using testing::Draw;
using testing::RandomMap;

TEST(PathPlanner, OmplPathsAreCollisionFreeAtHalfCellResolution) {
  // A room with a wall and a door: the path must go through the door.
  std::vector<std::string> rows;
  for (int r = 0; r < 80; ++r) {
    std::string row(100, '.');
    row[0] = row[99] = '#';
    if (r == 0 || r == 79) row = std::string(100, '#');
    if (r > 0 && r < 79 && !(r >= 60 && r < 72)) row[50] = '#';  // door between rows 60 and 71
    rows.push_back(row);
  }
  const MapSnapshot m = Draw(rows);
  const Costmap cm = InflatedCostmap(m, 0.18, 0.05);
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    const auto path = PlanPath(cm, m.Center(20, 10), m.Center(80, 10), {20000, seed});
    ASSERT_TRUE(path.has_value()) << seed;
    for (size_t i = 1; i < path->size(); ++i) {
      const Eigen::Vector2d a = (*path)[i - 1], b = (*path)[i];
      const int steps = 1 + static_cast<int>(std::ceil((b - a).norm() / (0.5 * m.resolution)));
      for (int s = 0; s <= steps; ++s) {
        const Eigen::Vector2i c = m.CellOf(a + (b - a) * (static_cast<double>(s) / steps));
        EXPECT_TRUE(cm.Passable(c.x(), c.y())) << "seed " << seed;
      }
    }
    // Same seed, same path.
    EXPECT_EQ(PlanPath(cm, m.Center(20, 10), m.Center(80, 10), {20000, seed})->size(),
              path->size());
  }
}

double PathLength(const std::vector<Eigen::Vector2d>& path) {
  double len = 0.0;
  for (size_t i = 1; i < path.size(); ++i) len += (path[i] - path[i - 1]).norm();
  return len;
}

TEST(PathPlanner, TheWavefrontGuideKeepsTheShortWayAroundAnObstacle) {
  // A 2 x 2.25 m block in a 6 x 5 m room, start and goal level with its upper part: the way
  // over it is about 5 m, the way under it about 9 m. RRT-Connect alone takes whichever way its
  // trees meet first, and a shortcut cannot change the way round; with the wavefront's grid path
  // as the guide, the path takes the short way (about the 8-connected grid path's length).
  std::vector<std::string> rows;  // first row = top
  for (int r = 0; r < 100; ++r) {
    std::string row(120, '.');
    row[0] = row[119] = '#';
    if (r == 0 || r == 99) row = std::string(120, '#');
    if (r >= 25 && r < 70) row.replace(40, 40, std::string(40, '#'));
    rows.push_back(row);
  }
  const MapSnapshot m = Draw(rows);
  const Costmap cm = InflatedCostmap(m, 0.18, 0.05);
  const Eigen::Vector2i from(20, 66), to(100, 66);
  const Wavefront wf = ComputeWavefront(cm, from);
  const std::vector<Eigen::Vector2d> guide = wf.PathTo(to.x(), to.y());
  ASSERT_FALSE(guide.empty());
  const double shortest = wf.Cost(to.x(), to.y());
  int long_way_unguided = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    PathPlannerOptions o{20000, seed};
    const Eigen::Vector2d a = m.Center(from.x(), from.y()), b = m.Center(to.x(), to.y());
    const auto guided = PlanPath(cm, a, b, o, guide);
    ASSERT_TRUE(guided.has_value()) << seed;
    EXPECT_LE(PathLength(*guided), 1.01 * shortest) << "seed " << seed;
    const auto free = PlanPath(cm, a, b, o);
    ASSERT_TRUE(free.has_value()) << seed;
    long_way_unguided += PathLength(*free) > 1.3 * shortest;
  }
  std::printf("shortest %.2f m; unguided RRT-Connect took the long way in %d of 20 seeds\n",
              shortest, long_way_unguided);
}

TEST(PathPlanner, SegmentFreeChecksEveryCellTheSegmentCrosses) {
  // Against a brute-force dense sampling (200 points per cell of length) on random maps:
  // the traversal finds a blocked cell exactly when some sample lies in one.
  std::mt19937 rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    MapSnapshot m = RandomMap(rng, 30, 25);
    m.origin = {-0.3, 0.2};
    const Costmap cm = InflatedCostmap(m, 0.0);
    std::uniform_real_distribution<double> x(-0.3, 1.2), y(0.2, 1.45);
    for (int s = 0; s < 200; ++s) {
      const Eigen::Vector2d a(x(rng), y(rng));
      Eigen::Vector2d b(x(rng), y(rng));
      if (s % 4 == 0) b.y() = a.y();  // axis-parallel segments too
      if (s % 4 == 1) b.x() = a.x();
      const int samples = 1 + static_cast<int>(200.0 * (b - a).norm() / m.resolution);
      bool free = true;
      for (int k = 0; k <= samples && free; ++k) {
        const Eigen::Vector2i c = m.CellOf(a + (b - a) * (static_cast<double>(k) / samples));
        free = cm.Traversable(c.x(), c.y());
      }
      EXPECT_EQ(SegmentFree(cm, a, b), free) << "trial " << trial << " segment " << s;
    }
  }
}

TEST(PathPlanner, NoApproximateSolutions) {
  // The goal lies in a closed box: OMPL would report an approximate path; we report none.
  std::vector<std::string> rows(60, std::string(60, '.'));
  rows[0] = rows[59] = std::string(60, '#');
  for (auto& r : rows) r[0] = r[59] = '#';
  for (int r = 35; r < 55; ++r)
    rows[static_cast<size_t>(r)][35] = rows[static_cast<size_t>(r)][55] = '#';
  rows[35].replace(35, 21, std::string(21, '#'));
  rows[54].replace(35, 21, std::string(21, '#'));
  const MapSnapshot m = Draw(rows);
  const Costmap cm = InflatedCostmap(m, 0.1, 0.0);
  EXPECT_FALSE(PlanPath(cm, m.Center(10, 10), m.Center(45, 15), {3000, 1}).has_value());
}

}  // namespace
}  // namespace rbpf::exploration
