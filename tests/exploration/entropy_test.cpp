#include "exploration/entropy.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "exploration/options.h"

namespace rbpf::exploration {
namespace {

using mapper::Pose2;
using mapper::TrajectoryNode;

TEST(Entropy, GaussianEntropyMatchesTheClosedForm) {
  const double sx = 0.2, sy = 0.05, st = 0.1;
  Eigen::Matrix3d cov = Eigen::Vector3d(sx * sx, sy * sy, st * st).asDiagonal();
  const double expected =
      0.5 * std::log2(std::pow(2.0 * M_PI * std::exp(1.0), 3) * sx * sx * sy * sy * st * st);
  EXPECT_NEAR(GaussianEntropyBits(cov), expected, 1e-12);
  // Entropy is invariant under rotation of the axes: det is.
  const double a = 0.7;
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  r.topLeftCorner<2, 2>() << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  EXPECT_NEAR(GaussianEntropyBits(r * cov * r.transpose()), expected, 1e-9);
}

TEST(Entropy, PoseCovarianceUsesCircularStatisticsForTheHeading) {
  // Headings straddling +-pi: a tight cloud, not one spread over the whole circle.
  const std::vector<Pose2> poses = {{0, 0, M_PI - 0.05}, {0, 0, -M_PI + 0.05}};
  const Eigen::Matrix3d cov = PoseCovariance(poses, {0.5, 0.5}, {0.0, 0.0});
  EXPECT_NEAR(cov(2, 2), 0.05 * 0.05, 1e-9);
  // The floor keeps a collapsed cloud finite.
  const Eigen::Matrix3d one = PoseCovariance({{1, 2, 3}}, {1.0}, {0.01, 0.005});
  EXPECT_NEAR(one.determinant(), 1e-4 * 1e-4 * 2.5e-5, 1e-20);
}

// The tree walk against brute force: each particle's path through PathTo, a Gaussian per step.
TEST(Entropy, TrajectoryEntropyMatchesPerStepGaussiansOfThePaths) {
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 0.1);
  // A tree: one root, branching at step 1 into two, then each into two more at step 3.
  auto node = [&](const mapper::TrajectoryNodePtr& parent, int step) {
    const Pose2 base = parent ? parent->pose() : Pose2{0, 0, 3.1};
    return std::make_shared<const TrajectoryNode>(
        Pose2{base.x + 1.0 + n(rng), base.y + n(rng), mapper::NormalizeAngle(base.theta + n(rng))},
        step, parent);
  };
  const auto root = node(nullptr, 0);
  std::vector<mapper::TrajectoryNodePtr> leaves;
  for (int b = 0; b < 2; ++b) {
    const auto s1 = node(root, 1);
    const auto s2 = node(s1, 2);
    for (int c = 0; c < 2; ++c) leaves.push_back(node(node(s2, 3), 4));
  }
  const std::vector<double> w = {0.1, 0.2, 0.3, 0.4};
  const PoseEntropyFloor floor{0.01, 0.005};
  double brute = 0.0;
  for (int t = 0; t <= 4; ++t) {
    std::vector<Pose2> poses;
    for (const auto& leaf : leaves)
      poses.push_back(mapper::PathTo(leaf.get())[static_cast<size_t>(t)]->pose());
    brute += GaussianEntropyBits(PoseCovariance(poses, w, floor));
  }
  brute /= 5.0;
  std::vector<const TrajectoryNode*> raw;
  for (const auto& l : leaves) raw.push_back(l.get());
  EXPECT_NEAR(TrajectoryEntropyBits(raw, w, floor), brute, 1e-9);
  // A single particle: every step is the floor.
  EXPECT_NEAR(TrajectoryEntropyBits({raw[0]}, {1.0}, floor),
              GaussianEntropyBits(PoseCovariance({Pose2{}}, {1.0}, floor)), 1e-9);
}

}  // namespace
}  // namespace rbpf::exploration
