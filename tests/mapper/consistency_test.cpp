// NEES and the pose Gaussian (mapper/consistency.h) against closed forms, and a synthetic filter
// whose errors are drawn from its own stated covariance: NEES ≈ 3, truth in the 95 % region
// ≈ 95 %.
#include "mapper/consistency.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <random>
#include <vector>

#include "mapper/options.h"

namespace rbpf::mapper {
namespace {

TEST(Consistency, FitOfASymmetricCloudHasItsClosedFormMomentsPlusTheFloor) {
  // Four poses at ±a in x, ±b in y, headings ±c about π (the wrap must not matter): mean
  // (1, 2, π), variances a²/2, b²/2, c².
  const double a = 0.3, b = 0.1, c = 0.05;
  const std::vector<Pose2> poses = {{1 + a, 2, M_PI - c},
                                    {1 - a, 2, NormalizeAngle(M_PI + c)},
                                    {1, 2 + b, M_PI - c},
                                    {1, 2 - b, NormalizeAngle(M_PI + c)}};
  const CovarianceFloor floor;
  const PoseGaussian g = FitPoseGaussian(poses, {0.25, 0.25, 0.25, 0.25}, floor);
  EXPECT_NEAR(g.mean.x, 1.0, 1e-12);
  EXPECT_NEAR(g.mean.y, 2.0, 1e-12);
  EXPECT_NEAR(std::abs(g.mean.theta), M_PI, 1e-12);
  EXPECT_NEAR(g.cov(0, 0), a * a / 2 + 1e-4, 1e-12);
  EXPECT_NEAR(g.cov(1, 1), b * b / 2 + 1e-4, 1e-12);
  EXPECT_NEAR(g.cov(2, 2), c * c + 0.005 * 0.005, 1e-12);
  EXPECT_NEAR(g.cov(0, 1), 0.0, 1e-12);
  // Heading and x correlate: poses 0 and 1 pair +a with -c and -a with +c.
  EXPECT_NEAR(g.cov(0, 2), 0.25 * (a * -c + -a * c), 1e-12);
}

TEST(Consistency, NeesIsTheMahalanobisDistanceOfTheClosedForm) {
  PoseGaussian g;
  g.mean = {1.0, -2.0, 0.1};
  // A correlated covariance: NEES = eᵀ P⁻¹ e, the 3×3 inverse written out by cofactors.
  g.cov << 0.04, 0.01, 0.002, 0.01, 0.09, -0.003, 0.002, -0.003, 0.01;
  const Pose2 truth{0.8, -1.7, 0.05};
  const Eigen::Vector3d e(0.2, -0.3, 0.05);
  const Eigen::Matrix3d& P = g.cov;
  Eigen::Matrix3d cof;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
      cof(r, c) = P(r1, c1) * P(r2, c2) - P(r1, c2) * P(r2, c1);
    }
  const double det = P.row(0).dot(cof.row(0));
  const Eigen::Matrix3d inv = cof.transpose() / det;
  const NeesSample n = Compare(g, truth);
  EXPECT_NEAR(n.nees, e.dot(inv * e), 1e-9);
  // x-y alone: the 2×2 block's inverse.
  const double d2 = P(0, 0) * P(1, 1) - P(0, 1) * P(0, 1);
  const double xy =
      (P(1, 1) * e.x() * e.x() - 2 * P(0, 1) * e.x() * e.y() + P(0, 0) * e.y() * e.y()) / d2;
  EXPECT_NEAR(n.nees_xy, xy, 1e-9);
  EXPECT_NEAR(n.sigma.x(), 0.2, 1e-12);
  EXPECT_NEAR(n.sigma.y(), 0.3, 1e-12);
}

TEST(Consistency, HeadingErrorIsWrapped) {
  PoseGaussian g;
  g.mean = {0, 0, M_PI - 0.01};
  g.cov = Eigen::Vector3d(1, 1, 0.01 * 0.01).asDiagonal();
  const NeesSample n = Compare(g, {0, 0, -M_PI + 0.01});
  EXPECT_NEAR(n.error.z(), -0.02, 1e-12);
  EXPECT_NEAR(n.nees, 4.0, 1e-9);
}

TEST(Consistency, TransformedRotatesTheCovarianceAndKeepsTheNees) {
  PoseGaussian g;
  g.mean = {1, 0, 0};
  g.cov = Eigen::Vector3d(0.04, 0.01, 0.001).asDiagonal();
  const Pose2 T{5, 5, M_PI / 2};
  const PoseGaussian w = Transformed(T, g);
  EXPECT_NEAR(w.mean.x, 5, 1e-12);
  EXPECT_NEAR(w.mean.y, 6, 1e-12);
  EXPECT_NEAR(w.mean.theta, M_PI / 2, 1e-12);
  // A quarter turn swaps the x and y variances.
  EXPECT_NEAR(w.cov(0, 0), 0.01, 1e-12);
  EXPECT_NEAR(w.cov(1, 1), 0.04, 1e-12);
  EXPECT_NEAR(w.cov(2, 2), 0.001, 1e-12);
  // NEES is invariant under the change of frame: the truth moved with it.
  const Pose2 truth{1.1, -0.05, 0.02};
  EXPECT_NEAR(Compare(w, T * truth).nees, Compare(g, truth).nees, 1e-9);
}

TEST(Consistency, TrackAlignsByTheFirstTruePoseAndDoesNotScoreIt) {
  ConsistencyTrack track;
  PoseGaussian g;
  g.cov = Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal();
  // The estimate's frame is the world turned by a quarter and moved by (3, 4).
  const Pose2 world_T_est{3, 4, M_PI / 2};
  g.mean = {0, 0, 0};
  track.Add(0.0, g, world_T_est * g.mean);
  g.mean = {1, 0, 0};
  // Truth 0.1 m off along the estimate's own y, i.e. the world's -x.
  track.Add(1.0, g, world_T_est * Pose2{1, 0.1, 0});
  ASSERT_EQ(track.samples().size(), 1u);
  const NeesSample& s = track.samples()[0];
  EXPECT_NEAR(s.error.x(), 0.1, 1e-12);  // estimate − truth in the world
  EXPECT_NEAR(s.error.y(), 0.0, 1e-12);
  EXPECT_NEAR(s.nees, 1.0, 1e-9);
  EXPECT_EQ(track.Report().updates, 1u);
}

// A synthetic filter that is consistent by construction: at each update a true pose, a
// covariance P (random, correlated, heading included), and a cloud of particles drawn from
// N(m, P) around a mean m ~ N(truth, P). Its NEES must follow χ²₃: mean ≈ 3 and the truth in the
// 95 % region ≈ 95 % of the updates, within the sampling interval of that many updates.
TEST(Consistency, ASyntheticConsistentFilterGivesNeesThree) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int updates = 3000, particles = 400;
  ConsistencyTrack track;
  const CovarianceFloor no_floor{0.0, 0.0};
  for (int t = 0; t <= updates; ++t) {
    Eigen::Matrix3d A;
    for (int k = 0; k < 9; ++k) A(k / 3, k % 3) = u(rng);
    const Eigen::Matrix3d P =
        0.01 * (A * A.transpose() + 0.1 * Eigen::Matrix3d::Identity());  // SPD, σ ≈ 0.1
    const Eigen::Matrix3d L = Eigen::LLT<Eigen::Matrix3d>(P).matrixL();
    const Pose2 truth{10 * u(rng), 10 * u(rng), M_PI * u(rng)};
    auto draw = [&](const Pose2& around) {
      const Eigen::Vector3d z(n01(rng), n01(rng), n01(rng));
      const Eigen::Vector3d d = L * z;
      return Pose2{around.x + d.x(), around.y + d.y(), NormalizeAngle(around.theta + d.z())};
    };
    const Pose2 mean = t == 0 ? truth : draw(truth);  // the first update defines the frame
    std::vector<Pose2> cloud;
    for (int i = 0; i < particles; ++i) cloud.push_back(draw(mean));
    const std::vector<double> w(particles, 1.0 / particles);
    PoseGaussian g = FitPoseGaussian(cloud, w, no_floor);
    if (t == 0) g.mean = truth;
    track.Add(t, g, truth);
  }
  const ConsistencyReport r = track.Report();
  ASSERT_EQ(r.updates, static_cast<size_t>(updates));
  // χ²₃: mean 3, variance 6, so the mean of 3000 has s.d. 0.045; the fitted covariance from 400
  // particles inflates the NEES by about (n+1)/(n−3), under 1 %. 4 s.d. bounds.
  EXPECT_NEAR(r.nees_mean, 3.0, 4 * std::sqrt(6.0 / updates) + 0.03);
  EXPECT_NEAR(r.nees_median, 2.366, 0.12);  // χ²₃'s median
  EXPECT_NEAR(r.nees_p95, kChiSquare3Dof95, 0.6);
  const double sd = std::sqrt(0.95 * 0.05 / updates);
  EXPECT_NEAR(r.truth_in_95, 0.95, 4 * sd + 0.005);
  EXPECT_NEAR(r.truth_in_95_xy, 0.95, 4 * sd + 0.005);
  EXPECT_NEAR(r.nees_xy_median, 1.386, 0.1);  // χ²₂'s median, 2 ln 2
}

// The same filter, overconfident by a factor 10 in σ (today's clouds against their error):
// NEES ≈ 300, the truth almost never inside the region. The check can fail.
TEST(Consistency, AnOverconfidentFilterIsCaught) {
  std::mt19937_64 rng(8);
  std::normal_distribution<double> n01(0.0, 1.0);
  ConsistencyTrack track;
  const double s = 0.1;
  for (int t = 0; t <= 500; ++t) {
    PoseGaussian g;
    g.cov = Eigen::Vector3d(s * s / 100, s * s / 100, 1e-4 / 100).asDiagonal();
    const Pose2 truth{0, 0, 0};
    g.mean = t == 0 ? truth : Pose2{s * n01(rng), s * n01(rng), 0.01 * n01(rng)};
    track.Add(t, g, truth);
  }
  const ConsistencyReport r = track.Report();
  EXPECT_GT(r.nees_median, 100.0);
  EXPECT_LT(r.truth_in_95, 0.2);
}

TEST(Consistency, AnEmptyTrackReportsNaN) {
  const ConsistencyReport r = ConsistencyTrack{}.Report();
  EXPECT_EQ(r.updates, 0u);
  EXPECT_TRUE(std::isnan(r.nees_median));
  EXPECT_TRUE(std::isnan(r.truth_in_95));
}

TEST(Consistency, CsvHasAHeaderAndOneRowPerScoredUpdate) {
  ConsistencyTrack track;
  PoseGaussian g;
  g.cov = Eigen::Matrix3d::Identity();
  for (int t = 0; t < 4; ++t) track.Add(t, g, {0, 0, 0});
  const std::string csv = track.Csv();
  EXPECT_EQ(csv.rfind("time_s,err_x,err_y,err_theta,sigma_x,sigma_y,sigma_theta,nees,nees_xy,"
                      "cloud_sigma_x,cloud_sigma_y,cloud_sigma_theta,cloud_nees\n",
                      0),
            0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
}

TEST(Consistency, TheCloudAloneIsScoredBesideTheEstimate) {
  // The estimate is the cloud plus a drift covariance (same mean): the cloud's NEES is the
  // larger, by the ratio of the variances for an isotropic error.
  ConsistencyTrack track;
  PoseGaussian cloud, estimate;
  cloud.cov = 0.01 * Eigen::Matrix3d::Identity();
  estimate.cov = 0.04 * Eigen::Matrix3d::Identity();
  track.Add(0.0, estimate, cloud, {0, 0, 0});  // aligns
  for (int t = 1; t <= 3; ++t) {
    estimate.mean = cloud.mean = {0.3, 0.0, 0.0};
    track.Add(t, estimate, cloud, {0.3 - 0.2, 0.0, 0.0});
  }
  const ConsistencyReport r = track.Report();
  EXPECT_NEAR(r.nees_median, 0.04 / 0.04, 1e-12);
  EXPECT_NEAR(r.cloud_nees_median, 0.04 / 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(r.truth_in_95, 1.0);
  EXPECT_DOUBLE_EQ(r.cloud_truth_in_95, 1.0);
  EXPECT_NEAR(track.samples()[0].cloud_sigma.x(), 0.1, 1e-12);
  EXPECT_NEAR(track.samples()[0].sigma.x(), 0.2, 1e-12);
}

}  // namespace
}  // namespace rbpf::mapper

namespace rbpf::mapper {
namespace {

// The relation NEES: each relation's error against the drift model's relative covariance, in
// the later pose's frame; ends on one update and ends not in the trajectory are counted apart.
TEST(RelationConsistency, ScoresEachRelationByTheDriftModelsRelativeCovariance) {
  DriftOptions o = LoadMapperOptions("", {}).drift;  // the struct has no defaults of its own
  o.enabled = true;
  o.xy_per_sqrt_m = 0.0;
  o.theta_per_sqrt_m = 0.0;
  o.theta_per_sqrt_rad = 0.0;
  o.match_scale = 1.0;
  DriftModel drift(o);
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m.diagonal() << 1e-4, 4e-4, 1e-5;
  const std::vector<Pose2> truth = {{0, 0, 0}, {0.5, 0, 0.2}, {1.0, 0.1, 0.4}};
  for (std::size_t u = 0; u < truth.size(); ++u)
    drift.Update(truth[u], u ? m : Eigen::Matrix3d::Zero());
  // The estimate: the last pose off by (0.01, −0.02, 0.003) in its own frame; a fourth scan
  // (t = 3) that the filter did not process belongs to update 2.
  const Pose2 off{0.01, -0.02, 0.003};
  const std::vector<TimedPose> traj = {
      {0.0, truth[0]}, {1.0, truth[1]}, {2.0, truth[2] * off}, {3.0, truth[2] * off}};
  const std::vector<std::size_t> updates = {0, 1, 2, 2};
  const std::vector<Relation> rel = {
      {0.0, 2.0, Between(truth[0], truth[2])},  // scored: the error is `off`
      {2.0, 3.0, Pose2{}},                      // one update: not scored
      {0.0, 9.0, Pose2{}}};                     // t = 9 is not in the trajectory
  const RelationConsistency r = ScoreRelations(rel, traj, updates, drift);
  EXPECT_EQ(r.relations, 3u);
  EXPECT_EQ(r.figures.updates, 1u);
  EXPECT_EQ(r.same_update, 1u);
  EXPECT_EQ(r.missing, 1u);
  const Eigen::Vector3d e(off.x, off.y, off.theta);
  const Eigen::Matrix3d cov = drift.RelativeCovariance(0, 2);
  EXPECT_NEAR(r.figures.nees_median, e.dot(cov.inverse() * e), 1e-9);
  const Eigen::Vector2d exy = e.head<2>();
  EXPECT_NEAR(r.figures.nees_xy_median, exy.dot(cov.topLeftCorner<2, 2>().inverse() * exy), 1e-9);
  EXPECT_EQ(r.figures.truth_in_95, e.dot(cov.inverse() * e) <= kChiSquare3Dof95 ? 1.0 : 0.0);
  // The covariance is the two matches', the first carried to the end by its lever arm and
  // expressed in the end's frame (closed form of DriftModel::RelativeCovariance).
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  S(0, 2) = -(truth[2].y - truth[1].y);
  S(1, 2) = truth[2].x - truth[1].x;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R.topLeftCorner<2, 2>() << std::cos(0.4), -std::sin(0.4), std::sin(0.4), std::cos(0.4);
  const Eigen::Matrix3d expected = R.transpose() * (m + S * m * S.transpose()) * R;
  EXPECT_TRUE(cov.isApprox(expected, 1e-12)) << cov << "\n" << expected;
}

}  // namespace
}  // namespace rbpf::mapper
