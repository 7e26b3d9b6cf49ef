// The trajectory entropy the loop and the studies report (exploration/entropy.h with the
// mapper's drift covariance, mapper/drift.h) on the scripted loop route of corridor-loop: it
// rises while the robot drives into unknown terrain and falls when the loop closes.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "exploration/entropy.h"
#include "exploration/options.h"
#include "mapper/rbpf.h"
#include "sim/simulator.h"
#include "sim/world.h"

namespace rbpf::exploration {
namespace {

struct Sample {
  double path_m;           // the drift model's path length
  double pose_bits;        // entropy of the current pose estimate (cloud plus drift)
  double trajectory_bits;  // the path-averaged trajectory entropy
  double drift_xy_var;     // trace of the drift covariance's x-y block
};

TEST(TrajectoryEntropy, RisesOffTheMapAndFallsWhenTheCorridorLoopCloses) {
  const std::string dir = std::string(RBPF_SOURCE_DIR) + "/worlds/corridor-loop";
  const sim::World world = sim::LoadWorld(dir + "/world.yaml", {});
  const sim::Route route = sim::LoadRoute(dir + "/route.yaml", world);
  mapper::MapperOptions o = LoadExplorationMapperOptions("", {"threads=1"});
  ASSERT_TRUE(o.drift.enabled);
  mapper::RbpfSlam slam(o);
  sim::Simulator sim(world, 1);
  std::vector<Sample> samples;
  const sim::RouteResult r = sim::RunRoute(
      sim, route, [](const sim::OdometrySample&) {},
      [&](const sim::SimScan& s) {
        if (!slam.AddScan(s.scan)) return;
        const std::vector<ParticleView> view = ViewOf(slam);
        std::vector<const mapper::TrajectoryNode*> leaves;
        std::vector<double> w;
        for (const ParticleView& p : view) {
          leaves.push_back(p.node);
          w.push_back(p.weight);
        }
        samples.push_back(
            {slam.drift().path_m(), GaussianEntropyBits(slam.PoseEstimate().cov),
             TrajectoryEntropyBits(leaves, w, PoseEntropyFloor{}, &slam.drift().History()),
             slam.drift().Covariance().topLeftCorner<2, 2>().trace()});
      });
  ASSERT_EQ(r.status, sim::FollowStatus::kReached);
  ASSERT_GT(samples.size(), 40u);
  // The route: 23 m east, 15 m north, 25 m west, 15 m south (back onto the first corridor near
  // the start, x = 3), then 9 m east over the start. The loop closes on the last side.
  const auto at = [&](double path) {
    return *std::find_if(samples.begin(), samples.end(),
                         [&](const Sample& s) { return s.path_m >= path; });
  };
  const Sample start = samples[1], before_close = at(75.0);
  const Sample last = samples.back();
  const double peak_trajectory =
      std::max_element(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) {
        return a.trajectory_bits < b.trajectory_bits;
      })->trajectory_bits;
  // Off the map: the pose and the trajectory entropy grow by bits, not by noise (seed 1:
  // +7.5 and +6.0 bits; then -5.6 and -2.0 bits from the peak once the loop closed).
  EXPECT_GT(before_close.pose_bits, start.pose_bits + 3.0);
  EXPECT_GT(before_close.trajectory_bits, start.trajectory_bits + 2.0);
  // The loop closes: the pose's drift falls back to a small fraction of its peak, and the
  // trajectory entropy, the path smoothed as the bridge between the two ends, falls too.
  EXPECT_GE(slam.drift().reentries(), 1u);
  EXPECT_LT(last.drift_xy_var, 0.25 * before_close.drift_xy_var);
  EXPECT_LT(last.pose_bits, before_close.pose_bits - 2.0);
  EXPECT_LT(last.trajectory_bits, peak_trajectory - 1.0);
}

}  // namespace
}  // namespace rbpf::exploration
