#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "exploration/explorer.h"
#include "exploration/frontier.h"
#include "exploration/navigation_grid.h"
#include "exploration/path_planner.h"
#include "exploration/planner.h"
#include "mapper/error.h"
#include "mapper/options.h"
#include "sim/world.h"

namespace rbpf::exploration {
namespace {

// A snapshot drawn by hand: '#' occupied, '.' free, ' ' unknown; first string = top row.
MapSnapshot Draw(const std::vector<std::string>& rows, double res = 0.05) {
  MapSnapshot m;
  m.resolution = res;
  m.height = static_cast<int>(rows.size());
  m.width = static_cast<int>(rows[0].size());
  m.state.resize(static_cast<size_t>(m.width * m.height));
  for (int r = 0; r < m.height; ++r)
    for (int c = 0; c < m.width; ++c) {
      const char ch = rows[static_cast<size_t>(m.height - 1 - r)][static_cast<size_t>(c)];
      m.state[m.Index(c, r)] = ch == '#'   ? CellState::kOccupied
                               : ch == '.' ? CellState::kFree
                                           : CellState::kUnknown;
    }
  return m;
}

MapSnapshot RandomMap(std::mt19937& rng, int w, int h) {
  MapSnapshot m;
  m.width = w;
  m.height = h;
  m.state.resize(static_cast<size_t>(w * h));
  for (auto& s : m.state) {
    const unsigned v = rng() % 10;
    s = v < 1 ? CellState::kOccupied : v < 8 ? CellState::kFree : CellState::kUnknown;
  }
  return m;
}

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

TEST(Planner, SetAsideGoalsComeBackWhenTheMapAroundThemChanges) {
  // Drive the planner on a real mapper grid: a corridor whose far end is unknown.
  mapper::GridParams gp;
  mapper::OccupancyGrid grid(gp);
  std::vector<Eigen::Vector2d> ends;
  std::vector<bool> hit;
  for (double y = -0.9; y <= 0.91; y += 0.05) {  // free rays along a 2 m wide corridor
    ends.emplace_back(4.0, y);
    hit.push_back(false);
  }
  grid.IntegrateScan({0.0, 0.0}, ends, hit);
  PlannerConfig cfg;
  cfg.robot_radius_m = 0.1;
  cfg.safety_margin_m = 0.0;
  ExplorationPlanner planner(cfg, MakeFrontierStrategy(15.0));
  Decision d = planner.Decide(grid, Pose2{0.2, 0.0, 0.0});
  ASSERT_EQ(d.status, DecisionStatus::kGoal);
  const Eigen::Vector2d goal = d.best()->goal.translation();
  planner.SetAside(goal, "aborted-unreachable");
  d = planner.Decide(grid, Pose2{0.2, 0.0, 0.0});
  EXPECT_EQ(planner.set_aside_count(), 1u);
  if (d.best()) {
    EXPECT_GT((d.best()->goal.translation() - goal).norm(), 0.49);
  }
  // The map around the goal changes: the goal is usable again.
  std::vector<Eigen::Vector2d> more;
  std::vector<bool> more_hit;
  for (double y = -0.9; y <= 0.91; y += 0.05) {
    more.emplace_back(6.0, y);
    more_hit.push_back(false);
  }
  grid.IntegrateScan({0.0, 0.0}, more, more_hit);
  d = planner.Decide(grid, Pose2{0.2, 0.0, 0.0});
  for (const auto& rc : d.ranked)
    EXPECT_EQ(rc.rejected.find("aborted-unreachable"), std::string::npos);
}

// Every strategy explores `tiny` completely, and the same seed gives the same run whatever the
// thread count (the information-gain strategy evaluates its actions in parallel).
class TinyExploration : public ::testing::TestWithParam<std::string> {};

TEST_P(TinyExploration, IsCompleteAndReproducible) {
  const std::string worlds = std::string(RBPF_SOURCE_DIR) + "/worlds";
  const sim::World world = sim::LoadWorld(worlds + "/tiny/world.yaml", {});
  mapper::MapperOptions mo = LoadExplorationMapperOptions("", {"particles=10"});
  const ExplorerOptions eo = LoadExplorerOptions("", {"maxTime=600", "strategy=" + GetParam()});
  ExplorationRun a(world, mo, eo, 3);
  const ExplorationResult ra = a.Run();
  EXPECT_EQ(ra.termination, "complete");
  EXPECT_GE(ra.coverage, 0.95);
  EXPECT_EQ(ra.collisions, 0);
  mo.threads = 1;
  ExplorationRun b(world, mo, eo, 3);
  b.Run();
  EXPECT_EQ(a.decisions_jsonl(), b.decisions_jsonl());
  EXPECT_EQ(a.entropy_csv(), b.entropy_csv());
  if (GetParam() == "ig-map" || GetParam() == "ig") {
    EXPECT_NE(a.decisions_jsonl().find("map_gain_bits"), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(Strategies, TinyExploration,
                         ::testing::Values("frontier", "explore-lite", "ig-map", "ig"));

TEST(Explorer, BadOptionsAreInputErrors) {
  EXPECT_THROW(LoadExplorerOptions("", {"strategy=magic"}), mapper::InputError);
  EXPECT_THROW(LoadExplorerOptions("", {"nosuch=1"}), mapper::InputError);
  EXPECT_THROW(LoadExplorerOptions("", {"maxDistance=-1"}), mapper::InputError);
}

}  // namespace
}  // namespace rbpf::exploration
