#include "exploration/streaming.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "exploration/options.h"
#include "sim/world.h"

namespace rbpf::exploration {
namespace {

const std::string kHouse = std::string(RBPF_SOURCE_DIR) + "/worlds/house/world.yaml";

// Noise-free scans of the house along a straight drive from its start (odometry = truth), as a
// robot's driver would hand them over.
std::vector<mapper::LaserScan> Drive(const sim::World& world, int scans) {
  const sim::LaserOptions& laser = world.options().laser;
  std::vector<mapper::LaserScan> out;
  for (int k = 0; k < scans; ++k) {
    mapper::LaserScan s;
    s.odom = world.options().start;
    s.odom.x += 0.05 * k;
    s.angles_rad = laser.Angles();
    s.max_range_m = laser.max_range_m;
    s.timestamp_s = 0.2 * k;
    for (float a : s.angles_rad)
      s.ranges_m.push_back(static_cast<float>(
          world.CastRay(s.odom.x, s.odom.y, s.odom.theta + a, laser.max_range_m)));
    out.push_back(std::move(s));
  }
  return out;
}

Suggestion Fed(const std::string& strategy, const std::vector<mapper::LaserScan>& scans) {
  ExplorerOptions o;
  o.strategy = strategy;
  mapper::MapperOptions m = LoadExplorationMapperOptions("", {"particles=8", "threads=1"});
  StreamingExplorer explorer(m, o);
  EXPECT_EQ(explorer.WhereNext().status, "no-map");
  for (const auto& s : scans) explorer.AddScan(s);
  EXPECT_GT(explorer.filter().stats().updates, 0u);
  return explorer.WhereNext(100);
}

TEST(StreamingExplorer, ScansInRankedGoalsOutForEveryStrategy) {
  const sim::World world = sim::LoadWorld(kHouse, {});
  const std::vector<mapper::LaserScan> scans = Drive(world, 20);
  for (const std::string strategy : {"frontier", "ig-map", "ig"}) {
    const Suggestion s = Fed(strategy, scans);
    EXPECT_EQ(s.status, "goal") << strategy << ": " << s.reason;
    ASSERT_FALSE(s.goals.empty()) << strategy;
    for (size_t k = 1; k < s.goals.size(); ++k) EXPECT_GE(s.goals[k - 1].score, s.goals[k].score);
    if (strategy != "frontier") {
      // The information-gain strategies scored on the filter's particles: a map gain term.
      bool gain = false;
      for (const auto& [name, value] : s.goals.front().terms)
        gain = gain || (name.find("gain") != std::string::npos && value > 0.0);
      EXPECT_TRUE(gain) << strategy;
    }
    // Reproducible: the same scans give the same answer.
    const Suggestion again = Fed(strategy, scans);
    ASSERT_EQ(again.goals.size(), s.goals.size());
    for (size_t k = 0; k < s.goals.size(); ++k) {
      EXPECT_EQ(again.goals[k].goal.x, s.goals[k].goal.x);
      EXPECT_EQ(again.goals[k].score, s.goals[k].score);
    }
  }
}

}  // namespace
}  // namespace rbpf::exploration
