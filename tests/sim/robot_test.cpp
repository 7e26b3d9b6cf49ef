#include "sim/robot.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.h"

namespace rbpf::sim {
namespace {

using testing::MakeWorld;
using testing::SquareRoom;
using testing::TempDir;

TEST(Kinematics, ArcsMatchTheClosedForm) {
  // Constant (v, w) for time T is an arc of radius v/w about the ICC.
  const Pose2 p0{1.0, 2.0, 0.3};
  const double v = 0.4, w = 0.5, T = 3.0;
  Pose2 p = p0;
  for (int k = 0; k < 300; ++k) p = IntegrateArc(p, v, w, T / 300);
  const double r = v / w;
  const double cx = p0.x - r * std::sin(p0.theta), cy = p0.y + r * std::cos(p0.theta);
  const double th = p0.theta + w * T;
  EXPECT_NEAR(p.x, cx + r * std::sin(th), 1e-9);
  EXPECT_NEAR(p.y, cy - r * std::cos(th), 1e-9);
  EXPECT_NEAR(p.theta, mapper::NormalizeAngle(th), 1e-9);
  // One big step equals many small ones (the integration is exact).
  const Pose2 q = IntegrateArc(p0, v, w, T);
  EXPECT_NEAR(q.x, p.x, 1e-9);
  EXPECT_NEAR(q.y, p.y, 1e-9);
  // Straight line and turn in place.
  const Pose2 s = IntegrateArc(p0, 0.5, 0.0, 2.0);
  EXPECT_NEAR(s.x, p0.x + std::cos(0.3), 1e-12);
  EXPECT_NEAR(s.y, p0.y + std::sin(0.3), 1e-12);
  const Pose2 t = IntegrateArc(p0, 0.0, 1.0, 1.0);
  EXPECT_DOUBLE_EQ(t.x, p0.x);
  EXPECT_DOUBLE_EQ(t.y, p0.y);
  EXPECT_NEAR(t.theta, 1.3, 1e-12);
}

TEST(Kinematics, VelocityAndAccelerationLimits) {
  const std::string dir = TempDir("lim");
  const World w =
      MakeWorld(dir, SquareRoom(20.0),
                "start: {x: 3, y: 10, theta: 0}\n"
                "robot: {maxSpeed: 0.5, maxAccel: 1.0, maxTurnRate: 1.0, maxTurnAccel: 2.0}\n");
  DiffDrive robot(w, w.options().start);
  robot.Step({5.0, 0.0}, 0.1);
  EXPECT_NEAR(robot.velocity().v, 0.1, 1e-12);  // accel-limited
  for (int k = 0; k < 20; ++k) robot.Step({5.0, 9.0}, 0.1);
  EXPECT_NEAR(robot.velocity().v, 0.5, 1e-12);  // speed-limited
  EXPECT_NEAR(robot.velocity().w, 1.0, 1e-12);
  EXPECT_EQ(robot.collisions(), 0);
}

TEST(Kinematics, NoTunnellingThroughAOneCellWallAtTopSpeed) {
  const std::string dir = TempDir("wall");
  MapBuilder m(6.0, 3.0, 0.05, MapBuilder::kFree);
  m.Rect(3.0, 0.0, 3.05, 3.0, MapBuilder::kOccupied);  // one cell thick
  const World w = MakeWorld(
      dir, m,
      "start: {x: 1, y: 1.5, theta: 0}\nrobot: {radius: 0.1, maxSpeed: 20.0, maxAccel: 100.0}\n");
  DiffDrive robot(w, w.options().start);
  for (int k = 0; k < 200; ++k) robot.Step({20.0, 0.0}, 0.05);  // 1 m per step at top speed
  EXPECT_LT(robot.pose().x, 3.0 - 0.1 + 1e-9);
  EXPECT_GT(robot.pose().x, 3.0 - 0.1 - 0.05);  // stopped within half a cell of the wall
  EXPECT_EQ(robot.collisions(), 1);             // one contact, however long it pushes
  // It can still turn in place and drive away.
  for (int k = 0; k < 40; ++k) robot.Step({0.0, 3.0}, 0.05);
  for (int k = 0; k < 10; ++k) robot.Step({1.0, 0.0}, 0.05);
  EXPECT_LT(robot.pose().x, 2.7);
}

TEST(Odometry, NoiseStatisticsMatchTheModel) {
  // Straight 1 m intervals: trans' = (1 + scale) * 1 + N(0, alpha3); rot1', rot2' ~ N(0, alpha2).
  OdometryNoiseOptions o;
  o.alpha1 = 0.0;
  o.alpha2 = 0.004;
  o.alpha3 = 0.01;
  o.alpha4 = 0.0;
  o.scale_error = 0.02;
  o.heading_drift_rad_per_m = 0.0;
  const int n = 20000;
  double sum_t = 0, sum_t2 = 0, sum_th = 0, sum_th2 = 0;
  for (int k = 0; k < n; ++k) {
    NoisyOdometry odo(o, Pose2{}, static_cast<std::uint64_t>(k));
    odo.Update(Pose2{1.0, 0.0, 0.0});
    const Pose2 p = odo.pose();
    const double t = std::hypot(p.x, p.y);
    sum_t += t;
    sum_t2 += t * t;
    sum_th += p.theta;
    sum_th2 += p.theta * p.theta;
  }
  const double mt = sum_t / n, vt = sum_t2 / n - mt * mt;
  const double mth = sum_th / n, vth = sum_th2 / n - mth * mth;
  EXPECT_NEAR(mt, 1.02, 0.003);
  EXPECT_NEAR(vt, 0.01, 0.0006);
  EXPECT_NEAR(mth, 0.0, 0.002);
  EXPECT_NEAR(vth, 2 * 0.004, 0.0005);  // rot1 + rot2, independent
}

TEST(Odometry, HeadingDriftIsSystematic) {
  OdometryNoiseOptions o;
  o.alpha1 = o.alpha2 = o.alpha3 = o.alpha4 = 0.0;
  o.scale_error = 0.0;
  o.heading_drift_rad_per_m = 0.01;
  NoisyOdometry odo(o, Pose2{}, 1);
  for (int k = 1; k <= 100; ++k) odo.Update(Pose2{0.1 * k, 0.0, 0.0});
  EXPECT_NEAR(odo.pose().theta, 0.1, 1e-9);  // 10 m at 0.01 rad/m
}

}  // namespace
}  // namespace rbpf::sim
