#include "loop/sim_navigation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "exploration/navigation.h"
#include "sim/follower.h"
#include "sim/sim_test_util.h"
#include "sim/simulator.h"

namespace rbpf::loop {
namespace {

using exploration::ScanObstacles;

// Clearance against brute force: walk the disc centre along the heading in 1 mm steps until it
// comes within radius + margin of a point ahead of it.
TEST(ContactRecovery, ClearanceMatchesBruteForce) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coord(-1.0, 1.0), angle(-M_PI, M_PI);
  const double radius = 0.18, r = radius + 0.03, max_m = 0.6;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Eigen::Vector2d> pts;
    for (int k = 0; k < 6; ++k) pts.emplace_back(coord(rng), coord(rng));
    const double phi = angle(rng);
    const Eigen::Vector2d u(std::cos(phi), std::sin(phi));
    double brute = max_m;
    for (double t = 0.0; t <= max_m; t += 0.001) {
      bool hit = false;
      for (const auto& p : pts) hit |= p.dot(u) > 0.0 && (p - t * u).norm() < r;
      if (hit) {
        brute = std::max(0.0, t - 0.001);
        break;
      }
    }
    EXPECT_NEAR(ContactRecovery::Clearance(pts, phi, radius, max_m), brute, 0.0015) << trial;
  }
}

// Steps the simulator with the escape's commands until it ends (at most 6000 steps); `scan`: the
// latest scan, handed to the escape until a new one comes.
void DriveEscape(sim::Simulator& s, ContactRecovery& recovery,
                 std::optional<mapper::LaserScan> scan) {
  bool collided = false;
  for (int k = 0; k < 6000 && recovery.active(); ++k) {
    const sim::Twist cmd = recovery.Step(s.odometry(), scan ? &*scan : nullptr, collided);
    const sim::StepOutput out = s.Step(cmd);
    scan.reset();
    if (out.scan) scan = out.scan->scan;
    collided = out.collided;
  }
}

// A robot that drove into a wall (and, in a second case, into a corner) escapes on its scans:
// it ends clear of the wall, without touching anything on the way.
TEST(ContactRecovery, EscapesFromAWallAndACornerWithoutTouching) {
  const std::string dir = sim::testing::TempDir("room");
  const sim::MapBuilder room = sim::testing::SquareRoom(3.0);  // free [1, 4]^2
  for (const Pose2 start : {Pose2{3.7, 2.5, 0.0}, Pose2{3.7, 3.7, 0.785}}) {
    const sim::World world = sim::testing::MakeWorld(
        dir, room,
        "start: {x: " + std::to_string(start.x) + ", y: " + std::to_string(start.y) +
            ", theta: " + std::to_string(start.theta) + "}\n");
    sim::Simulator s(world, 1);
    std::optional<mapper::LaserScan> scan;
    bool collided = false;
    for (int k = 0; k < 500 && !collided; ++k) {  // drive ahead into the wall
      const sim::StepOutput out = s.Step({0.3, 0.0});
      if (out.scan) scan = out.scan->scan;
      collided = out.collided;
    }
    ASSERT_TRUE(collided);
    ASSERT_TRUE(scan.has_value());
    const long contacts = s.robot().collisions();
    ContactRecovery recovery(world.options().robot.radius_m, world.options().robot.max_turn_rate);
    recovery.Start(*scan, s.odometry());
    DriveEscape(s, recovery, std::move(scan));
    EXPECT_FALSE(recovery.active());
    EXPECT_TRUE(recovery.succeeded());
    EXPECT_EQ(s.robot().collisions(), contacts);  // no new contact
    const Pose2 p = s.truth();
    const double clearance =
        std::min({p.x - 1.0, 4.0 - p.x, p.y - 1.0, 4.0 - p.y}) - world.options().robot.radius_m;
    EXPECT_GT(clearance, 0.1) << p.x << " " << p.y;
  }
}

// With a preferred heading behind it (the way back along its track), the escape turns until that
// heading is in view and drives that way; without one it drives ahead (least turning).
TEST(ContactRecovery, APreferredHeadingOutOfViewIsTurnedToAndTaken) {
  const std::string dir = sim::testing::TempDir("room-back");
  const sim::World world = sim::testing::MakeWorld(dir, sim::testing::SquareRoom(3.0),
                                                   "start: {x: 2.5, y: 2.5, theta: 0.0}\n");
  for (const double toward : {std::numeric_limits<double>::quiet_NaN(), M_PI}) {
    sim::Simulator s(world, 1);
    std::optional<mapper::LaserScan> scan;
    for (int k = 0; k < 50 && !scan; ++k)
      if (const sim::StepOutput out = s.Step({0.0, 0.0}); out.scan) scan = out.scan->scan;
    ASSERT_TRUE(scan.has_value());
    ContactRecovery recovery(world.options().robot.radius_m, world.options().robot.max_turn_rate);
    recovery.Start(*scan, s.odometry(), toward);
    DriveEscape(s, recovery, std::move(scan));
    EXPECT_TRUE(recovery.succeeded());
    const double dx = s.truth().x - 2.5;
    if (std::isnan(toward))
      EXPECT_GT(dx, 0.2);
    else
      EXPECT_LT(dx, -0.2);
    EXPECT_NEAR(s.truth().y, 2.5, 0.1);
  }
}

// A scan of a 180-degree laser (181 beams, 8 m) at `odom` that sees the wall x = wall_x (no
// wall: wall_x <= 0, every beam at the maximum range, "no return").
mapper::LaserScan WallScan(const Pose2& odom, double wall_x) {
  mapper::LaserScan scan;
  scan.odom = odom;
  scan.max_range_m = 8.0;
  for (int i = 0; i <= 180; ++i) {
    const double a = (i - 90) * M_PI / 180.0, c = std::cos(odom.theta + a);
    scan.angles_rad.push_back(static_cast<float>(a));
    const double r = wall_x > 0.0 && c > 1e-6 ? (wall_x - odom.x) / c : 8.0;
    scan.ranges_m.push_back(static_cast<float>(std::min(r, 8.0)));
  }
  return scan;
}

// The drive is planned on the scan taken before the turn; a wall that the scans taken on the
// way show across it (out of view when it was planned) ends it short of the wall, and when
// that leaves no drive at all the escape plans again on the scan that sees the wall: it turns
// and drives along it, never within reach of it.
TEST(ContactRecovery, AWallTheDriveRevealsEndsItShort) {
  const double radius = 0.18;
  for (const double wall : {0.0, 0.35, 0.6}) {
    ContactRecovery recovery(radius, 1.0, 0.3);
    recovery.Start(WallScan({0.0, 0.0, 0.0}, 0.0), {0.0, 0.0, 0.0});  // nothing in view: ahead
    Pose2 odom{0.0, 0.0, 0.0};
    double closest = std::numeric_limits<double>::infinity();
    for (int steps = 0; steps < 5000 && recovery.active(); ++steps) {
      const mapper::LaserScan scan = WallScan(odom, wall);
      const sim::Twist cmd = recovery.Step(odom, &scan, false);
      odom = sim::IntegrateArc(odom, cmd.v, cmd.w, 0.01);  // 10 ms steps
      if (wall > 0.0) closest = std::min(closest, wall - odom.x);
    }
    ASSERT_FALSE(recovery.active()) << wall;
    EXPECT_TRUE(recovery.succeeded());
    if (wall == 0.0) {
      EXPECT_NEAR(odom.x, 0.3, 0.01);  // the planned drive, all of it
      EXPECT_NEAR(odom.y, 0.0, 0.02);
    } else if (wall == 0.6) {
      // Clear to 0.6 - 0.21 = 0.39 m: the planned 0.3 m, all of it.
      EXPECT_NEAR(odom.x, 0.3, 0.01);
    } else {
      // Clear to 0.35 - 0.21 = 0.14 m, less 0.05 leaves under 0.05 m: planned again, along the
      // wall.
      EXPECT_GT(std::abs(odom.y), 0.2);
      EXPECT_GT(closest, radius + 0.02);  // never within reach of the wall
    }
  }
}

// Through the corner of a 0.55 m wide L-shaped corridor (the robot is 0.36 m wide), with and
// without the arc check: the follower reaches the end without a contact either way (the check
// must not block a path that is free).
TEST(PathFollower, TheArcCheckLetsAFreePathThroughANarrowCorner) {
  const std::string dir = sim::testing::TempDir("corner");
  sim::MapBuilder m(6.0, 6.0, 0.05, sim::MapBuilder::kOccupied);
  m.Rect(1.0, 1.0, 5.0, 1.55, sim::MapBuilder::kFree);  // along x, 0.55 m wide
  m.Rect(4.45, 1.0, 5.0, 5.0, sim::MapBuilder::kFree);  // then up y
  const std::vector<Eigen::Vector2d> path = {{1.3, 1.27}, {4.72, 1.27}, {4.72, 4.6}};
  long contacts[2];
  for (int check = 0; check < 2; ++check) {
    const sim::World world = sim::testing::MakeWorld(
        dir, m,
        "start: {x: 1.3, y: 1.27, theta: 0.0}\nfollower: {arcCheck: " +
            std::string(check ? "1.0" : "0.0") + ", blockedLookahead: 0.0}\n");
    sim::Simulator s(world, 1);
    const double radius = world.options().robot.radius_m;
    sim::PathFollower f(world.options().follower, world.options().robot, 0.025);
    f.SetPath(path, 0.0);
    const auto free = [&](double x, double y) { return !world.DiscCollides(x, y, radius + 0.02); };
    bool collided = false;
    for (int k = 0; k < 6000 && f.status() == sim::FollowStatus::kRunning; ++k) {
      const sim::StepOutput out = s.Step(f.Step(s.truth(), s.time(), free, collided));
      collided = false;  // count contacts, do not stop on them
      (void)out;
    }
    EXPECT_EQ(f.status(), sim::FollowStatus::kReached) << check;
    contacts[check] = s.robot().collisions();
  }
  EXPECT_EQ(contacts[0], 0);
  EXPECT_EQ(contacts[1], 0);
}

// At the goal the robot turns in place toward the goal's heading until it is within the
// tolerance, no further (a frontier goal faces the unknown; the turn need only bring it into view).
TEST(SimNavigation, TurnsAtTheGoalOnlyUntilItsHeadingIsWithinTheTolerance) {
  const std::string dir = sim::testing::TempDir("turn");
  sim::MapBuilder m(4.0, 4.0, 0.05, sim::MapBuilder::kFree);
  const sim::World world = sim::testing::MakeWorld(dir, m, "start: {x: 2.0, y: 2.0, theta: 0.0}\n");
  for (const double tolerance : {0.15, 1.05}) {
    sim::Simulator s(world, 1);
    SimNavigation nav(world.options().follower, world.options().robot, 0.025, 15.0, tolerance);
    nav.SendGoal(Pose2{2.0, 2.0, 2.0}, {{2.0, 2.0}});
    for (int k = 0; k < 2000 && nav.status() == NavStatus::kActive; ++k)
      s.Step(nav.Step({s.time(), s.odometry(), s.truth(), s.robot().velocity(), false}));
    EXPECT_EQ(nav.status(), NavStatus::kSucceeded) << tolerance;
    // Stopped within a few degrees past the tolerance's edge (the turn decelerates to it).
    EXPECT_NEAR(s.truth().theta, 2.0 - tolerance, 0.08) << tolerance;
  }
}

// A goal's progress timer starts when the goal is sent, not when the navigation last drove
// (a goal sent after a long escape or idle spell gets its full timeout). The robot is held
// still, so the goal makes no progress and must end stuck one timeout after it was sent.
TEST(SimNavigation, AGoalSentAfterAnIdleSpellGetsItsWholeProgressTimeout) {
  sim::FollowerOptions follower;
  sim::RobotOptions robot;
  const double timeout = 15.0;
  SimNavigation nav(follower, robot, 0.025, timeout);
  const std::vector<Eigen::Vector2d> path = {{0.0, 0.0}, {3.0, 0.0}};
  SimRobotState still;  // at the origin, facing the path
  nav.SendGoal(Pose2{3.0, 0.0, 0.0}, path);
  still.now_s = 0.0;
  nav.Step(still);
  nav.Cancel();
  ASSERT_EQ(nav.status(), NavStatus::kPreemptedByUs);
  for (double t = 0.1; t < 30.0; t += 0.1) {  // idle
    still.now_s = t;
    nav.Step(still);
  }
  nav.SendGoal(Pose2{3.0, 0.0, 0.0}, path);
  double ended_at = -1.0;
  for (double t = 30.0; t < 60.0 && ended_at < 0.0; t += 0.1) {
    still.now_s = t;
    nav.Step(still);
    if (nav.status() != NavStatus::kActive) ended_at = t;
  }
  EXPECT_EQ(nav.status(), NavStatus::kAbortedStuck);
  EXPECT_NEAR(ended_at, 30.0 + timeout, 0.25);
}

// Through a 0.7 m door on a pose estimate 0.25 m off to one side (the path, planned on that
// estimate, runs 0.1 m from the true door frame): pure pursuit alone touches the frame; with
// the scans the follower keeps clear of it and still reaches the end of the path.
TEST(PathFollower, TheScansKeepAnOffEstimateClearOfADoorFrame) {
  const std::string dir = sim::testing::TempDir("door");
  sim::MapBuilder m(7.0, 5.0, 0.05, sim::MapBuilder::kOccupied);
  m.Rect(1.0, 1.0, 6.0, 4.0, sim::MapBuilder::kFree);
  m.Rect(3.4, 1.0, 3.6, 2.15, sim::MapBuilder::kOccupied);  // the wall, door at y in [2.15, 2.85]
  m.Rect(3.4, 2.85, 3.6, 4.0, sim::MapBuilder::kOccupied);
  const sim::World world =
      sim::testing::MakeWorld(dir, m, "start: {x: 1.5, y: 2.25, theta: 0.0}\n");
  const std::vector<Eigen::Vector2d> path = {{1.5, 2.5}, {5.5, 2.5}};  // in the estimate's frame
  const auto estimate = [](const Pose2& t) { return Pose2{t.x, t.y + 0.25, t.theta}; };
  long contacts[2];
  sim::FollowStatus status[2];
  for (int use_scans = 0; use_scans < 2; ++use_scans) {
    sim::Simulator s(world, 1);
    sim::PathFollower f(world.options().follower, world.options().robot, 0.025);
    f.SetPath(path, 0.0);
    ScanObstacles obstacles;
    Pose2 odom_T_map;
    sim::ScanCheck scans;
    scans.clearance = [&](double x, double y) {
      return obstacles.Clearance(odom_T_map * Eigen::Vector2d(x, y));
    };
    for (int k = 0; k < 6000 && f.status() == sim::FollowStatus::kRunning; ++k) {
      const Pose2 est = estimate(s.truth());
      odom_T_map = s.odometry() * est.inverse();
      scans.velocity = s.robot().velocity();
      const sim::StepOutput out =
          s.Step(f.Step(est, s.time(), nullptr, false, nullptr, use_scans ? &scans : nullptr));
      if (out.scan) obstacles.Add(out.scan->scan);
    }
    contacts[use_scans] = s.robot().collisions();
    status[use_scans] = f.status();
  }
  EXPECT_GT(contacts[0], 0);  // the case is a real one
  EXPECT_EQ(contacts[1], 0);
  EXPECT_EQ(status[1], sim::FollowStatus::kReached);
}

}  // namespace
}  // namespace rbpf::loop
