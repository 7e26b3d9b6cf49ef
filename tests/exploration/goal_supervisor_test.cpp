// The goal supervisor (goal_supervisor.cpp) on a mapper grid drawn by scans: a goal sent and
// logged, driven toward, checked when the map changes, and the end of exploration.
#include "exploration/goal_supervisor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "exploration/test_maps.h"
#include "mapper/occupancy_grid.h"
#include "sim/follower.h"
#include "sim/robot.h"

namespace rbpf::exploration {
namespace {

using testing::Circle;

struct Logged {
  std::string reason;
  long number;
  DecisionStatus status;
};

TEST(GoalSupervisor, SendsLogsChecksAndEndsWhenTheFrontierIsGone) {
  PlannerConfig cfg;
  cfg.robot_radius_m = 0.1;
  cfg.safety_margin_m = 0.0;
  ExplorationPlanner planner(cfg, MakeFrontierStrategy(15.0));
  sim::FollowerOptions follower;
  sim::RobotOptions robot_options;
  SimNavigation nav(follower, robot_options, 0.025, 15.0);
  std::vector<Logged> logged;
  int sent = 0, closed = 0;
  GoalSupervisor::Events events;
  events.decision = [&](const Decision& d, const std::string& reason, const Pose2&, long number) {
    logged.push_back({reason, number, d.status});
  };
  events.goal_sent = [&](const Candidate&) { ++sent; };
  events.goal_closed = [&]() { ++closed; };
  SupervisorOptions so;
  so.robot_radius_m = 0.1;
  GoalSupervisor supervisor(planner, nav, so, events);

  // Free space to 1.3 m all around, unknown beyond: a frontier ring.
  mapper::OccupancyGrid grid{mapper::GridParams{}};
  grid.IntegrateScan({0.0, 0.0}, Circle(1.3, 720), std::vector<bool>(720, false));
  RobotState robot;
  robot.odom = robot.estimate = Pose2{0.2, 0.0, 0.0};
  ASSERT_TRUE(supervisor.Due());  // the first decision
  EXPECT_FALSE(supervisor.Decide(grid, robot, nullptr).has_value());
  ASSERT_TRUE(supervisor.has_goal());
  ASSERT_EQ(logged.size(), 1u);
  EXPECT_EQ(logged[0].reason, "start");
  EXPECT_EQ(logged[0].number, 0);
  EXPECT_EQ(sent, 1);
  EXPECT_EQ(closed, 1);  // the (empty) bookkeeping of the goal before the first
  EXPECT_EQ(supervisor.decisions(), 1);
  EXPECT_GT(supervisor.goal().goal.translation().norm(), 0.8);  // out at the frontier
  EXPECT_FALSE(supervisor.Due());  // nothing to do until the map changes

  // Driving toward it: a forward command, and the goal stays active.
  std::optional<Termination> end;
  robot.now_s = 0.1;
  const sim::Twist cmd = supervisor.Control(robot, &end);
  EXPECT_FALSE(end.has_value());
  EXPECT_TRUE(supervisor.has_goal());
  EXPECT_GE(cmd.v, 0.0);

  // The map closes around the robot (walls on a circle of 1.5 m): the goal's frontier is gone,
  // so the check cancels it, and the next decision finds nothing left: complete.
  grid.IntegrateScan({0.0, 0.0}, Circle(1.5, 720), std::vector<bool>(720, true));
  supervisor.MapUpdated();
  ASSERT_TRUE(supervisor.Due());
  EXPECT_FALSE(supervisor.Decide(grid, robot, nullptr).has_value());  // the check
  EXPECT_FALSE(supervisor.has_goal());
  EXPECT_EQ(nav.status(), NavStatus::kPreemptedByUs);
  ASSERT_TRUE(supervisor.Due());
  const auto ended = supervisor.Decide(grid, robot, nullptr);
  ASSERT_TRUE(ended.has_value());
  EXPECT_EQ(*ended, Termination::kComplete);
  ASSERT_EQ(logged.size(), 2u);
  EXPECT_EQ(logged[1].reason, "goal-explored");
  EXPECT_EQ(logged[1].number, 1);
  EXPECT_EQ(logged[1].status, DecisionStatus::kComplete);
  EXPECT_EQ(supervisor.decision_seconds().size(), 3u);  // two decisions and a check
}

}  // namespace
}  // namespace rbpf::exploration
