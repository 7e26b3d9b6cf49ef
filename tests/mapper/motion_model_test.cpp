#include "mapper/motion_model.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace rbpf::mapper {
namespace {

TEST(MotionModel, SigmasFollowTheFormula) {
  const MotionModel m(0.1, 0.2, 0.3, 0.4);
  const Eigen::Vector3d s = m.Sigmas({1.0, 0.5, 0.25});
  EXPECT_NEAR(s.x(), 0.1 * 1.0 + 0.2 * 0.25 + 0.03 * 0.5, 1e-12);
  EXPECT_NEAR(s.y(), 0.1 * 0.5 + 0.2 * 0.25 + 0.03 * 1.0, 1e-12);
  EXPECT_NEAR(s.z(), 0.4 * 0.25 + 0.3 * std::sqrt(1.25), 1e-12);
  const Eigen::Vector3d z = m.Sigmas({0.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(z.x(), MotionModel::kMinSigmaXy);
  EXPECT_DOUBLE_EQ(z.z(), MotionModel::kMinSigmaTheta);
}

// Sample mean and covariance of the increment, in the previous frame, against the closed form.
TEST(MotionModel, SampleMomentsMatchClosedForm) {
  const MotionModel m(0.1, 0.1, 0.2, 0.2);
  const Pose2 prev{2.0, -1.0, 0.7}, u{0.8, 0.1, 0.3};
  std::mt19937_64 rng(11);
  const int n = 200000;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  std::vector<Eigen::Vector3d> d(n);
  for (int k = 0; k < n; ++k) {
    const Pose2 local = Between(prev, m.Sample(prev, u, rng));
    d[static_cast<size_t>(k)] = {local.x, local.y, local.theta};
    mean += d[static_cast<size_t>(k)];
  }
  mean /= n;
  for (const auto& v : d) cov += (v - mean) * (v - mean).transpose();
  cov /= n - 1;
  const Eigen::Vector3d s = m.Sigmas(u);
  EXPECT_NEAR(mean.x(), u.x, 4 * s.x() / std::sqrt(n));
  EXPECT_NEAR(mean.y(), u.y, 4 * s.y() / std::sqrt(n));
  EXPECT_NEAR(mean.z(), u.theta, 4 * s.z() / std::sqrt(n));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::sqrt(cov(i, i)), s[i], 0.01 * s[i]);
  EXPECT_NEAR(cov(0, 1), 0.0, 0.02 * s.x() * s.y());
  EXPECT_NEAR(cov(0, 2), 0.0, 0.02 * s.x() * s.z());
}

TEST(MotionModel, LogDensityIsTheGaussian) {
  const MotionModel m(0.1, 0.1, 0.2, 0.2);
  const Pose2 prev{1.0, 2.0, -0.4}, u{0.5, 0.0, 0.1};
  const Eigen::Vector3d s = m.Sigmas(u);
  const Pose2 at_mean = prev * u;
  const double peak = -std::log(s.prod()) - 1.5 * std::log(2 * M_PI);
  EXPECT_NEAR(m.LogDensity(prev, u, at_mean), peak, 1e-9);
  const Pose2 off = prev * Pose2{u.x + s.x(), u.y, u.theta};
  EXPECT_NEAR(m.LogDensity(prev, u, off), peak - 0.5, 1e-9);
}

// The density bound to (prev, u) gives LogDensity's values bit for bit, which are the Gaussian
// of the increment Between(prev, x) written out; and PointTransform maps points as Pose2 does.
TEST(MotionModel, BoundDensityEqualsTheIncrementForm) {
  const MotionModel m(0.1, 0.1, 0.2, 0.2);
  const Pose2 prev{1.0, 2.0, 3.1}, u{0.3, -0.05, 0.2};
  const MotionModel::Density density(m, prev, u);
  const Eigen::Vector3d s = m.Sigmas(u);
  for (const Pose2& x : {Pose2{1.2, 2.1, -3.1}, Pose2{0.7, 1.8, 2.9}, Pose2{1.0, 2.0, 3.1}}) {
    const Pose2 d = Between(prev, x);
    const Eigen::Vector3d r((d.x - u.x) / s.x(), (d.y - u.y) / s.y(),
                            NormalizeAngle(d.theta - u.theta) / s.z());
    const double expected = -0.5 * r.squaredNorm() - std::log(s.prod()) - 1.5 * std::log(2 * M_PI);
    EXPECT_EQ(density(x), expected);
    EXPECT_EQ(m.LogDensity(prev, u, x), expected);
    const Eigen::Vector2d p(x.x, x.theta);
    EXPECT_EQ(PointTransform(prev)(p), prev * p);
  }
}

}  // namespace
}  // namespace rbpf::mapper
