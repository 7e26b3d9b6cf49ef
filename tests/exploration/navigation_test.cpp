// The sensing helpers of the navigation seam (navigation.cpp): the obstacle layer of the recent
// scans, and the robot's own track.
#include "exploration/navigation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "exploration/options.h"
#include "mapper/options.h"

namespace rbpf::exploration {
namespace {

TEST(OdometryTrail, HeadsBackToTheNewestPointFarEnough) {
  OdometryTrail trail;
  EXPECT_TRUE(std::isnan(trail.HeadingBack({0.0, 0.0}, 1.0)));
  for (const double x : {0.0, 0.05, 0.25, 0.5}) trail.Add({x, 0.0});  // 0.05: under 0.1 m on
  EXPECT_EQ(trail.size(), 3u);
  for (int k = 1; k <= 8; ++k) trail.Add({0.5, 0.25 * k});  // then 2 m up along y
  // From (0.5, 2.0): the newest point >= 1 m away is (0.5, 1.0), straight back down.
  EXPECT_NEAR(trail.HeadingBack({0.5, 2.0}, 1.0), -M_PI / 2.0, 1e-12);
  // 2.01 m: (0.5, 0) is 2.0 m away, (0.25, 0) 2.0156 m.
  EXPECT_NEAR(trail.HeadingBack({0.5, 2.0}, 2.01), std::atan2(-2.0, -0.25), 1e-12);
  EXPECT_TRUE(std::isnan(trail.HeadingBack({0.5, 2.0}, 5.0)));
}

// The kept hits against brute force over the last five scans' endpoints (random scans at
// random odometry poses; the oldest scan falls out).
TEST(ScanObstacles, ClearanceMatchesBruteForceOverTheLastScans) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0), range(0.1, 3.0);
  ScanObstacles obstacles(5, 2.0);
  std::vector<std::vector<Eigen::Vector2d>> kept;
  for (int k = 0; k < 12; ++k) {
    mapper::LaserScan scan;
    scan.odom = Pose2{u(rng), u(rng), M_PI * u(rng)};
    scan.robot_T_laser = Pose2{0.1, 0.0, 0.0};
    scan.max_range_m = 2.8;
    std::vector<Eigen::Vector2d> hits;
    for (int b = 0; b < 30; ++b) {
      const double a = -M_PI / 2 + b * M_PI / 29, r = range(rng);
      scan.angles_rad.push_back(static_cast<float>(a));
      scan.ranges_m.push_back(static_cast<float>(r));
      const double rr = scan.ranges_m.back(), aa = scan.angles_rad.back();
      const Eigen::Vector2d in_robot =
          scan.robot_T_laser * Eigen::Vector2d(rr * std::cos(aa), rr * std::sin(aa));
      if (rr < 2.8 && in_robot.norm() <= 2.0) hits.push_back(scan.odom * in_robot);
    }
    obstacles.Add(scan);
    kept.push_back(hits);
    if (kept.size() > 5) kept.erase(kept.begin());
    for (int q = 0; q < 20; ++q) {
      const Eigen::Vector2d p(2.0 * u(rng), 2.0 * u(rng));
      double brute = std::numeric_limits<double>::infinity();
      for (const auto& h : kept)
        for (const auto& x : h) brute = std::min(brute, (x - p).norm());
      EXPECT_NEAR(obstacles.Clearance(p), brute, 1e-6) << k << " " << q;
    }
  }
}

// rbpf-explore's mapper profile sits between the mapper's defaults and the user's settings.
TEST(ExplorationMapperProfile, AppliesOverTheDefaultsAndUnderTheUser) {
  const mapper::MapperOptions d = mapper::LoadMapperOptions("", {});
  const mapper::MapperOptions e = LoadExplorationMapperOptions("", {});
  EXPECT_EQ(d.proposal.mode_prior, 0.0);
  EXPECT_EQ(e.proposal.mode_prior, 1.0);
  EXPECT_FALSE(e.odometry_correction.enabled);
  EXPECT_FALSE(d.proposal.outside_mass);
  EXPECT_TRUE(e.proposal.outside_mass);
  EXPECT_EQ(e.proposal.min_beams, 6);
  EXPECT_EQ(e.particles, d.particles);
  const mapper::MapperOptions u = LoadExplorationMapperOptions("", {"proposal.modePrior=0.25"});
  EXPECT_EQ(u.proposal.mode_prior, 0.25);
}

}  // namespace
}  // namespace rbpf::exploration
