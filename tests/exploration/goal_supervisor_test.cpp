// The goal supervisor (goal_supervisor.cpp) on a mapper grid drawn by scans, driving a scripted
// Navigation (any navigation, not the simulator's): a goal sent and logged, checked when the map
// changes, contacts that set a goal aside only the second time, escapes asked for and counted,
// and the end of exploration.
#include "exploration/goal_supervisor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "exploration/navigation.h"
#include "exploration/test_maps.h"
#include "mapper/occupancy_grid.h"

namespace rbpf::exploration {
namespace {

using testing::Circle;

// A navigation whose outcomes the test sets: End(status) ends the goal, FinishEscape(ok) the
// escape. `can_escape` false: a stack without escapes (the Navigation defaults).
class ScriptedNavigation : public Navigation {
 public:
  void SendGoal(const Pose2& goal, const std::vector<Eigen::Vector2d>& path) override {
    goal_ = goal;
    path_ = path;
    status_ = NavStatus::kActive;
    ++sent;
  }
  void Cancel() override {
    if (status_ == NavStatus::kActive) status_ = NavStatus::kPreemptedByUs;
  }
  NavStatus status() const override { return status_; }
  bool StartEscape(double toward) override {
    if (!can_escape) return false;
    escaping_ = true;
    towards.push_back(toward);
    return true;
  }
  bool escaping() const override { return escaping_; }
  bool escape_succeeded() const override { return escape_ok_; }

  void End(NavStatus s) { status_ = s; }
  void FinishEscape(bool ok) {
    escaping_ = false;
    escape_ok_ = ok;
  }
  const Pose2& goal() const { return goal_; }
  const std::vector<Eigen::Vector2d>& path() const { return path_; }

  bool can_escape = true;
  int sent = 0;
  std::vector<double> towards;

 private:
  NavStatus status_ = NavStatus::kIdle;
  bool escaping_ = false, escape_ok_ = false;
  Pose2 goal_;
  std::vector<Eigen::Vector2d> path_;
};

struct Logged {
  std::string reason;
  long number;
  DecisionStatus status;
};

struct Fixture {
  Fixture() : planner(Config(), MakeFrontierStrategy(15.0)) {
    events.decision = [this](const Decision& d, const std::string& reason, const Pose2&,
                             long number) {
      logged.push_back({reason, number, d.status});
    };
    events.goal_sent = [this](const Candidate&) { ++sent; };
    events.goal_closed = [this]() { ++closed; };
    // Free space to 1.3 m all around, unknown beyond: a frontier ring.
    grid.IntegrateScan({0.0, 0.0}, Circle(1.3, 720), std::vector<bool>(720, false));
    robot.odom = robot.estimate = Pose2{0.2, 0.0, 0.0};
  }
  static PlannerConfig Config() {
    PlannerConfig cfg;
    cfg.robot_radius_m = 0.1;
    cfg.safety_margin_m = 0.0;
    return cfg;
  }

  ExplorationPlanner planner;
  ScriptedNavigation nav;
  GoalSupervisor::Events events;
  std::vector<Logged> logged;
  int sent = 0, closed = 0;
  mapper::OccupancyGrid grid{mapper::GridParams{}};
  RobotState robot;
};

TEST(GoalSupervisor, SendsLogsChecksAndEndsWhenTheFrontierIsGone) {
  Fixture f;
  GoalSupervisor supervisor(f.planner, f.nav, SupervisorOptions{}, f.events);
  ASSERT_TRUE(supervisor.Due());  // the first decision
  EXPECT_FALSE(supervisor.Decide(f.grid, f.robot, nullptr).has_value());
  ASSERT_TRUE(supervisor.has_goal());
  ASSERT_EQ(f.logged.size(), 1u);
  EXPECT_EQ(f.logged[0].reason, "start");
  EXPECT_EQ(f.logged[0].number, 0);
  EXPECT_EQ(f.sent, 1);
  EXPECT_EQ(f.nav.sent, 1);
  EXPECT_EQ(f.closed, 1);  // the (empty) bookkeeping of the goal before the first
  EXPECT_EQ(supervisor.decisions(), 1);
  // The navigation got the planner's goal and its path from the robot.
  EXPECT_GT(f.nav.goal().translation().norm(), 0.8);  // out at the frontier
  EXPECT_EQ(f.nav.goal().translation(), supervisor.goal().goal.translation());
  ASSERT_GE(f.nav.path().size(), 2u);
  EXPECT_LT((f.nav.path().front() - f.robot.estimate.translation()).norm(), 0.1);
  EXPECT_FALSE(supervisor.Due());  // nothing to do until the map changes

  // While the navigation drives, the goal stays.
  f.robot.now_s = 0.1;
  EXPECT_FALSE(supervisor.Update(f.robot).has_value());
  EXPECT_TRUE(supervisor.has_goal());
  EXPECT_FALSE(supervisor.Due());

  // The map closes around the robot (walls on a circle of 1.5 m): the goal's frontier is gone,
  // so the check cancels it, and the next decision finds nothing left: complete.
  f.grid.IntegrateScan({0.0, 0.0}, Circle(1.5, 720), std::vector<bool>(720, true));
  supervisor.MapUpdated();
  ASSERT_TRUE(supervisor.Due());
  EXPECT_FALSE(supervisor.Decide(f.grid, f.robot, nullptr).has_value());  // the check
  EXPECT_FALSE(supervisor.has_goal());
  EXPECT_EQ(f.nav.status(), NavStatus::kPreemptedByUs);
  ASSERT_TRUE(supervisor.Due());
  const auto ended = supervisor.Decide(f.grid, f.robot, nullptr);
  ASSERT_TRUE(ended.has_value());
  EXPECT_EQ(*ended, Termination::kComplete);
  ASSERT_EQ(f.logged.size(), 2u);
  EXPECT_EQ(f.logged[1].reason, "goal-explored");
  EXPECT_EQ(f.logged[1].number, 1);
  EXPECT_EQ(f.logged[1].status, DecisionStatus::kComplete);
  EXPECT_EQ(supervisor.decision_seconds().size(), 3u);  // two decisions and a check
  EXPECT_EQ(f.planner.set_aside_count(), 0u);           // preempted by us: not a failure
}

// A contact ends the goal and asks for an escape; no decision is due while the escape runs. The
// first contact on the way to a goal does not set it aside, the second does; an ordinary abort
// sets it aside at once. The escapes are counted when they end.
TEST(GoalSupervisor, TheSecondContactOnTheWayToAGoalSetsItAside) {
  Fixture f;
  GoalSupervisor supervisor(f.planner, f.nav, SupervisorOptions{}, f.events);
  ASSERT_FALSE(supervisor.Decide(f.grid, f.robot, nullptr).has_value());
  const Eigen::Vector2d first = f.nav.goal().translation();

  f.nav.End(NavStatus::kAbortedContact);
  EXPECT_FALSE(supervisor.Update(f.robot).has_value());
  EXPECT_FALSE(supervisor.has_goal());
  EXPECT_TRUE(f.nav.escaping());
  ASSERT_EQ(f.nav.towards.size(), 1u);
  EXPECT_TRUE(std::isnan(f.nav.towards[0]));  // no preferred heading after a contact
  EXPECT_FALSE(supervisor.Due());             // not while escaping
  EXPECT_EQ(f.planner.set_aside_count(), 0u);
  EXPECT_FALSE(supervisor.Update(f.robot).has_value());  // still escaping
  EXPECT_EQ(supervisor.escapes(), 0);
  f.nav.FinishEscape(true);
  EXPECT_FALSE(supervisor.Update(f.robot).has_value());
  EXPECT_EQ(supervisor.escapes(), 1);
  ASSERT_TRUE(supervisor.Due());

  // The same goal again (nothing changed), and a second contact on the way: set aside.
  ASSERT_FALSE(supervisor.Decide(f.grid, f.robot, nullptr).has_value());
  EXPECT_EQ(f.nav.goal().translation(), first);
  EXPECT_EQ(f.logged.back().reason, "contact");
  f.nav.End(NavStatus::kAbortedTooClose);  // "too close" counts as a contact
  EXPECT_FALSE(supervisor.Update(f.robot).has_value());
  EXPECT_EQ(f.planner.set_aside_count(), 1u);
  f.nav.FinishEscape(true);
  EXPECT_FALSE(supervisor.Update(f.robot).has_value());

  // The next goal is another one; an ordinary abort sets it aside at once, without an escape.
  ASSERT_FALSE(supervisor.Decide(f.grid, f.robot, nullptr).has_value());
  EXPECT_EQ(f.logged.back().reason, "too-close");
  EXPECT_GT((f.nav.goal().translation() - first).norm(), 0.3);
  f.nav.End(NavStatus::kAbortedUnreachable);
  EXPECT_FALSE(supervisor.Update(f.robot).has_value());
  EXPECT_FALSE(f.nav.escaping());
  EXPECT_EQ(f.planner.set_aside_count(), 2u);
  EXPECT_TRUE(supervisor.Due());
  EXPECT_EQ(supervisor.escapes(), 2);
}

// Five escapes in a row that do not clear the contact end exploration `stuck`.
TEST(GoalSupervisor, FiveFailedEscapesInARowAreStuck) {
  Fixture f;
  GoalSupervisor supervisor(f.planner, f.nav, SupervisorOptions{}, f.events);
  std::optional<Termination> end;
  for (int k = 0; k < 5 && !end; ++k) {
    ASSERT_FALSE(supervisor.Decide(f.grid, f.robot, nullptr).has_value()) << k;
    f.nav.End(NavStatus::kAbortedContact);
    ASSERT_FALSE(supervisor.Update(f.robot).has_value()) << k;
    ASSERT_TRUE(f.nav.escaping()) << k;
    f.nav.FinishEscape(false);
    end = supervisor.Update(f.robot);
  }
  ASSERT_TRUE(end.has_value());
  EXPECT_EQ(*end, Termination::kStuck);
  EXPECT_EQ(supervisor.escapes(), 5);
}

// A navigation without escapes (a robot's stack that runs its own recoveries): after a contact
// the supervisor decides again at once; the contact rule (aside the second time) still holds.
TEST(GoalSupervisor, WithoutEscapesAContactLeadsStraightToTheNextDecision) {
  Fixture f;
  f.nav.can_escape = false;
  GoalSupervisor supervisor(f.planner, f.nav, SupervisorOptions{}, f.events);
  ASSERT_FALSE(supervisor.Decide(f.grid, f.robot, nullptr).has_value());
  f.nav.End(NavStatus::kAbortedContact);
  EXPECT_FALSE(supervisor.Update(f.robot).has_value());
  EXPECT_TRUE(supervisor.Due());
  EXPECT_EQ(f.planner.set_aside_count(), 0u);
  EXPECT_EQ(supervisor.escapes(), 0);
  ASSERT_FALSE(supervisor.Decide(f.grid, f.robot, nullptr).has_value());
  f.nav.End(NavStatus::kAbortedContact);
  EXPECT_FALSE(supervisor.Update(f.robot).has_value());
  EXPECT_EQ(f.planner.set_aside_count(), 1u);
}

}  // namespace
}  // namespace rbpf::exploration
