#include "sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "mapper/carmen_log.h"
#include "mapper/error.h"
#include "sim/carmen_writer.h"
#include "sim/follower.h"
#include "sim_test_util.h"

namespace rbpf::sim {
namespace {

using testing::MakeWorld;
using testing::SquareRoom;
using testing::TempDir;
using testing::WriteText;

std::string WorldsDir() { return std::string(RBPF_SOURCE_DIR) + "/worlds"; }

std::string SimulateLog(const World& world, const Route& route, std::uint64_t seed,
                        RouteResult* result = nullptr) {
  Simulator sim(world, seed);
  CarmenLogWriter log(world.options().laser, {"test"});
  const RouteResult r = RunRoute(
      sim, route, [&](const OdometrySample& o) { log.Odometry(o); },
      [&](const SimScan& s) { log.Scan(s); });
  if (result) *result = r;
  return log.text();
}

TEST(Simulator, SameWorldRouteAndSeedGiveByteIdenticalLogs) {
  const World world = LoadWorld(WorldsDir() + "/tiny/world.yaml", {});
  const Route route = LoadRoute(WorldsDir() + "/tiny/route.yaml", world);
  RouteResult r;
  const std::string a = SimulateLog(world, route, 7, &r);
  const std::string b = SimulateLog(world, route, 7);
  const std::string c = SimulateLog(world, route, 8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_EQ(r.status, FollowStatus::kReached);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.scans, 20u);
}

TEST(Simulator, LogRoundTripsThroughTheMapperReader) {
  const World world = LoadWorld(WorldsDir() + "/tiny/world.yaml", {});
  Simulator sim(world, 3);
  CarmenLogWriter log(world.options().laser, {"round trip"});
  std::vector<SimScan> scans;
  for (int k = 0; k < 200; ++k) {
    const StepOutput out = sim.Step({0.2, 0.1});
    if (out.odometry) log.Odometry(*out.odometry);
    if (out.scan) {
      log.Scan(*out.scan);
      scans.push_back(*out.scan);
    }
  }
  const std::string dir = TempDir("rt");
  WriteText(dir + "/log.clf", log.text());
  mapper::CarmenReader reader(dir + "/log.clf", {mapper::BeamAngles::kCarmen, std::nullopt, true});
  size_t k = 0;
  while (auto s = reader.Next()) {
    ASSERT_LT(k, scans.size());
    const mapper::LaserScan& e = scans[k].scan;
    EXPECT_EQ(s->timestamp_text, e.timestamp_text);
    ASSERT_EQ(s->ranges_m.size(), e.ranges_m.size());
    for (size_t i = 0; i < e.ranges_m.size(); ++i) {
      EXPECT_NEAR(s->ranges_m[i], e.ranges_m[i], 5e-4);
      EXPECT_NEAR(s->angles_rad[i], e.angles_rad[i], 1e-5);
    }
    EXPECT_NEAR(s->odom.x, e.odom.x, 1e-6);
    EXPECT_NEAR(s->odom.theta, e.odom.theta, 1e-6);
    EXPECT_DOUBLE_EQ(s->max_range_m, world.options().laser.max_range_m);
    ++k;
  }
  EXPECT_EQ(k, scans.size());
  EXPECT_EQ(reader.malformed(), 0u);
  EXPECT_GT(reader.odom_read(), k);
}

TEST(Simulator, A360DegreeLaserIsWrittenAsRobotLaser1) {
  const World world =
      LoadWorld(WorldsDir() + "/tiny/world.yaml", {"laser.beams=360", "laser.fov=360"});
  Simulator sim(world, 1);
  CarmenLogWriter log(world.options().laser, {});
  const StepOutput out = sim.Step({});
  log.Scan(*out.scan);
  const std::string dir = TempDir("rl1");
  WriteText(dir + "/log.clf", log.text());
  mapper::CarmenReader reader(dir + "/log.clf", {mapper::BeamAngles::kCarmen, std::nullopt, true});
  const auto s = reader.Next();
  ASSERT_TRUE(s);
  EXPECT_NE(log.text().find("ROBOTLASER1"), std::string::npos);
  EXPECT_NEAR(s->angles_rad.front(), -M_PI, 1e-6);
  EXPECT_NEAR(s->angles_rad[359], M_PI - 2 * M_PI / 360, 1e-5);
}

TEST(Simulator, LaserNoiseAndDropsHaveTheConfiguredStatistics) {
  const std::string dir = TempDir("noise");
  const World w = MakeWorld(dir, SquareRoom(4.0),
                            "start: {x: 3, y: 3, theta: 0}\n"
                            "laser: {beams: 181, fov: 180.0, noise: 0.02, dropProbability: 0.1}\n");
  Simulator sim(w, 5);
  double sum = 0, sum2 = 0;
  long n = 0, dropped = 0, total = 0;
  for (int k = 0; k < 300; ++k) {
    const SimScan s = sim.ScanAt(w.options().start, 0.1 * k);
    for (size_t i = 0; i < s.scan.ranges_m.size(); ++i) {
      ++total;
      if (s.scan.ranges_m[i] >= w.options().laser.max_range_m) {
        ++dropped;
        continue;
      }
      const double a = s.scan.angles_rad[i];
      const double truth = w.CastRay(3, 3, a, 8.0);
      const double e = s.scan.ranges_m[i] - truth;
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  EXPECT_NEAR(sum / n, 0.0, 0.001);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.02, 0.001);
  EXPECT_NEAR(static_cast<double>(dropped) / total, 0.1, 0.01);
}

TEST(Follower, ReachesBlocksAndGetsStuck) {
  const std::string dir = TempDir("follow");
  MapBuilder m(10.0, 6.0, 0.05);
  m.Rect(0.5, 0.5, 9.5, 5.5, MapBuilder::kFree);
  m.Rect(5.0, 0.5, 5.2, 4.0, MapBuilder::kOccupied);  // a wall with a way round at the top
  const World w = MakeWorld(dir, m, "start: {x: 1.5, y: 1.5, theta: 0}\n");
  const double radius = w.options().robot.radius_m;
  const std::function<bool(double, double)> free = [&](double x, double y) {
    return !w.DiscCollides(x, y, radius);
  };
  const std::function<bool(double, double)> unchecked;
  auto drive = [&](std::vector<Eigen::Vector2d> path, bool check) {
    Simulator sim(w, 1);
    PathFollower f(w.options().follower, w.options().robot, 0.025);
    f.SetPath(std::move(path), 0.0);
    bool collided = false;
    while (sim.time() < 120.0) {
      const Twist cmd = f.Step(sim.truth(), sim.time(), check ? free : unchecked, collided);
      if (f.status() != FollowStatus::kRunning) break;
      collided = sim.Step(cmd).collided;
    }
    return std::make_pair(f.status(), sim.truth());
  };
  const auto reached = drive({{1.5, 1.5}, {3.0, 4.7}, {7.0, 4.7}, {8.0, 1.5}}, true);
  EXPECT_EQ(reached.first, FollowStatus::kReached);
  EXPECT_NEAR(reached.second.x, 8.0, 0.2);
  // Straight through the wall: blocked before touching it (the path ahead is checked) ...
  EXPECT_EQ(drive({{1.5, 1.5}, {8.0, 1.5}}, true).first, FollowStatus::kBlocked);
  // ... or, unchecked, blocked by the collision itself.
  const auto hit = drive({{1.5, 1.5}, {8.0, 1.5}}, false);
  EXPECT_EQ(hit.first, FollowStatus::kBlocked);
  EXPECT_LT(hit.second.x, 5.0 - radius + 1e-6);
}

TEST(Route, BadRoutesNameTheFileAndLine) {
  const World world = LoadWorld(WorldsDir() + "/tiny/world.yaml", {});
  const std::string dir = TempDir("route");
  auto expect = [&](const std::string& text, const std::string& fragment) {
    WriteText(dir + "/r.yaml", text);
    try {
      LoadRoute(dir + "/r.yaml", world);
      FAIL() << "no error for " << text;
    } catch (const mapper::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect("waypoints: []\n", "at least one point");
  expect("waypoints:\n  - [1, 2, 3]\n", "r.yaml:2: key 'waypoints': each waypoint must be [x, y]");
  expect("waypoints:\n  - [2.5, 2]\n  - [a, 2]\n",
         "r.yaml:3: key 'waypoints': coordinates must be numbers");
  expect("waypoints:\n  - [100, 2]\n", "outside the map");
  expect("waypoints:\n  - [4.0, 2.0]\n", "inside an obstacle");
  expect("waypoints:\n  - [2.5, 2]\nspeed: 3\n", "unknown key 'speed'");
}

TEST(Worlds, EveryShippedRouteIsDrivenWithoutCollision) {
  for (const char* name : {"tiny", "office", "corridor-loop", "house", "hall-poles", "cave",
                           "unreachable", "warehouse"}) {
    const std::string dir = WorldsDir() + "/" + name;
    const World world = LoadWorld(dir + "/world.yaml", {});
    const Route route = LoadRoute(dir + "/route.yaml", world);
    Simulator sim(world, world.options().seed);
    const RouteResult r = RunRoute(sim, route, nullptr, nullptr);
    EXPECT_EQ(r.status, FollowStatus::kReached) << name;
    EXPECT_FALSE(r.timed_out) << name;
    EXPECT_EQ(r.collisions, 0) << name;
  }
}

}  // namespace
}  // namespace rbpf::sim
