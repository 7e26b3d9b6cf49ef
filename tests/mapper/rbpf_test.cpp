#include "mapper/rbpf.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "mapper/carmen_log.h"
#include "mapper/consistency.h"
#include "mapper/relations.h"
#include "mapper/test_world.h"

namespace rbpf::mapper {
namespace {

// A drive around the test room with noisy, biased odometry.
std::vector<LaserScan> Drive(int steps, std::uint64_t seed) {
  const auto room = testing::TestRoom();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<LaserScan> scans;
  Pose2 truth{-3.5, -2.5, 0.0}, odom = truth;
  const std::vector<Pose2> legs = {{0.25, 0, 0}, {0.25, 0, 0.1}, {0.2, 0, 0.12}};
  for (int k = 0; k < steps; ++k) {
    const double t = 0.5 * k;
    scans.push_back(testing::MakeScan(room, truth, odom, t));
    Pose2 u = legs[static_cast<size_t>(k / 8) % legs.size()];
    // Keep inside the room: turn when close to a wall ahead.
    const double ahead = testing::CastRay(room, truth.x, truth.y, truth.theta, 80.0);
    if (ahead < 1.2) u = {0.05, 0.0, 0.35};
    truth = truth * u;
    odom = odom * Pose2{u.x * 1.03 + 0.01 * n(rng), 0.005 * n(rng), u.theta + 0.01 + 0.01 * n(rng)};
  }
  return scans;
}

MapperOptions SmallOptions(int threads) {
  MapperOptions o = LoadMapperOptions("", {"particles=8", "linearUpdate=0.4", "angularUpdate=0.3"});
  o.threads = threads;
  return o;
}

TEST(Rbpf, IdenticalOutputForAnyThreadCount) {
  const auto scans = Drive(120, 3);
  RbpfSlam one(SmallOptions(1)), two(SmallOptions(2)), four(SmallOptions(4));
  for (const auto& s : scans) {
    const bool a = one.AddScan(s), b = two.AddScan(s), c = four.AddScan(s);
    ASSERT_EQ(a, b);
    ASSERT_EQ(a, c);
  }
  ASSERT_GT(one.stats().updates, 20u);
  EXPECT_EQ(one.stats().resamples, two.stats().resamples);
  for (size_t i = 0; i < one.particles().size(); ++i) {
    const Particle &p = one.particles()[i], &q = two.particles()[i], &r = four.particles()[i];
    EXPECT_EQ(p.pose.x, q.pose.x);
    EXPECT_EQ(p.pose.y, q.pose.y);
    EXPECT_EQ(p.pose.theta, q.pose.theta);
    EXPECT_EQ(p.log_weight, q.log_weight);
    EXPECT_EQ(p.pose.x, r.pose.x);
    EXPECT_EQ(p.log_weight, r.log_weight);
  }
}

TEST(Rbpf, DifferentSeedsDiffer) {
  const auto scans = Drive(60, 3);
  MapperOptions a = SmallOptions(1), b = SmallOptions(1);
  b.seed = 99;
  RbpfSlam fa(a), fb(b);
  for (const auto& s : scans) {
    fa.AddScan(s);
    fb.AddScan(s);
  }
  EXPECT_NE(fa.particles()[0].pose.x, fb.particles()[0].pose.x);
}

TEST(Rbpf, TracksTheTruthBetterThanOdometry) {
  const auto room = testing::TestRoom();
  const auto scans = Drive(160, 5);
  RbpfSlam slam(SmallOptions(2));
  std::vector<size_t> processed;
  for (size_t k = 0; k < scans.size(); ++k)
    if (slam.AddScan(scans[k])) processed.push_back(k);
  // Recover the true poses by replaying the drive's truth (the scan's own geometry).
  const auto path = PathTo(slam.best().node.get());
  ASSERT_EQ(path.size(), processed.size());
  // Relative error between the first and last processed pose against the odometry's.
  const Pose2 est = Between(path.front()->pose(), path.back()->pose());
  const Pose2 mean = Between(path.front()->estimate(), path.back()->estimate());
  const Pose2 odo = Between(scans[processed.front()].odom, scans[processed.back()].odom);
  // Truth: re-run the deterministic truth integration.
  Pose2 truth{-3.5, -2.5, 0.0}, t_first, t_last;
  const std::vector<Pose2> legs = {{0.25, 0, 0}, {0.25, 0, 0.1}, {0.2, 0, 0.12}};
  for (size_t k = 0; k <= processed.back(); ++k) {
    if (k == processed.front()) t_first = truth;
    if (k == processed.back()) t_last = truth;
    Pose2 u = legs[(k / 8) % legs.size()];
    if (testing::CastRay(room, truth.x, truth.y, truth.theta, 80.0) < 1.2) u = {0.05, 0.0, 0.35};
    truth = truth * u;
  }
  const Pose2 ref = Between(t_first, t_last);
  const double est_err = std::hypot(est.x - ref.x, est.y - ref.y);
  const double odo_err = std::hypot(odo.x - ref.x, odo.y - ref.y);
  std::printf("relative pose error over the drive: filter %.3f m, odometry %.3f m\n", est_err,
              odo_err);
  EXPECT_LT(est_err, 0.25);
  EXPECT_LT(std::hypot(mean.x - ref.x, mean.y - ref.y), 0.25);  // the proposal means' path
  EXPECT_GT(odo_err, 3 * est_err);
  EXPECT_GT(slam.DistinctTiles(), 0u);
}

// odometryCalibration learns the drive's biases (odometry translation 1.03 x the truth, +0.01 rad
// of heading per step of 0.05-0.25 m) from the filter's corrections, whatever the thread count.
TEST(Rbpf, OdometryCalibrationLearnsTheBiasesWithAnyThreadCount) {
  const auto scans = Drive(160, 5);
  MapperOptions a = SmallOptions(1), b = SmallOptions(2);
  a.odometry_calibration.enabled = b.odometry_calibration.enabled = true;
  a.odometry_calibration.prior_m = b.odometry_calibration.prior_m = 1.0;  // a 30 m drive
  a.odometry_calibration.scale = b.odometry_calibration.scale = true;
  RbpfSlam one(a), two(b);
  for (const auto& s : scans) ASSERT_EQ(one.AddScan(s), two.AddScan(s));
  EXPECT_EQ(one.stats().heading_drift_rad_per_m, two.stats().heading_drift_rad_per_m);
  EXPECT_EQ(one.best().pose.x, two.best().pose.x);
  // True: (odometry − true) / odometry = 0.03 / 1.03 = 0.029; the heading drift per metre lies
  // between 0.04 (0.01 per 0.25 m leg) and 0.2 (per 0.05 m turn).
  std::printf("learnt: heading drift %.4f rad/m, scale error %.4f\n",
              one.stats().heading_drift_rad_per_m, one.stats().odometry_scale_error);
  EXPECT_NEAR(one.stats().odometry_scale_error, 0.029, 0.012);
  EXPECT_GT(one.stats().heading_drift_rad_per_m, 0.02);
  EXPECT_LT(one.stats().heading_drift_rad_per_m, 0.2);
  // Off: no estimate.
  RbpfSlam off(SmallOptions(1));
  for (const auto& s : scans) off.AddScan(s);
  EXPECT_EQ(off.stats().heading_drift_rad_per_m, 0.0);
}

// End to end on the first part of the real Intel log, scored with the reference relations.
TEST(Rbpf, IntelFirstPartMatchesTheRelations) {
  const std::string dir = std::string(RBPF_SHARED_DIR) + "/datasets/slam_logs/";
  if (!std::filesystem::exists(dir + "intel.clf")) GTEST_SKIP() << "shared datasets absent";
  MapperOptions o = LoadMapperOptions("", {"particles=10"});
  CarmenReader reader(dir + "intel.clf", {});
  RbpfSlam slam(o);
  struct Rec {
    double t;
    Pose2 odom;
    int step;
  };
  std::vector<Rec> recs;
  while (auto s = reader.Next()) {
    const int step = static_cast<int>(slam.stats().updates);
    recs.push_back({s->timestamp_s, s->odom, slam.AddScan(*s) ? step : -1});
    if (recs.size() >= 2500) break;
  }
  const auto path = PathTo(slam.best().node.get());
  std::vector<TimedPose> traj;
  std::vector<std::size_t> update_of;
  Pose2 anchor, anchor_odom;
  std::size_t anchor_step = 0;
  for (const Rec& r : recs) {
    if (r.step >= 0) {
      anchor = path[static_cast<size_t>(r.step)]->pose();
      anchor_odom = r.odom;
      anchor_step = static_cast<std::size_t>(r.step);
      traj.push_back({r.t, anchor});
    } else {
      traj.push_back({r.t, anchor * Between(anchor_odom, r.odom)});
    }
    update_of.push_back(anchor_step);
  }
  auto relations = ReadRelations(dir + "intel.relations");
  const RelationReport rep = EvaluateRelations(relations, traj);
  ASSERT_GT(rep.used, 300u);
  EXPECT_LT(rep.translation_m.mean, 0.07) << "used " << rep.used;
  EXPECT_LT(rep.rotation_deg.mean, 3.0);
  // The drift covariance of the relative poses against the relations' errors, in x-y (the
  // heading part is dominated by the relations' own ~1.3 deg error: docs/mapper.md): a
  // consistent 2-DOF NEES has median 1.39 and holds 95 % of the errors.
  const RelationConsistency rc = ScoreRelations(relations, traj, update_of, slam.drift());
  ASSERT_GT(rc.figures.updates, 200u);
  EXPECT_GT(rc.figures.nees_xy_median, 0.35) << "covariance far too wide";
  EXPECT_LT(rc.figures.nees_xy_median, 5.5) << "covariance far too narrow";
  EXPECT_GT(rc.figures.truth_in_95_xy, 0.7);
}

}  // namespace
}  // namespace rbpf::mapper
