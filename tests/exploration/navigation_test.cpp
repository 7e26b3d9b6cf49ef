#include "exploration/navigation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "exploration/explorer.h"
#include "sim/follower.h"
#include "sim/sim_test_util.h"
#include "sim/simulator.h"

namespace rbpf::exploration {
namespace {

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
    collided = false;
    for (int k = 0; k < 6000 && recovery.active(); ++k) {
      const sim::Twist cmd = recovery.Step(s.odometry(), scan ? &*scan : nullptr, collided);
      const sim::StepOutput out = s.Step(cmd);
      scan.reset();
      if (out.scan) scan = out.scan->scan;
      collided = out.collided;
    }
    EXPECT_FALSE(recovery.active());
    EXPECT_TRUE(recovery.succeeded());
    EXPECT_EQ(s.robot().collisions(), contacts);  // no new contact
    const Pose2 p = s.truth();
    const double clearance =
        std::min({p.x - 1.0, 4.0 - p.x, p.y - 1.0, 4.0 - p.y}) - world.options().robot.radius_m;
    EXPECT_GT(clearance, 0.1) << p.x << " " << p.y;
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

// rbpf-explore's mapper profile sits between the mapper's defaults and the user's settings.
TEST(ExplorationMapperProfile, AppliesOverTheDefaultsAndUnderTheUser) {
  const mapper::MapperOptions d = mapper::LoadMapperOptions("", {});
  const mapper::MapperOptions e = LoadExplorationMapperOptions("", {});
  EXPECT_EQ(d.proposal.mode_prior, 0.0);
  EXPECT_EQ(e.proposal.mode_prior, 1.0);
  EXPECT_FALSE(e.odometry_correction.enabled);
  EXPECT_EQ(e.particles, d.particles);
  const mapper::MapperOptions u = LoadExplorationMapperOptions("", {"proposal.modePrior=0.25"});
  EXPECT_EQ(u.proposal.mode_prior, 0.25);
}

}  // namespace
}  // namespace rbpf::exploration
