// Laser-corrected odometry (laser_odometry.cpp; Hähnel et al., IROS 2003): on a drive through the
// test room with biased odometry, the tracked poses follow the true motion far better than the
// odometry does, are unchanged by scans taken without motion, and are deterministic.
#include "mapper/laser_odometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mapper/test_world.h"

namespace rbpf::mapper {
namespace {

struct Drive {
  std::vector<LaserScan> scans;
  std::vector<Pose2> truth;
};

// 80 scans along a loop in the test room; the odometry reads 3 % long and turns 0.01 rad per
// step too much, with noise.
Drive BiasedDrive(std::uint64_t seed) {
  const auto room = testing::TestRoom();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Drive d;
  Pose2 truth{-3.5, -2.5, 0.0}, odom = truth;
  for (int k = 0; k < 80; ++k) {
    d.scans.push_back(testing::MakeScan(room, truth, odom, 0.2 * k));
    d.truth.push_back(truth);
    Pose2 u{0.1, 0.0, 0.02};
    if (testing::CastRay(room, truth.x, truth.y, truth.theta, 80.0) < 1.2) u = {0.02, 0.0, 0.2};
    truth = truth * u;
    odom = odom * Pose2{u.x * 1.03 + 0.002 * n(rng), 0.001 * n(rng), u.theta + 0.01};
  }
  return d;
}

// The relative motion between the first and the k-th pose, as the tracker and the truth see it.
double TranslationError(const Pose2& a0, const Pose2& ak, const Pose2& b0, const Pose2& bk) {
  const Pose2 da = a0.inverse() * ak, db = b0.inverse() * bk;
  return std::hypot(da.x - db.x, da.y - db.y);
}

TEST(LaserOdometry, FollowsTheTrueMotionWhereTheOdometryDrifts) {
  const Drive d = BiasedDrive(1);
  LaserOdometry lo(LoadMapperOptions("", {}));
  std::vector<Pose2> tracked;
  for (const auto& s : d.scans) tracked.push_back(lo.Track(s));
  const size_t last = d.scans.size() - 1;
  const double tracked_err = TranslationError(tracked[0], tracked[last], d.truth[0], d.truth[last]);
  const double odom_err =
      TranslationError(d.scans[0].odom, d.scans[last].odom, d.truth[0], d.truth[last]);
  const double heading_err = std::abs(NormalizeAngle((tracked[0].inverse() * tracked[last]).theta -
                                                     (d.truth[0].inverse() * d.truth[last]).theta));
  EXPECT_GT(odom_err, 0.3);  // the drive is hard for the odometry
  EXPECT_LT(tracked_err, 0.1 * odom_err);
  EXPECT_LT(heading_err, 0.02);
  // The tracked frame starts at the first scan's odometry pose.
  EXPECT_DOUBLE_EQ(tracked[0].x, d.scans[0].odom.x);
  EXPECT_DOUBLE_EQ(tracked[0].theta, d.scans[0].odom.theta);
}

TEST(LaserOdometry, AScanWithoutMotionKeepsThePose) {
  const Drive d = BiasedDrive(2);
  LaserOdometry lo(LoadMapperOptions("", {}));
  for (size_t k = 0; k < 20; ++k) lo.Track(d.scans[k]);
  const Pose2 before = lo.pose();
  LaserScan again = d.scans[19];
  again.timestamp_s += 0.1;
  const Pose2 after = lo.Track(again);
  EXPECT_EQ(after.x, before.x);
  EXPECT_EQ(after.y, before.y);
  EXPECT_EQ(after.theta, before.theta);
}

TEST(LaserOdometry, IsDeterministic) {
  const Drive d = BiasedDrive(3);
  LaserOdometry a(LoadMapperOptions("", {})), b(LoadMapperOptions("", {}));
  for (const auto& s : d.scans) {
    const Pose2 pa = a.Track(s), pb = b.Track(s);
    ASSERT_EQ(pa.x, pb.x);
    ASSERT_EQ(pa.y, pb.y);
    ASSERT_EQ(pa.theta, pb.theta);
  }
}

}  // namespace
}  // namespace rbpf::mapper
