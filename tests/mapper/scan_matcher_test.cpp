#include "mapper/scan_matcher.h"

#include <gtest/gtest.h>

#include <random>

#include "mapper/options.h"
#include "mapper/rbpf.h"
#include "mapper/test_world.h"

namespace rbpf::mapper {
namespace {

MapperOptions Defaults() { return LoadMapperOptions("", {}); }

OccupancyGrid MapOfRoom(const MapperOptions& o) {
  OccupancyGrid g(GridParamsFrom(o));
  testing::MapFromTruth(g, testing::TestRoom(),
                        {Pose2{0, -2, 0}, Pose2{2, 0, 1.5}, Pose2{-3, 2, -0.5}, Pose2{0, 2.5, 3.0},
                         Pose2{3.5, 2.5, -2.0}},
                        o.max_usable_range_m);
  return g;
}

TEST(ScanMatcher, RecoversPerturbedPose) {
  const MapperOptions o = Defaults();
  const OccupancyGrid g = MapOfRoom(o);
  const ScanMatcher m(o);
  const auto room = testing::TestRoom();
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> dxy(-0.12, 0.12), dth(-0.06, 0.06);
  for (const Pose2& truth : {Pose2{0.5, -1.5, 0.3}, Pose2{-2.5, 1.0, -1.2}, Pose2{2.0, 2.0, 2.5}}) {
    const LaserScan s = testing::MakeScan(room, truth, truth, 0.0);
    const auto pts = m.MatchPoints(s);
    for (int k = 0; k < 5; ++k) {
      const Pose2 start{truth.x + dxy(rng), truth.y + dxy(rng), truth.theta + dth(rng)};
      MatchScore score;
      const Pose2 found = m.Optimize(g, start, pts, &score);
      EXPECT_NEAR(found.x, truth.x, 0.03);
      EXPECT_NEAR(found.y, truth.y, 0.03);
      EXPECT_NEAR(NormalizeAngle(found.theta - truth.theta), 0.0, 0.015);
      EXPECT_GT(score.valid_beams, 150);
    }
  }
}

// The fast evaluation (field + lookup tables) against an oracle that searches the occupied
// cells around each corner directly and calls exp(); with GMapping's zero score for endpoints
// in never-observed cells and with unknownScore 0.5 (poses shifted so that endpoints fall behind
// the walls, where nothing was observed).
class FastLikelihood : public ::testing::TestWithParam<double> {};

TEST_P(FastLikelihood, MatchesBruteForce) {
  MapperOptions o = Defaults();
  o.unknown_score = GetParam();
  const OccupancyGrid g = MapOfRoom(o);
  const ScanMatcher m(o);
  const auto room = testing::TestRoom();
  const int r = o.kernel_size + 1;
  auto dist2 = [&](int i, int j) {
    int best = -1;
    for (int dj = -r; dj <= r; ++dj)
      for (int di = -r; di <= r; ++di)
        if (g.At(i + di, j + dj).occupied() && (best < 0 || di * di + dj * dj < best))
          best = di * di + dj * dj;
    return best;
  };
  const Pose2 truth{0.3, -0.8, 0.9};
  const LaserScan s = testing::MakeScan(room, truth, truth, 0.0);
  const auto pts = m.MatchPoints(s);
  const double u = o.unknown_score;
  int unknown_corners = 0;
  for (const Pose2& p :
       {truth, Pose2{0.33, -0.78, 0.92}, Pose2{0.25, -0.9, 0.85}, Pose2{0.45, -0.6, 0.9}}) {
    double score = 0, ll = 0;
    int valid = 0;
    for (const auto& q : pts) {
      const Eigen::Vector2d w = p * Eigen::Vector2d(q.x(), q.y());
      const double gx = w.x() / o.delta_m - 0.5, gy = w.y() / o.delta_m - 0.5;
      const int i = static_cast<int>(std::floor(gx)), j = static_cast<int>(std::floor(gy));
      const double fx = gx - i, fy = gy - j;
      bool any = false;
      for (int c = 0; c < 4; ++c) {
        const int ci = i + (c & 1), cj = j + (c >> 1);
        const double wgt = ((c & 1) ? fx : 1 - fx) * ((c >> 1) ? fy : 1 - fy);
        const int d2 = dist2(ci, cj);
        const double dm2 = d2 * o.delta_m * o.delta_m;
        const bool unknown = d2 < 0 && !g.At(ci, cj).known();
        unknown_corners += unknown;
        score += wgt * (unknown ? u : d2 < 0 ? 0.0 : std::exp(-dm2 / o.sigma));
        ll += wgt * (unknown ? (1.0 - u) * -0.5 : d2 < 0 ? -0.5 : std::max(-0.5, -dm2 / o.lsigma));
        any |= d2 >= 0;
      }
      valid += any;
    }
    const MatchScore fast = m.Evaluate(g, p, pts);
    EXPECT_NEAR(fast.score, score, 1e-3 * std::abs(score) + 1e-3);
    EXPECT_NEAR(fast.log_likelihood, ll, 1e-3 * std::abs(ll) + 1e-3);
    EXPECT_EQ(fast.valid_beams, valid);
    // The partial evaluations give the same values bit for bit.
    EXPECT_EQ(m.Score(g, p, pts), fast.score);
    EXPECT_EQ(m.LogLikelihood(g, p, pts), fast.log_likelihood);
  }
  EXPECT_GT(pts.size(), 128u);    // beams in three chunks of the evaluation
  EXPECT_GT(unknown_corners, 0);  // the shifted poses put endpoints where nothing was observed
}

INSTANTIATE_TEST_SUITE_P(UnknownScore, FastLikelihood, ::testing::Values(0.0, 0.5));

TEST(ScanMatcher, MatchPointsSkipsLongAndNoReturnBeams) {
  MapperOptions o = Defaults();
  o.max_usable_range_m = 4.0;
  const ScanMatcher m(o);
  LaserScan s;
  s.ranges_m = {1.0f, 5.0f, 81.83f, 3.9f};
  s.angles_rad = {0.0f, 0.1f, 0.2f, 0.3f};
  EXPECT_EQ(m.MatchPoints(s).size(), 2u);
  o.lskip = 1;
  EXPECT_EQ(ScanMatcher(o).MatchPoints(s).size(), 1u);
}

}  // namespace
}  // namespace rbpf::mapper
