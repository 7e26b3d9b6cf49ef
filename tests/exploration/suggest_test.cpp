#include "exploration/suggest.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "exploration/options.h"
#include "exploration/strategy_registry.h"
#include "mapper/error.h"
#include "mapper/occupancy_grid.h"
#include "sim/truth_map.h"
#include "sim/world.h"

namespace rbpf::exploration {
namespace {

const std::string kHouse = std::string(RBPF_SOURCE_DIR) + "/worlds/house/world.yaml";

// A pose in the house's first room, off the cell boundaries (the start lies on one): the frame
// changes below move a pose by a rounding error, which must not move it into another cell.
mapper::Pose2 Start(const sim::World& world) {
  mapper::Pose2 p = world.options().start;
  p.x += 0.513;
  p.y -= 0.279;
  return p;
}

// The grid of one 360-degree scan of the world from Start, as the loop's filter builds it.
mapper::OccupancyGrid ScanFromStart(const sim::World& world) {
  const mapper::Pose2 start = Start(world);
  mapper::OccupancyGrid grid{mapper::GridParams{}};
  std::vector<Eigen::Vector2d> ends;
  std::vector<bool> hit;
  for (int b = 0; b < 360; ++b) {
    const double a = b * M_PI / 180.0, max_range = 6.0;
    const double r = std::min(world.CastRay(start.x, start.y, a, max_range), max_range);
    ends.push_back(Eigen::Vector2d(start.x, start.y) +
                   r * Eigen::Vector2d(std::cos(a), std::sin(a)));
    hit.push_back(r < max_range);
  }
  grid.IntegrateScan({start.x, start.y}, ends, hit);
  return grid;
}

// The grid as a ROS map of its known bounds (percent occupied, -1 unknown), with `yaw` turning
// the map frame about the origin cell: cell centres keep their place in the grid's frame.
MapMessage AsMessage(const mapper::OccupancyGrid& g, double yaw) {
  const mapper::CellBox box = g.KnownBounds();
  MapMessage m;
  m.width = box.max.x() - box.min.x() + 1;
  m.height = box.max.y() - box.min.y() + 1;
  m.resolution = g.resolution();
  // map_T_grid: the grid frame's origin is where cell (0, 0)'s corner is; the message's origin
  // is the corner of cell box.min.
  const mapper::Pose2 map_T_grid{0.3, -1.2, yaw};
  m.origin =
      map_T_grid * mapper::Pose2{box.min.x() * g.resolution(), box.min.y() * g.resolution(), 0.0};
  for (int j = box.min.y(); j <= box.max.y(); ++j)
    for (int i = box.min.x(); i <= box.max.x(); ++i)
      m.data.push_back(g.At(i, j).known()
                           ? static_cast<std::int8_t>(std::lround(100.0 * g.Probability(i, j)))
                           : std::int8_t{-1});
  return m;
}

TEST(Suggest, RanksTheSameFrontierGoalsAsThePlannerOnTheFiltersGrid) {
  const sim::World world = sim::LoadWorld(kHouse, {});
  const mapper::Pose2 start = Start(world);
  const mapper::OccupancyGrid grid = ScanFromStart(world);
  ExplorerOptions explorer;
  ExplorationPlanner planner(explorer.planner, FindStrategy("frontier")->make(explorer));
  const Decision d = planner.Decide(grid, start, /*plan_path=*/false);
  ASSERT_EQ(d.status, DecisionStatus::kGoal);
  std::vector<Candidate> want;
  for (const auto& r : d.ranked)
    if (r.usable()) want.push_back(r.candidate);
  ASSERT_GE(want.size(), 2u);

  for (double yaw : {0.0, 0.7}) {
    const mapper::Pose2 map_T_grid{0.3, -1.2, yaw};
    SuggestOptions o;
    o.planner = explorer.planner;
    o.max_goals = 100;
    const Suggestion s = Suggest(AsMessage(grid, yaw), map_T_grid * start, o);
    EXPECT_EQ(s.status, "goal");
    EXPECT_EQ(s.reason, "");
    EXPECT_EQ(s.frontiers, d.frontiers);
    ASSERT_EQ(s.goals.size(), want.size()) << "yaw " << yaw;
    for (size_t k = 0; k < want.size(); ++k) {
      const mapper::Pose2 g = map_T_grid.inverse() * s.goals[k].goal;
      EXPECT_NEAR(g.x, want[k].goal.x, 1e-9) << k;
      EXPECT_NEAR(g.y, want[k].goal.y, 1e-9) << k;
      EXPECT_NEAR(std::remainder(g.theta - want[k].goal.theta, 2 * M_PI), 0.0, 1e-9) << k;
      EXPECT_NEAR(s.goals[k].score, want[k].score, 1e-9) << k;
      EXPECT_NEAR(s.goals[k].path_m, want[k].path_m, 1e-9) << k;
      EXPECT_EQ(s.goals[k].type, "frontier");
      EXPECT_EQ(s.goals[k].terms, want[k].terms);
    }
  }
}

// The world's map_server map, known within `radius_m` of the start, unknown beyond.
MapMessage KnownNearStart(const sim::World& world, double radius_m) {
  const sim::TruthMap truth = sim::LoadMapServer(world.options().map_yaml);
  const mapper::Pose2 start = world.options().start;
  MapMessage m;
  m.width = truth.width;
  m.height = truth.height;
  m.resolution = truth.resolution;
  m.origin = truth.origin;
  for (int row = 0; row < truth.height; ++row)
    for (int col = 0; col < truth.width; ++col) {
      const double x = truth.origin.x + (col + 0.5) * truth.resolution,
                   y = truth.origin.y + (row + 0.5) * truth.resolution;
      m.data.push_back(std::hypot(x - start.x, y - start.y) < radius_m ? truth.At(col, row)
                                                                       : std::int8_t{-1});
    }
  return m;
}

// A map_server map (house), known within 3 m of the start: goals on the edge of what is known.
TEST(Suggest, GoalsOnAMapServerMapAreKnownFreeCellsInTheMapFrame) {
  const sim::World world = sim::LoadWorld(kHouse, {});
  const sim::TruthMap truth = sim::LoadMapServer(world.options().map_yaml);
  const mapper::Pose2 start = world.options().start;
  const MapMessage m = KnownNearStart(world, 3.0);
  const Suggestion s = Suggest(m, start);
  ASSERT_EQ(s.status, "goal");
  ASSERT_FALSE(s.goals.empty());
  EXPECT_LE(s.goals.size(), SuggestOptions{}.max_goals);
  for (size_t k = 0; k < s.goals.size(); ++k) {
    const auto& g = s.goals[k];
    const int col = static_cast<int>(std::floor((g.goal.x - m.origin.x) / m.resolution));
    const int row = static_cast<int>(std::floor((g.goal.y - m.origin.y) / m.resolution));
    ASSERT_TRUE(truth.Inside(col, row));
    EXPECT_EQ(m.data[static_cast<size_t>(row * m.width + col)], 0) << "goal " << k;
    EXPECT_LT(std::hypot(g.goal.x - start.x, g.goal.y - start.y), 3.0);
    if (k > 0) {
      EXPECT_GE(s.goals[k - 1].score, g.score);
    }
  }
  // Everything known: nothing to explore, and the reason says so.
  MapMessage known = m;
  for (int row = 0; row < truth.height; ++row)
    for (int col = 0; col < truth.width; ++col)
      known.data[static_cast<size_t>(row * m.width + col)] = truth.At(col, row);
  const Suggestion none = Suggest(known, start);
  EXPECT_TRUE(none.goals.empty());
  EXPECT_EQ(none.status, "complete");
  EXPECT_NE(none.reason, "");
}

TEST(Suggest, BadMapsAndStrategiesAreInputErrors) {
  MapMessage m;
  m.width = 3;
  m.height = 2;
  m.data = {0, 0, 0, 0, 0, 0};
  EXPECT_NO_THROW(Suggest(m, {}));
  auto error = [](const MapMessage& map, const SuggestOptions& o) {
    try {
      Suggest(map, {}, o);
    } catch (const mapper::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  MapMessage bad = m;
  bad.data.pop_back();
  EXPECT_NE(error(bad, {}).find("5 cells for 3 x 2"), std::string::npos);
  bad = m;
  bad.data[4] = 101;
  EXPECT_NE(error(bad, {}).find("cell 4 is 101"), std::string::npos);
  bad = m;
  bad.resolution = 0.0;
  EXPECT_NE(error(bad, {}).find("resolution"), std::string::npos);
  SuggestOptions o;
  o.strategy = "magic";
  EXPECT_NE(error(m, o).find("unknown strategy 'magic'"), std::string::npos);
  o.strategy = "ig";
  EXPECT_NE(error(m, o).find("needs the laser"), std::string::npos);
  o.sensor.angles_rad = {-0.5, 0.0, 0.5};
  o.covariance = Eigen::Matrix3d(Eigen::Vector3d(0.1, -0.01, 0.1).asDiagonal());
  EXPECT_NE(error(m, o).find("covariance: must be positive semi-definite"), std::string::npos);
  o.covariance = Eigen::Matrix3d::Identity();
  (*o.covariance)(0, 1) = 0.5;
  EXPECT_NE(error(m, o).find("covariance: must be finite and symmetric"), std::string::npos);
  o.covariance = Eigen::Matrix3d::Identity();
  o.particles = 0;
  EXPECT_NE(error(m, o).find("particles must be 1..10000"), std::string::npos);
}

SensorModel LaserOf(const sim::World& world) {
  SensorModel sensor;
  for (const float a : world.options().laser.Angles()) sensor.angles_rad.push_back(a);
  sensor.max_range_m = world.options().laser.max_range_m;
  return sensor;
}

double MaxTerm(const Suggestion& s, const std::string& name) {
  double m = -1.0;
  for (const auto& g : s.goals)
    for (const auto& t : g.terms)
      if (t.first == name) m = std::max(m, t.second);
  return m;
}

// ig-map and ig on a map from elsewhere: goals with expected map gains; ig's trajectory term is 0
// for a pose without a covariance and positive with one (the observations would narrow the pose
// cloud); the same call gives the same answer.
TEST(Suggest, TheInformationGainStrategiesWeighTheMapAndThePoseCovariance) {
  const sim::World world = sim::LoadWorld(kHouse, {});
  const MapMessage m = KnownNearStart(world, 3.0);
  const mapper::Pose2 start = world.options().start;
  SuggestOptions o;
  o.sensor = LaserOf(world);
  o.planner.robot_radius_m = world.options().robot.radius_m;
  o.strategy = "ig-map";
  const Suggestion map_only = Suggest(m, start, o);
  ASSERT_EQ(map_only.status, "goal");
  EXPECT_GT(MaxTerm(map_only, "map_gain_bits"), 100.0);

  o.strategy = "ig";
  const Suggestion no_cov = Suggest(m, start, o);
  ASSERT_EQ(no_cov.status, "goal");
  EXPECT_EQ(MaxTerm(no_cov, "trajectory_gain_bits"), 0.0);

  o.covariance = Eigen::Matrix3d(Eigen::Vector3d(0.3 * 0.3, 0.3 * 0.3, 0.2 * 0.2).asDiagonal());
  const Suggestion with_cov = Suggest(m, start, o);
  ASSERT_EQ(with_cov.status, "goal");
  EXPECT_GT(MaxTerm(with_cov, "trajectory_gain_bits"), 0.1);
  EXPECT_GT(MaxTerm(with_cov, "map_gain_bits"), 100.0);
  const Suggestion again = Suggest(m, start, o);
  ASSERT_EQ(again.goals.size(), with_cov.goals.size());
  for (size_t k = 0; k < again.goals.size(); ++k) {
    EXPECT_EQ(again.goals[k].goal.x, with_cov.goals[k].goal.x);
    EXPECT_EQ(again.goals[k].score, with_cov.goals[k].score);
  }
}

}  // namespace
}  // namespace rbpf::exploration
