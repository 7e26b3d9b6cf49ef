#include "sim/world.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "mapper/distance_transform.h"
#include "mapper/error.h"
#include "sim_test_util.h"

namespace rbpf::sim {
namespace {

using testing::MakeWorld;
using testing::SquareRoom;
using testing::TempDir;
using testing::WriteText;

TEST(World, LaserMatchesAnalyticDistancesInASquareRoom) {
  const std::string dir = TempDir("room");
  // Free [1, 5]^2 on a 0.05 grid; the walls' inner faces lie on cell boundaries.
  const World w = MakeWorld(dir, SquareRoom(4.0), "start: {x: 2.3, y: 2.6, theta: 0.0}\n");
  const double x = 2.3, y = 2.6;
  for (int k = 0; k < 360; ++k) {
    const double a = -M_PI + (k + 0.37) * (2 * M_PI / 360);
    const double c = std::cos(a), s = std::sin(a);
    double expect = std::numeric_limits<double>::infinity();
    if (c > 0) expect = std::min(expect, (5.0 - x) / c);
    if (c < 0) expect = std::min(expect, (1.0 - x) / c);
    if (s > 0) expect = std::min(expect, (5.0 - y) / s);
    if (s < 0) expect = std::min(expect, (1.0 - y) / s);
    EXPECT_NEAR(w.CastRay(x, y, a, 10.0), expect, 1e-9) << "angle " << a;
  }
  // Max range: nothing within 0.5 m.
  EXPECT_DOUBLE_EQ(w.CastRay(x, y, 0.0, 0.5), 0.5);
}

TEST(World, LaserSeesLandmarkDiscsExactly) {
  const std::string dir = TempDir("pole");
  const World w = MakeWorld(dir, SquareRoom(6.0),
                            "start: {x: 2.0, y: 2.0, theta: 0.0}\n"
                            "landmarks:\n  - {x: 5.0, y: 2.0, radius: 0.1}\n");
  EXPECT_NEAR(w.CastRay(2.0, 2.0, 0.0, 10.0), 2.9, 1e-12);
  // A ray passing 0.05 m off the centre: distance to the chord point.
  const double a = std::atan2(0.05, 3.0);
  const double d = std::hypot(3.0, 0.05);
  const double off = d * std::sin(a - std::atan2(0.05, 3.0));  // 0: aimed at (5, 2.05)
  (void)off;
  const double along = d * std::cos(0.0);
  const double half_chord = std::sqrt(0.1 * 0.1 - 0.05 * 0.05 * 9.0 / (9.0 + 0.0025));
  EXPECT_NEAR(w.CastRay(2.0, 2.0, a, 10.0), along * 3.0 / d * d / 3.0 - half_chord, 2e-3);
  // Collisions respect the disc.
  EXPECT_TRUE(w.DiscCollides(4.75, 2.0, 0.18));
  EXPECT_FALSE(w.DiscCollides(4.65, 2.0, 0.18));
}

TEST(World, DiscCollisionIsExactAgainstCells) {
  const std::string dir = TempDir("disc");
  MapBuilder room = SquareRoom(4.0);
  room.SetPixel(60, 60, MapBuilder::kOccupied);  // one obstacle cell [3.0, 3.05]^2
  const World w = MakeWorld(dir, room, "start: {x: 2, y: 2, theta: 0}\n");
  // Inner face of the west wall at x = 1.0.
  EXPECT_FALSE(w.DiscCollides(1.181, 2.0, 0.18));
  EXPECT_TRUE(w.DiscCollides(1.179, 2.0, 0.18));
  // Diagonally off the cell's corner (3.05, 3.05): the corner point is what matters.
  EXPECT_TRUE(w.DiscCollides(3.05 + 0.12, 3.05 + 0.12, 0.18));   // 0.170 from the corner
  EXPECT_FALSE(w.DiscCollides(3.05 + 0.13, 3.05 + 0.13, 0.18));  // 0.184 from the corner
  EXPECT_TRUE(w.DiscCollides(3.025, 3.05 + 0.179, 0.18));        // above the cell's face
  // Outside the map counts as obstacle.
  EXPECT_TRUE(w.DiscCollides(-0.5, 2.0, 0.18));
}

TEST(World, DistanceTransformMatchesBruteForce) {
  std::mt19937 rng(3);
  const int w = 37, h = 23;
  std::vector<float> f(w * h, std::numeric_limits<float>::infinity());
  std::vector<std::pair<int, int>> sites;
  for (int k = 0; k < 12; ++k) {
    const int c = static_cast<int>(rng() % w), r = static_cast<int>(rng() % h);
    f[r * w + c] = 0.0f;
    sites.emplace_back(c, r);
  }
  std::vector<std::uint8_t> site(w * h);
  for (int i = 0; i < w * h; ++i) site[i] = f[i] == 0.0f;
  const std::vector<float> d = mapper::SquaredDistanceTransform(site, w, h);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      float best = std::numeric_limits<float>::infinity();
      for (auto [sc, sr] : sites)
        best = std::min(best, static_cast<float>((sc - c) * (sc - c) + (sr - r) * (sr - r)));
      EXPECT_FLOAT_EQ(d[r * w + c], best);
    }
}

void ExpectWorldError(const std::string& world_yaml, const std::vector<std::string>& sets,
                      const std::string& fragment) {
  try {
    LoadWorld(world_yaml, sets);
    FAIL() << "no error";
  } catch (const mapper::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(World, BadWorldFilesNameTheFileAndKey) {
  const std::string dir = TempDir("bad");
  SquareRoom(4.0).WritePgm(dir, "map");
  const std::string f = dir + "/w.yaml";
  WriteText(f, "map: map.yaml\nstart: {x: 3, y: 3, theta: 0}\n");
  EXPECT_NO_THROW(LoadWorld(f, {}));
  ExpectWorldError(f, {"laser.noise=-0.1"},
                   "--set laser.noise=-0.1: key 'laser.noise' must be in [0, 10]");
  ExpectWorldError(f, {"odometry.alpha3=-1"}, "key 'odometry.alpha3' must be in [0, 10]");
  ExpectWorldError(f, {"robot.radius=x"}, "must be a finite number");
  ExpectWorldError(f, {"start.x=0.5"}, "key 'start' (0.5, 3) puts the robot");
  ExpectWorldError(f, {"start.x=50"}, "is outside the map");
  ExpectWorldError(f, {"nosuch=1"}, "unknown key 'nosuch'");
  WriteText(f, "map: map.yaml\nrobot: {radius: 0.2, wheels: 3}\n");
  ExpectWorldError(f, {}, "w.yaml:2: unknown key 'robot.wheels'");
  WriteText(f, "start: {x: 3, y: 3, theta: 0}\n");
  ExpectWorldError(f, {}, "w.yaml: missing key 'map'");
  WriteText(f, "map: nothere.yaml\n");
  ExpectWorldError(f, {}, "nothere.yaml: cannot open map YAML");
  WriteText(f, "map: map.yaml\nstart: {x: 3, y: 3, theta: 0}\nlandmarks:\n  - {x: 1, y: 2}\n");
  ExpectWorldError(f, {}, "a landmark needs x, y and radius");
  WriteText(f,
            "map: map.yaml\nstart: {x: 3, y: 3, theta: 0}\nlandmarks:\n  - {x: 1, y: 2, r: 1}\n");
  ExpectWorldError(f, {}, "unknown landmark key 'r'");
  ExpectWorldError(dir + "/missing.yaml", {}, "missing.yaml: cannot open world file");
  ExpectWorldError(dir, {}, ": is a directory, not a YAML file");
}

TEST(World, SetOverridesAnyKeyIncludingLists) {
  const std::string dir = TempDir("set");
  SquareRoom(4.0).WritePgm(dir, "map");
  WriteText(dir + "/w.yaml", "map: map.yaml\nstart: {x: 3, y: 3, theta: 0}\n");
  const World w = LoadWorld(dir + "/w.yaml", {"laser.beams=360", "laser.fov=360",
                                              "landmarks=[{x: 2, y: 2, radius: 0.1}]"});
  EXPECT_EQ(w.options().laser.beams, 360);
  ASSERT_EQ(w.options().landmarks.size(), 1u);
  EXPECT_DOUBLE_EQ(w.options().landmarks[0].radius, 0.1);
  const auto a = w.options().laser.Angles();
  EXPECT_NEAR(a[1] - a[0], 2 * M_PI / 360, 1e-6);
}

// The struct defaults of WorldOptions are sim/config/world_default.yaml's: a program that fills
// the options itself gets the world a file without those keys gives.
TEST(World, StructDefaultsAreTheYamlDefaults) {
  // tiny sets its map, start pose and seed (1, the default); every other key is the file's.
  const WorldOptions y =
      LoadWorldOptions(std::string(RBPF_SOURCE_DIR) + "/worlds/tiny/world.yaml", {});
  const std::vector<std::string> differ = WorldSettings().Differences(y, WorldOptions{});
  EXPECT_EQ(differ, (std::vector<std::string>{"map", "start.x", "start.y", "start.theta"}));
  std::vector<std::string> declared = WorldSettings().Keys(),
                           in_yaml = mapper::YamlLeafKeys(YAML::Load(DefaultWorldYaml()));
  std::sort(declared.begin(), declared.end());
  std::sort(in_yaml.begin(), in_yaml.end());
  EXPECT_EQ(declared, in_yaml);
  // A struct a program fills is checked against the same ranges.
  WorldOptions o;
  EXPECT_EQ(WorldSettings().Check(o), "");
  o.robot.radius_m = 0.0;
  EXPECT_EQ(WorldSettings().Check(o), "robot.radius: 0 is outside (0, 10]");
}

}  // namespace
}  // namespace rbpf::sim
