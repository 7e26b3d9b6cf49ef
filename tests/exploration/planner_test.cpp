// The decision planner (planner.cpp): goals set aside and brought back, and when a decision is
// complete.
#include "exploration/planner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "exploration/test_maps.h"
#include "mapper/occupancy_grid.h"
#include "mapper/trajectory_tree.h"

namespace rbpf::exploration {
namespace {

using testing::Circle;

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
  for (const auto& rc : d.ranked) EXPECT_NE(rc.set_aside_why, "aborted-unreachable");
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

}  // namespace
}  // namespace rbpf::exploration
