#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "exploration/explorer.h"
#include "exploration/frontier.h"
#include "exploration/navigation_grid.h"
#include "exploration/path_planner.h"
#include "exploration/planner.h"
#include "mapper/carmen_log.h"
#include "mapper/error.h"
#include "mapper/options.h"
#include "sim/sim_test_util.h"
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

// Free rays from the origin to `ends` (no hits) integrated into a mapper grid.
void IntegrateFreeRays(mapper::OccupancyGrid& grid, const std::vector<Eigen::Vector2d>& ends) {
  grid.IntegrateScan({0.0, 0.0}, ends, std::vector<bool>(ends.size(), false));
}

// Ray ends across a 2 m wide corridor along x, at distance `x`.
std::vector<Eigen::Vector2d> CorridorEnds(double x) {
  std::vector<Eigen::Vector2d> ends;
  for (double y = -0.9; y <= 0.91; y += 0.05) ends.emplace_back(x, y);
  return ends;
}

// `n` points evenly on a circle of `radius` about the origin.
std::vector<Eigen::Vector2d> Circle(double radius, int n) {
  std::vector<Eigen::Vector2d> points;
  for (int k = 0; k < n; ++k)
    points.emplace_back(radius * std::cos(2.0 * M_PI * k / n),
                        radius * std::sin(2.0 * M_PI * k / n));
  return points;
}

// A planner configuration for a 0.1 m robot without safety margin.
PlannerConfig SmallRobot() {
  PlannerConfig cfg;
  cfg.robot_radius_m = 0.1;
  cfg.safety_margin_m = 0.0;
  return cfg;
}

TEST(Planner, SetAsideGoalsComeBackWhenTheMapAroundThemChanges) {
  // Drive the planner on a real mapper grid: a corridor whose far end is unknown.
  mapper::OccupancyGrid grid{mapper::GridParams{}};
  IntegrateFreeRays(grid, CorridorEnds(4.0));  // a 2 m wide corridor
  ExplorationPlanner planner(SmallRobot(), MakeFrontierStrategy(15.0));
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
  IntegrateFreeRays(grid, CorridorEnds(6.0));
  d = planner.Decide(grid, Pose2{0.2, 0.0, 0.0});
  for (const auto& rc : d.ranked)
    EXPECT_EQ(rc.rejected.find("aborted-unreachable"), std::string::npos);
}

// The explorer's last round: goals that failed come back whatever the map around them; a goal
// reached without resolving its frontier stays aside.
TEST(Planner, ForgetFailuresBringsBackTheFailedGoalsOnly) {
  mapper::OccupancyGrid grid{mapper::GridParams{}};
  IntegrateFreeRays(grid, CorridorEnds(4.0));
  ExplorationPlanner planner(SmallRobot(), MakeFrontierStrategy(15.0));
  ASSERT_EQ(planner.Decide(grid, Pose2{0.2, 0.0, 0.0}).status, DecisionStatus::kGoal);
  planner.SetAside({1.0, 0.0}, "succeeded");
  planner.SetAside({2.0, 0.0}, "aborted-stuck");
  planner.SetAside({3.0, 0.0}, "no-exact-path");
  EXPECT_EQ(planner.ForgetFailures(), 2u);
  EXPECT_EQ(planner.set_aside_count(), 1u);
  EXPECT_EQ(planner.ForgetFailures(), 0u);
}

TEST(Planner, EveryGoalOfAFrontierTriedMeansNoReachableGoalWithTheFrontierCounted) {
  // The corridor of the test above: its goals set aside one by one as they are chosen.
  mapper::OccupancyGrid grid{mapper::GridParams{}};
  IntegrateFreeRays(grid, CorridorEnds(4.0));
  ExplorationPlanner planner(SmallRobot(), MakeFrontierStrategy(15.0));
  Decision d = planner.Decide(grid, Pose2{0.2, 0.0, 0.0});
  for (int k = 0; k < 200 && d.status == DecisionStatus::kGoal; ++k) {
    planner.SetAside(d.best()->goal.translation(), "aborted-unreachable");
    d = planner.Decide(grid, Pose2{0.2, 0.0, 0.0});
  }
  EXPECT_EQ(d.status, DecisionStatus::kNoReachableGoal);
  EXPECT_GE(d.frontiers_tried, 1u);
  EXPECT_EQ(d.reachable_frontiers, 0u);
  EXPECT_TRUE(d.placed);  // the explorer ends such a run `complete` after its escapes
}

TEST(Planner, BoxedInByTheObstacleLayerIsNotComplete) {
  // A disc of known free space, 3 m in radius, its edge a frontier; the robot at its centre
  // inside a ring of what the scans see (1 m away): nothing is reachable through the costmap,
  // the map alone reaches the frontier, so the robot is boxed in, not done.
  mapper::OccupancyGrid grid{mapper::GridParams{}};
  IntegrateFreeRays(grid, Circle(3.0, 720));
  ExplorationPlanner planner(SmallRobot(), MakeFrontierStrategy(15.0));
  planner.SetObstacles(Circle(1.0, 400));
  const Decision boxed = planner.Decide(grid, Pose2{0.0, 0.0, 0.0});
  EXPECT_EQ(boxed.status, DecisionStatus::kNoReachableGoal);
  EXPECT_FALSE(boxed.placed);
  EXPECT_GT(boxed.frontiers, 0u);
  planner.SetObstacles({});
  EXPECT_EQ(planner.Decide(grid, Pose2{0.0, 0.0, 0.0}).status, DecisionStatus::kGoal);
}

TEST(Planner, CutOffFromWhereItHasBeenIsNotComplete) {
  // A disc of known free space, 3 m in radius, its edge a frontier, with a wall ring 1 m
  // around the centre. From inside the ring nothing is left to explore on the map; but the
  // robot stood outside it at earlier decisions, so the map (not the world) shuts it in.
  auto ring_map = [] {
    mapper::OccupancyGrid grid{mapper::GridParams{}};
    IntegrateFreeRays(grid, Circle(3.0, 720));
    for (int k = 0; k < 5; ++k) grid.IntegrateHits(Circle(1.0, 400));
    return grid;
  };
  const mapper::OccupancyGrid grid = ring_map();
  {
    ExplorationPlanner fresh(SmallRobot(), MakeFrontierStrategy(15.0));
    const Decision d = fresh.Decide(grid, Pose2{0.0, 0.0, 0.0}, false);
    EXPECT_EQ(d.status, DecisionStatus::kComplete);  // no history: nothing says otherwise
    EXPECT_FALSE(d.cut_off);
  }
  ExplorationPlanner planner(SmallRobot(), MakeFrontierStrategy(15.0));
  for (const Eigen::Vector2d& p : Circle(2.0, 6))
    ASSERT_EQ(planner.Decide(grid, Pose2{p.x(), p.y(), 0.0}, false).status, DecisionStatus::kGoal);
  const Decision d = planner.Decide(grid, Pose2{0.0, 0.0, 0.0}, false);
  EXPECT_EQ(d.status, DecisionStatus::kNoReachableGoal);
  EXPECT_TRUE(d.cut_off);
  EXPECT_FALSE(d.placed);
  EXPECT_EQ(d.reachable_frontiers, 0u);
  // With the filter: the path of the particle whose map it is says where the robot has been,
  // on a planner without history. A particle of another map says nothing.
  mapper::TrajectoryNodePtr node;
  int step = 0;
  for (const Eigen::Vector2d& p : Circle(2.0, 12))
    node = std::make_shared<mapper::TrajectoryNode>(Pose2{p.x(), p.y(), 0.0}, step++, node);
  node = std::make_shared<mapper::TrajectoryNode>(Pose2{0.0, 0.0, 0.0}, step++, node);
  const mapper::OccupancyGrid other = ring_map();
  for (const mapper::OccupancyGrid* m : {&grid, &other}) {
    FilterState filter;
    filter.particles.push_back(ParticleView{m, 1.0, Pose2{0.0, 0.0, 0.0}, node.get()});
    ExplorationPlanner fresh(SmallRobot(), MakeFrontierStrategy(15.0));
    const Decision f = fresh.Decide(grid, Pose2{0.0, 0.0, 0.0}, false, &filter);
    EXPECT_EQ(f.cut_off, m == &grid);
    EXPECT_EQ(f.status, m == &grid ? DecisionStatus::kNoReachableGoal : DecisionStatus::kComplete);
  }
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

// --log records what the mapper was given: replaying log.clf in a fresh filter with the run's
// options and seed gives the run's filter again (the ranges are written to 1 mm, the poses to
// 1 um; on `tiny` that moves the final pose by less than a centimetre).
TEST(Explorer, TheRecordedLogReplaysToTheSameFilter) {
  const std::string worlds = std::string(RBPF_SOURCE_DIR) + "/worlds";
  const sim::World world = sim::LoadWorld(worlds + "/tiny/world.yaml", {});
  mapper::MapperOptions mo = LoadExplorationMapperOptions("", {"particles=10"});
  const ExplorerOptions eo = LoadExplorerOptions("", {"maxTime=120", "strategy=frontier"});
  ExplorationRun run(world, mo, eo, 3);
  run.RecordLog({"test"});
  const ExplorationResult r = run.Run();
  const std::string dir = sim::testing::TempDir("log");
  run.Write(dir, r);
  mo.seed = 3;
  mapper::RbpfSlam replay(mo);
  mapper::CarmenReader reader(dir + "/log.clf", {mo.beam_angles, std::nullopt, true});
  std::size_t scans = 0;
  while (auto scan = reader.Next()) {
    replay.AddScan(*scan);
    ++scans;
  }
  EXPECT_EQ(reader.malformed(), 0u);
  EXPECT_GT(scans, 50u);  // a whole exploration of tiny, not a few scans
  EXPECT_EQ(replay.stats().updates, run.slam().stats().updates);
  const Pose2 a = replay.best().pose, b = run.slam().best().pose;
  EXPECT_NEAR(a.x, b.x, 0.01);
  EXPECT_NEAR(a.y, b.y, 0.01);
  EXPECT_NEAR(a.theta, b.theta, 0.005);

  // trajectory.tum and truth.tum: one pose per update each, and aligned they give the run's ATE.
  auto read_tum = [](const std::string& path) {
    std::vector<Pose2> poses;
    std::FILE* f = std::fopen(path.c_str(), "r");
    EXPECT_NE(f, nullptr) << path;
    if (!f) return poses;
    char line[256];
    while (std::fgets(line, sizeof line, f)) {
      double t, x, y, z, qx, qy, qz, qw;
      if (line[0] == '#') continue;
      EXPECT_EQ(
          std::sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %lf", &t, &x, &y, &z, &qx, &qy, &qz, &qw),
          8)
          << line;
      EXPECT_NEAR(qz * qz + qw * qw, 1.0, 1e-6);
      poses.push_back({x, y, 2.0 * std::atan2(qz, qw)});
    }
    std::fclose(f);
    return poses;
  };
  const std::vector<Pose2> est = read_tum(dir + "/trajectory.tum");
  const std::vector<Pose2> truth = read_tum(dir + "/truth.tum");
  ASSERT_EQ(est.size(), truth.size());
  EXPECT_EQ(est.size(), run.slam().stats().updates);
  EXPECT_NEAR(sim::EvaluateTrajectory(truth, est).ate_rmse_m, r.ate_rmse_m, 1e-5);
}

TEST(Explorer, BadOptionsAreInputErrors) {
  EXPECT_THROW(LoadExplorerOptions("", {"strategy=magic"}), mapper::InputError);
  EXPECT_THROW(LoadExplorerOptions("", {"nosuch=1"}), mapper::InputError);
  EXPECT_THROW(LoadExplorerOptions("", {"maxDistance=-1"}), mapper::InputError);
}

}  // namespace
}  // namespace rbpf::exploration
