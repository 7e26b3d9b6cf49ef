#include "sim/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mapper/occupancy_grid.h"
#include "sim_test_util.h"

namespace rbpf::sim {
namespace {

using testing::MakeWorld;
using testing::TempDir;

// Two rooms joined by a door the robot fits through, and a third behind a slit it does not.
World ThreeRooms(const std::string& dir) {
  MapBuilder m(10.0, 4.0, 0.05, MapBuilder::kOccupied);
  m.Rect(1.0, 1.0, 3.0, 3.0, MapBuilder::kFree);  // room A, 2 x 2 m
  m.Rect(4.0, 1.0, 6.0, 3.0, MapBuilder::kFree);  // room B
  m.Rect(3.0, 1.8, 4.0, 2.4, MapBuilder::kFree);  // door A-B, 0.6 m wide
  m.Rect(7.0, 1.0, 9.0, 3.0, MapBuilder::kFree);  // room C
  m.Rect(6.0, 1.9, 7.0, 2.1, MapBuilder::kFree);  // slit B-C, 0.2 m < 0.36 m
  return MakeWorld(dir, m, "start: {x: 2, y: 2, theta: 0}\nrobot: {radius: 0.18}\n");
}

TEST(Metrics, ReachableAreaFloodsThroughDoorsNotSlits) {
  const World w = ThreeRooms(TempDir("reach"));
  const ReachableArea r = ComputeReachable(w, w.options().start);
  auto at = [&](double x, double y) {
    const Eigen::Vector2i c = w.CellOf(x, y);
    return r.mask[static_cast<size_t>(c.y()) * w.width() + c.x()] != 0;
  };
  EXPECT_TRUE(at(2.0, 2.0));
  EXPECT_TRUE(at(1.02, 2.0));    // next to a wall: the disc covers it from a reachable centre
  EXPECT_FALSE(at(1.02, 1.02));  // a square corner the disc cannot reach into
  EXPECT_TRUE(at(5.0, 2.0));     // through the door
  EXPECT_TRUE(at(3.5, 2.1));
  EXPECT_FALSE(at(8.0, 2.0));  // behind the slit
  EXPECT_FALSE(at(6.5, 2.0));  // the slit itself: the disc cannot enter it far
  // Two 2 x 2 m rooms plus most of the door: about 8.5 m^2.
  EXPECT_GT(r.area_m2, 8.0);
  EXPECT_LT(r.area_m2, 8.7);
}

TEST(Metrics, CoverageAndAccuracyOnHandMadeEstimates) {
  const World w = ThreeRooms(TempDir("score"));
  const ReachableArea r = ComputeReachable(w, w.options().start);
  mapper::GridParams gp;
  mapper::OccupancyGrid perfect(gp), half(gp), wrong(gp);
  // Build the estimates by integrating "scans" of single cells: endpoints with hit flags.
  std::vector<Eigen::Vector2d> free_pts, wall_pts, left_pts;
  for (int row = 0; row < w.height(); ++row)
    for (int col = 0; col < w.width(); ++col) {
      const Eigen::Vector2d p = w.CellCenter(col, row);
      const bool reach = r.mask[static_cast<size_t>(row) * w.width() + col] != 0;
      if (reach) {
        free_pts.push_back(p);
        if (p.x() < 3.0) left_pts.push_back(p);
      } else if (w.Obstacle(col, row)) {
        wall_pts.push_back(p);
      }
    }
  // A free cell is made known-free by a short beam ending just past it (not a hit).
  auto mark_free = [](mapper::OccupancyGrid& g, const std::vector<Eigen::Vector2d>& pts) {
    for (const auto& p : pts) g.IntegrateScan(p, {p}, {false});
  };
  mark_free(perfect, free_pts);
  perfect.IntegrateHits(wall_pts);
  mark_free(half, left_pts);
  // All-occupied estimate: every free cell a hit.
  wrong.IntegrateHits(free_pts);
  const Pose2 identity;
  const MapScore p = ScoreMap(w, r, perfect, identity);
  EXPECT_NEAR(p.coverage, 1.0, 1e-9);
  EXPECT_NEAR(p.accuracy, 1.0, 1e-9);
  EXPECT_GT(p.walls, 100);
  const MapScore h = ScoreMap(w, r, half, identity);
  // Known: the estimate's cell under the centre, or one of its 8 neighbours, is known (brute
  // force over all cells); that adds the column beside the known half, no more.
  long near_known = 0;
  for (int row = 0; row < w.height(); ++row)
    for (int col = 0; col < w.width(); ++col) {
      if (!r.mask[static_cast<size_t>(row) * w.width() + col]) continue;
      const Eigen::Array2i c = half.WorldToCell(w.CellCenter(col, row));
      bool known = false;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) known = known || half.At(c.x() + di, c.y() + dj).known();
      near_known += known;
    }
  EXPECT_NEAR(h.coverage, static_cast<double>(near_known) / r.cells, 1e-9);
  EXPECT_GT(near_known, static_cast<long>(left_pts.size()));
  EXPECT_LT(near_known, static_cast<long>(left_pts.size()) + 2 * w.height());
  EXPECT_NEAR(Coverage(w, r, half, identity), h.coverage, 1e-12);
  EXPECT_NEAR(h.accuracy, 1.0, 1e-9);  // what is known is right
  const MapScore x = ScoreMap(w, r, wrong, identity);
  EXPECT_NEAR(x.coverage, 1.0, 1e-9);
  EXPECT_LT(x.accuracy, 0.3);
  // A shifted frame: the estimate drawn 1 m off no longer agrees.
  const MapScore s = ScoreMap(w, r, perfect, Pose2{0.3, 0.0, 0.0});
  EXPECT_LT(s.accuracy, 0.95);
}

TEST(Metrics, AteAndRpeOnKnownTrajectories) {
  std::vector<Pose2> truth, est;
  for (int k = 0; k <= 100; ++k) truth.push_back({0.1 * k, 0.0, 0.0});
  // A rigidly moved copy has zero error after alignment.
  const Pose2 T{2.0, -1.0, 0.7};
  for (const auto& p : truth) est.push_back(T * p);
  TrajectoryError e = EvaluateTrajectory(truth, est);
  EXPECT_NEAR(e.ate_rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(e.ate_first_pose_rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(e.rpe_trans_per_m, 0.0, 1e-9);
  // A constant lateral offset of 0.1: ATE 0.1 with first-pose... alignment removes it.
  est.clear();
  for (const auto& p : truth) est.push_back({p.x, 0.1, 0.0});
  e = EvaluateTrajectory(truth, est);
  EXPECT_NEAR(e.ate_rmse_m, 0.0, 1e-9);
  // Scale error 2 %: relative error 2 % per metre; ATE from the centred alignment.
  est.clear();
  for (const auto& p : truth) est.push_back({1.02 * p.x, 0.0, 0.0});
  e = EvaluateTrajectory(truth, est);
  EXPECT_NEAR(e.rpe_trans_per_m, 0.02, 1e-9);
  double s2 = 0;  // residuals 0.02 (x - 5) after centring
  for (const auto& p : truth) s2 += std::pow(0.02 * (p.x - 5.0), 2);
  EXPECT_NEAR(e.ate_rmse_m, std::sqrt(s2 / truth.size()), 1e-9);
  EXPECT_NEAR(e.ate_first_pose_rmse_m, std::sqrt([&] {
                double a = 0;
                for (const auto& p : truth) a += std::pow(0.02 * p.x, 2);
                return a / truth.size();
              }()),
              1e-9);
}

TEST(Metrics, PairByTimeCountsMissingPoses) {
  std::vector<mapper::TimedPose> truth = {{1.0, {1, 0, 0}}, {0.5, {0.5, 0, 0}}, {2.0, {2, 0, 0}}};
  std::vector<mapper::TimedPose> est = {{0.5, {0, 0, 0}}, {1.5, {0, 0, 0}}, {2.0, {0, 0, 0}}};
  std::vector<Pose2> a, b;
  EXPECT_EQ(PairByTime(truth, est, &a, &b), 1u);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_DOUBLE_EQ(a[0].x, 0.5);
  EXPECT_DOUBLE_EQ(a[1].x, 2.0);
}

// Seed agreement: runs that differ by a rigid motion agree exactly; a noisy run is as far from
// the consensus as its noise; a broken run does not move the consensus of the others.
TEST(Metrics, SeedAgreementAlignsRunsOntoTheirMedianConsensus) {
  std::vector<mapper::TimedPose> base;
  for (int i = 0; i < 400; ++i) {
    const double s = 0.05 * i;
    base.push_back({100.0 + i, Pose2{3.0 * std::cos(s), 2.0 * std::sin(2.0 * s), s}});
  }
  const auto moved = [&](const Pose2& T) {
    std::vector<mapper::TimedPose> r = base;
    for (auto& p : r) p.pose = T * p.pose;
    return r;
  };
  // Rigid copies, one with a pose fewer: the poses every run has.
  std::vector<mapper::TimedPose> shorter = moved({1.0, -2.0, 0.3});
  shorter.pop_back();
  const Agreement same = SeedAgreement({base, moved({5.0, 1.0, -1.0}), shorter});
  EXPECT_EQ(same.poses, 399u);
  for (double r : same.rmse_m) EXPECT_NEAR(r, 0.0, 1e-9);

  // A run with ±3 cm of alternating lateral noise: its RMSE is 3 cm, the others' 0.
  std::vector<mapper::TimedPose> noisy = base;
  for (size_t i = 0; i < noisy.size(); ++i) noisy[i].pose.y += (i % 2 ? 0.03 : -0.03);
  const Agreement n = SeedAgreement({base, moved({0.5, 0.5, 0.5}), noisy});
  EXPECT_NEAR(n.rmse_m[0], 0.0, 1e-6);
  EXPECT_NEAR(n.rmse_m[1], 0.0, 1e-6);
  EXPECT_NEAR(n.rmse_m[2], 0.03, 1e-3);
  EXPECT_EQ(n.worst, 2u);
  EXPECT_NEAR(n.worst_rmse_m, n.rmse_m[2], 1e-15);

  // A broken run (its second half turned by 0.5 rad about the midpoint): the three good runs
  // stay at 0, the broken one is far off.
  std::vector<mapper::TimedPose> broken = base;
  const Pose2 mid = base[200].pose;
  const Pose2 turn = Pose2{mid.x, mid.y, 0.5} * Pose2{-mid.x, -mid.y, 0.0};
  for (size_t i = 200; i < broken.size(); ++i) broken[i].pose = turn * broken[i].pose;
  const Agreement b = SeedAgreement({base, moved({1, 1, 1}), broken, moved({-2, 0, 2})});
  EXPECT_EQ(b.worst, 2u);
  EXPECT_GT(b.worst_rmse_m, 0.3);
  for (size_t k : {0u, 1u, 3u}) EXPECT_LT(b.rmse_m[k], 1e-6) << k;

  EXPECT_EQ(SeedAgreement({base}).poses, 0u);  // one run: nothing to agree with
}

}  // namespace
}  // namespace rbpf::sim
