#include "mapper/drift.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace rbpf::mapper {
namespace {

DriftOptions Rates(double xy, double theta, double match = 0.0) {
  DriftOptions o;
  o.enabled = true;
  o.xy_per_sqrt_m = xy;
  o.theta_per_sqrt_m = theta;
  o.theta_per_sqrt_rad = 0.0;
  o.match_scale = match;
  o.reentry_radius_m = 1.0;
  o.reentry_path_m = 5.0;
  o.key_spacing_m = 0.25;
  return o;
}

// Drives from the model's last pose to (x, y) in steps of `h` metres, heading along the way.
Pose2 DriveTo(DriftModel* m, Pose2 from, double x, double y, double h,
              const Eigen::Matrix3d& match = Eigen::Matrix3d::Zero()) {
  const double dx = x - from.x, dy = y - from.y;
  const int n = static_cast<int>(std::lround(std::hypot(dx, dy) / h));
  const double heading = std::atan2(dy, dx);
  Pose2 p = from;
  for (int k = 1; k <= n; ++k) {
    p = {from.x + dx * k / n, from.y + dy * k / n, heading};
    m->Update(p, match);
  }
  return p;
}

// Starts the model at the origin and drives through `waypoints` in steps of 0.1 m.
Pose2 Drive(DriftModel* m, const std::vector<std::pair<double, double>>& waypoints) {
  Pose2 p{0, 0, 0};
  m->Update(p, Eigen::Matrix3d::Zero());
  for (const auto& [x, y] : waypoints) p = DriveTo(m, p, x, y, 0.1);
  return p;
}

TEST(DriftModel, PositionDriftIsARandomWalkInDistance) {
  DriftModel m(Rates(0.02, 0.0));
  Drive(&m, {{4.0, 0.0}});
  // Var = a² · distance on each axis, nothing across.
  EXPECT_NEAR(m.Covariance()(0, 0), 0.02 * 0.02 * 4.0, 1e-12);
  EXPECT_NEAR(m.Covariance()(1, 1), 0.02 * 0.02 * 4.0, 1e-12);
  EXPECT_NEAR(m.Covariance()(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(m.Covariance()(2, 2), 0.0, 1e-15);
  EXPECT_NEAR(m.path_m(), 4.0, 1e-12);
}

TEST(DriftModel, HeadingDriftGrowsLateralErrorWithTheCubeOfDistance) {
  // A heading random walk θ_k = Σ_{j≤k} ε_j, Var ε = b² h, turns into the lateral error
  // y_n = h Σ_{k<n} θ_k: Var y_n = b² h³ Σ_{i,j<n} min(i, j) = b² h³ (n−1) n (2n−1) / 6.
  const double b = 0.01, h = 0.1;
  const int n = 40;
  DriftModel m(Rates(0.0, b));
  m.Update({0, 0, 0}, Eigen::Matrix3d::Zero());
  DriveTo(&m, {0, 0, 0}, n * h, 0.0, h);
  const double var_y = b * b * h * h * h * (n - 1.0) * n * (2.0 * n - 1.0) / 6.0;
  EXPECT_NEAR(m.Covariance()(1, 1), var_y, 1e-12 * var_y + 1e-15);
  EXPECT_NEAR(m.Covariance()(2, 2), b * b * n * h, 1e-12);
  EXPECT_NEAR(m.Covariance()(0, 0), 0.0, 1e-15);  // a heading error moves along-track nothing

  // The same by brute force: simulate the random walk and compare the sample variance.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> eps(0.0, b * std::sqrt(h));
  double sum2 = 0.0;
  const int trials = 20000;
  for (int t = 0; t < trials; ++t) {
    double theta = 0.0, y = 0.0;
    for (int k = 0; k < n; ++k) {
      y += h * theta;
      theta += eps(rng);
    }
    sum2 += y * y;
  }
  EXPECT_NEAR(sum2 / trials, var_y, 0.04 * var_y);  // 20,000 trials: s.e. of the variance 1 %
}

TEST(DriftModel, ScanMatchCovarianceAccumulatesPerUpdate) {
  DriftModel m(Rates(0.0, 0.0, 3.0));
  m.Update({0, 0, 0}, Eigen::Matrix3d::Zero());
  Eigen::Matrix3d match = Eigen::Matrix3d::Zero();
  match.diagonal() << 1e-4, 4e-4, 0.0;
  for (int k = 1; k <= 10; ++k) m.Update({0.5 * k, 0, 0}, match);
  EXPECT_NEAR(m.Covariance()(0, 0), 10 * 3.0 * 1e-4, 1e-12);
  EXPECT_NEAR(m.Covariance()(1, 1), 10 * 3.0 * 4e-4, 1e-12);
}

TEST(DriftModel, ClosingALoopResetsToTheStartAndSmoothsThePathAsABrownianBridge) {
  const double a = 0.05;
  DriftModel m(Rates(a, 0.0));
  // Before the last side reaches the start, drift has grown with the whole path.
  Pose2 p = Drive(&m, {{10, 0}, {10, 10}, {0, 10}, {0, 1.2}});
  EXPECT_EQ(m.reentries(), 0u);
  EXPECT_NEAR(m.Covariance()(0, 0), a * a * 38.8, 1e-9);
  p = DriveTo(&m, p, 0, 0, 0.1);
  // Within 1 m of the start, whose drift is zero: reset there.
  EXPECT_GE(m.reentries(), 1u);
  EXPECT_LT(m.Covariance()(0, 0), a * a * 0.5);
  // The pose half-way round (s = 20 m of the ℓ ≈ 39 m loop closed at the first re-entry) had
  // a² s; the bridge gives a² s (ℓ − s) / ℓ.
  const std::vector<Eigen::Matrix3d>& h = m.History();
  ASSERT_EQ(h.size(), 401u);
  const double l = 39.0;  // the first re-entry: 1.0 m from the start (one step either way)
  EXPECT_NEAR(h[200](0, 0), a * a * 20.0 * (l - 20.0) / l, a * a * 0.05);
  // Nothing is ever pinned below the start's drift, and the history stays a covariance.
  for (const Eigen::Matrix3d& c : h) {
    EXPECT_GE(c(0, 0), 0.0);
    EXPECT_GE(c.determinant(), -1e-18);
  }
}

TEST(DriftModel, DrivingBackAlongACorridorFollowsTheWayIn) {
  const double a = 0.05;
  DriftModel m(Rates(a, 0.0));
  Pose2 p = Drive(&m, {{10, 0}});
  const double at_end = m.Covariance()(0, 0);
  EXPECT_NEAR(at_end, a * a * 10.0, 1e-9);
  // Back out: once more than reentryPath of path separates the robot from its way in, each
  // re-entry gives the drift the way in had there (within the key spacing and radius).
  p = DriveTo(&m, p, 4, 0, 0.1);  // 6 m back: at x = 4 the way in had a² · 4 (or less)
  EXPECT_LE(m.Covariance()(0, 0), a * a * 4.0 + 1e-12);
  EXPECT_GE(m.Covariance()(0, 0), a * a * 3.0 - 1e-12);
  p = DriveTo(&m, p, 0, 0, 0.1);
  EXPECT_LT(m.Covariance()(0, 0), a * a * 1.0 + 1e-12);
}

TEST(DriftModel, NoReentryWhileTheRobotStaysOnItsRecentPath) {
  DriftModel m(Rates(0.05, 0.0));
  // Back and forth over 2 m: within reentryPath (5 m) of path only until the third pass.
  Drive(&m, {{2, 0}, {0.5, 0}});
  EXPECT_EQ(m.reentries(), 0u);
  EXPECT_NEAR(m.Covariance()(0, 0), 0.05 * 0.05 * 3.5, 1e-9);
}

// Brute force for the error tree: each update's estimate is the true pose moved by the rigid
// error G_u = G_parent ∘ T(w_u), T(w) rotating by w_θ about the update's position, then shifting
// by w_xy; the relative poses of sampled estimates against the true ones give the covariance
// that RelativeCovariance states, and the absolute errors the one Covariance() states.
TEST(DriftModel, RelativeCovarianceMatchesSampledRigidErrorsAlongTheTree) {
  DriftModel m(Rates(0.02, 0.004, 1.0));
  Eigen::Matrix3d match = Eigen::Matrix3d::Zero();
  match.diagonal() << 4e-6, 1e-6, 1e-6;
  m.Update({0, 0, 0}, Eigen::Matrix3d::Zero());
  Pose2 p{0, 0, 0};
  for (const auto& [x, y] :
       std::vector<std::pair<double, double>>{{6, 0}, {6, 6}, {0, 6}, {0, 0.3}, {3, 0.3}})
    p = DriveTo(&m, p, x, y, 0.1, match);
  const auto& nodes = m.nodes();
  ASSERT_EQ(nodes.size(), m.History().size());
  ASSERT_GE(m.reentries(), 1u);
  std::size_t reset = 0;  // the first re-entry
  for (std::size_t u = 1; u < nodes.size() && !reset; ++u)
    if (nodes[u].parent != u - 1) reset = u;
  ASSERT_GT(reset, 0u);
  ASSERT_LT(reset + 20, nodes.size());

  // Pairs: along the first side; from the start to after the re-entry (their tree path is short);
  // half-way round to after the re-entry (through the loop); the same reversed.
  const std::vector<std::pair<std::size_t, std::size_t>> pairs = {
      {10, 50}, {3, reset + 20}, {120, reset + 20}, {reset + 20, 120}};
  std::vector<Eigen::Matrix3d> sums(pairs.size(), Eigen::Matrix3d::Zero());
  Eigen::Matrix3d abs_sum = Eigen::Matrix3d::Zero();
  const std::size_t chain = reset - 1;  // no re-entry above it: its covariance is exact
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const int trials = 20000;
  std::vector<Pose2> g(nodes.size());
  for (int t = 0; t < trials; ++t) {
    for (std::size_t u = 0; u < nodes.size(); ++u) {
      const DriftModel::Node& n = nodes[u];
      if (u == 0) {
        g[0] = Pose2{0, 0, 0};
        continue;
      }
      const Eigen::LLT<Eigen::Matrix3d> llt(n.increment);
      const Eigen::Vector3d w = llt.matrixL() * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
      const Pose2 about{n.mean.x + w.x(), n.mean.y + w.y(), w.z()};
      g[u] = g[n.parent] * (about * Pose2{-n.mean.x, -n.mean.y, 0.0});
    }
    const auto vec = [](const Pose2& e) {
      return Eigen::Vector3d(e.x, e.y, NormalizeAngle(e.theta));
    };
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const auto [u1, u2] = pairs[k];
      const Pose2 truth = Between(nodes[u1].mean, nodes[u2].mean);
      const Pose2 est = Between(g[u1] * nodes[u1].mean, g[u2] * nodes[u2].mean);
      const Eigen::Vector3d e = vec(truth.inverse() * est);
      sums[k] += e * e.transpose();
    }
    const Pose2 est = g[chain] * nodes[chain].mean;
    const Eigen::Vector3d e(est.x - nodes[chain].mean.x, est.y - nodes[chain].mean.y,
                            NormalizeAngle(est.theta - nodes[chain].mean.theta));
    abs_sum += e * e.transpose();
  }
  const auto expect_close = [](const Eigen::Matrix3d& sampled, const Eigen::Matrix3d& stated,
                               const char* what) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        // 20,000 trials: the s.e. of a sampled (co)variance is at most √(2/N) ≈ 1 % of the
        // product of the standard deviations.
        const double scale = std::sqrt(stated(i, i) * stated(j, j));
        EXPECT_NEAR(sampled(i, j), stated(i, j), 0.05 * scale)
            << what << " (" << i << "," << j << ")";
      }
  };
  // History() is smoothed by the loop's bridge: the unsmoothed covariance at `chain` is that of
  // the same path driven only that far.
  DriftModel upto(Rates(0.02, 0.004, 1.0));
  for (std::size_t u = 0; u <= chain; ++u)
    upto.Update(nodes[u].mean, u ? match : Eigen::Matrix3d::Zero());
  expect_close(abs_sum / trials, upto.Covariance(), "absolute, before the re-entry");
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const Eigen::Matrix3d stated = m.RelativeCovariance(pairs[k].first, pairs[k].second);
    expect_close(sums[k] / trials, stated, ("pair " + std::to_string(k)).c_str());
  }
  // The pair across the re-entry is far tighter than the loop between them.
  EXPECT_LT(m.RelativeCovariance(3, reset + 20).trace(),
            0.2 * m.RelativeCovariance(120, reset + 20).trace());
  EXPECT_EQ(m.RelativeCovariance(40, 40), Eigen::Matrix3d::Zero());
}

}  // namespace
}  // namespace rbpf::mapper
