#include "mapper/proposal.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

#include "mapper/rbpf.h"
#include "mapper/test_world.h"

namespace rbpf::mapper {
namespace {

// With integer weights, the weighted moments equal the plain moments of the samples repeated
// that many times.
TEST(FitGaussian, EqualsWeightedMomentsOfSamples) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  std::vector<Eigen::Vector3d> s;
  std::vector<double> log_tau;
  std::vector<Eigen::Vector3d> expanded;
  for (int j = 0; j < 12; ++j) {
    s.emplace_back(u(rng), u(rng), u(rng));
    const int count = 1 + j % 4;
    log_tau.push_back(std::log(count) - 30.0);  // a common offset must not matter
    for (int c = 0; c < count; ++c) expanded.push_back(s.back());
  }
  const GaussianFit fit = FitGaussian(s, log_tau);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& e : expanded) mean += e;
  mean /= static_cast<double>(expanded.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& e : expanded) cov += (e - mean) * (e - mean).transpose();
  cov /= static_cast<double>(expanded.size());
  EXPECT_LT((fit.mean - mean).norm(), 1e-12);
  EXPECT_LT((fit.cov - cov).norm(), 1e-12);
  EXPECT_NEAR(fit.log_eta, std::log(static_cast<double>(expanded.size())) - 30.0, 1e-9);
}

// The default proposal in the test room, mapped from three poses; the robot moves from `prev` to
// `truth`.
struct RoomProposal {
  const MapperOptions o = LoadMapperOptions("", {});
  const std::vector<testing::Segment> room = testing::TestRoom();
  OccupancyGrid map{GridParamsFrom(o)};
  const ScanMatcher matcher{o};
  const MotionModel motion{o.srr, o.srt, o.str, o.stt};
  const ImprovedProposal proposal{o, matcher, motion};
  const Pose2 prev{0.0, -1.0, 0.2}, truth{0.8, -0.9, 0.35};
  RoomProposal() {
    testing::MapFromTruth(map, room, {Pose2{0, -2, 0}, Pose2{2, 0, 1.5}, Pose2{-3, 2, -0.5}});
  }
};

TEST(ImprovedProposal, SamplesNearTheTruthAndWeightsByEta) {
  const RoomProposal r;
  const MapperOptions& o = r.o;
  const auto& room = r.room;
  const OccupancyGrid& map = r.map;
  const ScanMatcher& matcher = r.matcher;
  const MotionModel& motion = r.motion;
  const ImprovedProposal& proposal = r.proposal;
  const Pose2 &prev = r.prev, &truth = r.truth;
  const Pose2 u_true = Between(prev, truth);
  const Pose2 u_odom{u_true.x + 0.06, u_true.y - 0.04, u_true.theta + 0.03};  // biased odometry
  const auto pts = matcher.MatchPoints(testing::MakeScan(room, truth, truth, 0.0));
  std::mt19937_64 rng(9);
  ASSERT_EQ(proposal.offsets().size(), static_cast<size_t>(o.proposal.samples));
  for (int k = 0; k < 20; ++k) {
    const ProposalDraw d = proposal.Draw(map, prev, u_odom, prev * u_odom, pts, rng);
    ASSERT_FALSE(d.fallback);
    EXPECT_NEAR(d.mode.x, truth.x, 0.03);
    EXPECT_NEAR(d.mode.y, truth.y, 0.03);
    EXPECT_NEAR(d.pose.x, truth.x, 0.1);
    EXPECT_NEAR(d.pose.y, truth.y, 0.1);
    EXPECT_NEAR(NormalizeAngle(d.pose.theta - truth.theta), 0.0, 0.03);
    // The weight: (V/K) Σ_j p(z|x_j)^(1/ogain) p(x_j|prev,u), recomputed here.
    const double volume =
        8.0 * o.proposal.xy_range_m * o.proposal.xy_range_m * o.proposal.theta_range_rad;
    double eta = 0.0;
    for (const Eigen::Vector3d& off : proposal.offsets()) {
      const Pose2 xj{d.mode.x + off.x(), d.mode.y + off.y(),
                     NormalizeAngle(d.mode.theta + off.z())};
      eta += std::exp(matcher.Evaluate(map, xj, pts).log_likelihood / o.ogain +
                      motion.LogDensity(prev, u_odom, xj));
    }
    EXPECT_NEAR(d.log_weight_increment, std::log(eta * volume / o.proposal.samples), 1e-6);
    EXPECT_GT(d.fit.cov.determinant(), 0.0);
  }
}

// x_t is drawn from N(μ, Σ) of the fit (eq. 17-18): the mean that a draw reports is mode ⊕ μ,
// the same for every draw from one state, and many draws average to it with covariance Σ.
TEST(ImprovedProposal, DrawsAverageToTheReportedMean) {
  const RoomProposal r;
  const Pose2 u = Between(r.prev, r.truth);
  const auto pts = r.matcher.MatchPoints(testing::MakeScan(r.room, r.truth, r.truth, 0.0));
  std::mt19937_64 rng(5);
  const ProposalDraw first = r.proposal.Draw(r.map, r.prev, u, r.prev * u, pts, rng);
  ASSERT_FALSE(first.fallback);
  EXPECT_DOUBLE_EQ(first.mean.x, first.mode.x + first.fit.mean.x());
  EXPECT_DOUBLE_EQ(first.mean.y, first.mode.y + first.fit.mean.y());
  EXPECT_DOUBLE_EQ(first.mean.theta, NormalizeAngle(first.mode.theta + first.fit.mean.z()));
  const int m = 4000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sq = Eigen::Matrix3d::Zero();
  for (int k = 0; k < m; ++k) {
    const ProposalDraw d = r.proposal.Draw(r.map, r.prev, u, r.prev * u, pts, rng);
    ASSERT_EQ(d.mean.x, first.mean.x);
    ASSERT_EQ(d.mean.theta, first.mean.theta);
    const Eigen::Vector3d e(d.pose.x - d.mean.x, d.pose.y - d.mean.y,
                            NormalizeAngle(d.pose.theta - d.mean.theta));
    sum += e;
    sq += e * e.transpose();
  }
  const Eigen::Vector3d avg = sum / m;
  const Eigen::Matrix3d cov = sq / m - avg * avg.transpose();
  for (int i = 0; i < 3; ++i) {
    const double sd = std::sqrt(first.fit.cov(i, i));
    EXPECT_LT(std::abs(avg[i]), 4.0 * sd / std::sqrt(m)) << i;  // the mean, within 4 σ/√m
    EXPECT_NEAR(std::sqrt(cov(i, i)), sd, 0.05 * sd) << i;
  }
}

// A corridor seen by an 8 m laser is degenerate along its axis: the scan cannot tell where
// along it the robot is. With proposal.modePrior the mode search weighs the odometry and returns
// to the prediction along the axis; GMapping's search (modePrior 0) stays wherever it started.
TEST(ImprovedProposal, ModePriorHoldsTheOdometryAlongADegenerateCorridor) {
  const std::vector<testing::Segment> corridor = {{-30, -1, 30, -1}, {-30, 1, 30, 1}};
  MapperOptions o = LoadMapperOptions("", {"lsigma=0.02"});
  OccupancyGrid map(GridParamsFrom(o));
  std::vector<Pose2> poses;
  for (double x = -6.0; x <= 6.0; x += 1.0) poses.push_back({x, 0.0, 0.0});
  testing::MapFromTruth(map, corridor, poses, 8.0);
  const Pose2 prev{-1.0, 0.0, 0.0}, truth{0.0, 0.0, 0.0};
  const Pose2 u = Between(prev, truth);  // exact odometry
  LaserScan scan = testing::MakeScan(corridor, truth, truth, 0.0, 8.0);
  scan.max_range_m = 8.0;
  const Pose2 start{0.12, 0.04, 0.01};  // the search starts off along the axis and across it
  double along[2];
  for (int with_prior = 0; with_prior < 2; ++with_prior) {
    o.proposal.mode_prior = with_prior;
    const ScanMatcher matcher(o);
    const MotionModel motion(o.srr, o.srt, o.str, o.stt);
    const ImprovedProposal proposal(o, matcher, motion);
    std::mt19937_64 rng(3);
    const ProposalDraw d = proposal.Draw(map, prev, u, start, matcher.MatchPoints(scan), rng);
    ASSERT_FALSE(d.fallback);
    EXPECT_NEAR(d.mode.y, truth.y, 0.03);  // across the corridor the walls decide (a cell: 0.05)
    along[with_prior] = d.mode.x;
  }
  EXPECT_GT(std::abs(along[0] - truth.x), 0.08);  // no prior: stays near the start
  EXPECT_LT(std::abs(along[1] - truth.x), 0.04);  // the prior: back at the odometry
}

// Where the laser sees only a few poles, the likelihood is nearly flat (its floor, every beam
// "no hit", is a few nats below a perfect match) and η = ∫ p(z|x)^(1/ogain) p(x|prev,u) dx is
// mostly the prior's mass outside the sampled box. Against a brute-force Monte Carlo integral:
// with proposal.outsideMass the weight estimates it, as a fallback's does; the box alone falls
// short by orders of magnitude (which made the particles that matched lose to those that fell
// back, in the open hall of hall-poles).
TEST(ImprovedProposal, FewBeamsOutsideMassMatchesTheBruteForceIntegral) {
  std::vector<testing::Segment> poles;
  for (const auto& [px, py] :
       std::vector<std::pair<double, double>>{{4, 1}, {3, -2}, {5.5, -0.5}}) {
    const double h = 0.1;
    poles.push_back({px - h, py - h, px + h, py - h});
    poles.push_back({px + h, py - h, px + h, py + h});
    poles.push_back({px + h, py + h, px - h, py + h});
    poles.push_back({px - h, py + h, px - h, py - h});
  }
  const std::vector<std::string> profile = {"lsigma=0.02",
                                            "proposal.xyRange=0.01",
                                            "proposal.thetaRange=0.005",
                                            "proposal.minBeams=4",
                                            "srr=0.05",
                                            "srt=0.02",
                                            "str=0.03",
                                            "stt=0.1"};
  MapperOptions o = LoadMapperOptions("", profile);
  OccupancyGrid map(GridParamsFrom(o));
  testing::MapFromTruth(map, poles, {Pose2{0, 0, 0}, Pose2{0.5, 0.5, 0.2}, Pose2{1, -0.5, -0.2}},
                        8.0);
  const Pose2 prev{0.2, 0.0, 0.05}, u{0.5, 0.02, 0.1};
  const Pose2 truth = prev * u;
  LaserScan scan = testing::MakeScan(poles, truth, truth, 0.0, 8.0);
  scan.max_range_m = 8.0;
  const ScanMatcher matcher(o);
  const auto pts = matcher.MatchPoints(scan);
  ASSERT_GE(pts.size(), 6u);
  ASSERT_LE(pts.size(), 20u);
  const MotionModel motion(o.srr, o.srt, o.str, o.stt);

  std::mt19937_64 brute_rng(5);
  double sum = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k)
    sum += std::exp(matcher.Evaluate(map, motion.Sample(prev, u, brute_rng), pts).log_likelihood /
                    o.ogain);
  const double log_integral = std::log(sum / n);

  // log of the mean of η over draws (η itself is estimated without bias, its log is not).
  auto log_mean_eta = [&](const MapperOptions& opt, bool expect_fallback) {
    const ImprovedProposal proposal(opt, matcher, motion);
    std::mt19937_64 rng(7);
    double s = 0.0;
    const int draws = 40;
    for (int k = 0; k < draws; ++k) {
      const ProposalDraw d = proposal.Draw(map, prev, u, prev * u, pts, rng);
      EXPECT_EQ(d.fallback, expect_fallback);
      s += std::exp(d.log_weight_increment);
    }
    return std::log(s / draws);
  };
  o.proposal.outside_mass = true;
  EXPECT_NEAR(log_mean_eta(o, false), log_integral, 0.1);
  o.proposal.outside_mass = false;
  EXPECT_LT(log_mean_eta(o, false), log_integral - 2.0);
  o.proposal.min_beams = 1000;  // every draw falls back: the mean over K prior draws
  EXPECT_NEAR(log_mean_eta(o, true), log_integral, 0.1);
}

TEST(ImprovedProposal, FallsBackOnAnEmptyMap) {
  const MapperOptions o = LoadMapperOptions("", {});
  const OccupancyGrid empty(GridParamsFrom(o));
  const ScanMatcher matcher(o);
  const MotionModel motion(o.srr, o.srt, o.str, o.stt);
  const ImprovedProposal proposal(o, matcher, motion);
  const auto pts = matcher.MatchPoints(testing::MakeScan(testing::TestRoom(), {}, {}, 0.0));
  std::mt19937_64 rng(1);
  const ProposalDraw d = proposal.Draw(empty, {}, {1.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, pts, rng);
  EXPECT_TRUE(d.fallback);
  EXPECT_NEAR(d.pose.x, 1.0, 0.6);
}

}  // namespace
}  // namespace rbpf::mapper
