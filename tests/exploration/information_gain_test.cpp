#include "exploration/information_gain.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <random>

#include "exploration/navigation.h"
#include "exploration/options.h"
#include "exploration/planner.h"
#include "mapper/options.h"
#include "mapper/rbpf.h"
#include "mapper/test_world.h"

namespace rbpf::exploration {
namespace {

using mapper::Pose2;

double H(double l) {
  const double p = 1.0 / (1.0 + std::exp(-l));
  return -(p * std::log2(p) + (1.0 - p) * std::log2(1.0 - p));
}
double L(double p) { return std::log(p / (1.0 - p)); }

using Expected = std::map<std::pair<int, int>, std::pair<double, double>>;  // hits, misses

// A 180-degree laser: 181 beams a degree apart, 8 m.
SensorModel HalfCircleLaser() {
  SensorModel sensor;
  for (int b = 0; b < 181; ++b) sensor.angles_rad.push_back(-M_PI / 2 + b * M_PI / 180);
  sensor.max_range_m = 8.0;
  return sensor;
}

// The mapper's update as its cells store it: log-odds rounded to 1/kLogOddsScale.
double Lq(double p) { return std::lround(L(p) * mapper::kLogOddsScale) / mapper::kLogOddsScale; }

// Sum over cells of H(l0) - H(clamp(l0 + hits l_hit + misses l_miss)), with exact entropies and
// the mapper's steps and bounds.
double Reduction(const mapper::OccupancyGrid& g, const Expected& e) {
  const auto& p = g.params();
  double sum = 0.0;
  for (const auto& [cell, hm] : e) {
    const double l0 = g.At(cell.first, cell.second).log_odds / mapper::kLogOddsScale;
    const double l1 = std::clamp(l0 + hm.first * Lq(p.p_hit) + hm.second * Lq(p.p_miss),
                                 Lq(p.p_min), Lq(p.p_max));
    sum += H(l0) - H(l1);
  }
  return sum;
}

mapper::OccupancyGrid PartlyMappedRoom() {
  const mapper::MapperOptions o = mapper::LoadMapperOptions("", {});
  mapper::OccupancyGrid g(mapper::GridParamsFrom(o));
  // Only the left half of the test room was seen: the right is unknown.
  testing::MapFromTruth(g, testing::TestRoom(), {Pose2{-3, 0, M_PI}, Pose2{-3, -2, 2.0}}, 30.0);
  return g;
}

TEST(CellOverlay, EntropyReductionMatchesExactEntropies) {
  const mapper::OccupancyGrid g = PartlyMappedRoom();
  // No dense window, one over part of the cells, one over all: the same sum, bit for bit (cells
  // are summed in first-touch order however they are stored), before and after a Clear.
  mapper::CellBox part, all;
  part.min = {-50, -40};
  part.max = {60, 30};
  all.min = {-110, -90};
  all.max = {110, 90};
  std::vector<double> sums;
  for (const mapper::CellBox& window : {mapper::CellBox{}, part, all}) {
    CellOverlay overlay;
    overlay.SetWindow(window);
    for (int round = 0; round < 2; ++round) {
      std::mt19937 rng(1 + round);
      std::uniform_int_distribution<int> ci(-110, 110), cj(-90, 90);
      std::uniform_real_distribution<double> w(0.0, 3.0);
      Expected e;
      for (int k = 0; k < 40000; ++k) {  // enough to make the hash table grow
        const int i = ci(rng), j = cj(rng);
        const float h = static_cast<float>(k % 3 == 0 ? w(rng) : 0.0),
                    m = static_cast<float>(w(rng));
        overlay.Add(i, j, h, m);
        e[{i, j}].first += h;
        e[{i, j}].second += m;
      }
      EXPECT_EQ(overlay.size(), e.size());
      const double exact = Reduction(g, e);
      sums.push_back(overlay.EntropyReductionBits(g));
      EXPECT_NEAR(sums.back(), exact, 1e-4 * e.size());
      overlay.Clear();
      EXPECT_EQ(overlay.size(), 0u);
      EXPECT_EQ(overlay.EntropyReductionBits(g), 0.0);
    }
  }
  ASSERT_EQ(sums.size(), 6u);
  for (size_t k = 2; k < sums.size(); ++k) EXPECT_EQ(sums[k], sums[k % 2]) << k;
}

// The traversal against brute force: each beam sampled every 0.2 mm, its cells in order, the
// same rules (hit at the first occupied cell, survival through unknown cells).
TEST(SimulateScans, MatchesABruteForceRayMarch) {
  const mapper::OccupancyGrid g = PartlyMappedRoom();
  InformationGainOptions o;
  o.beams = 37;
  SensorModel sensor;
  for (int b = 0; b < 181; ++b) sensor.angles_rad.push_back(-M_PI / 2 + b * M_PI / 180 + 1e-3);
  sensor.max_range_m = 6.0;
  const std::vector<Pose2> poses = {{-2.0, 0.3, 0.1}, {0.5, -1.2, -0.4}, {2.0, 2.0, 2.5}};
  CellOverlay overlay;
  const long cells = SimulateScans(g, poses, sensor, o, &overlay);

  const double res = g.resolution(), q = res / o.unknown_free_path_m;
  Expected e;
  long brute_cells = 0;
  for (const Pose2& p : poses)
    for (int b = 0; b < o.beams; ++b) {
      const double a = p.theta + sensor.angles_rad[static_cast<size_t>(b * 180 / (o.beams - 1))];
      const Eigen::Array2i start = g.WorldToCell(p.translation());
      Eigen::Array2i last = start;
      double survive = 1.0;
      for (double t = 0.0; t <= sensor.max_range_m; t += 2e-4) {
        const Eigen::Array2i c =
            g.WorldToCell(p.translation() + t * Eigen::Vector2d(std::cos(a), std::sin(a)));
        if ((c == last).all()) continue;
        last = c;
        ++brute_cells;
        const mapper::GridCell& cell = g.At(c);
        auto& hm = e[{c.x(), c.y()}];
        if (cell.known() && cell.occupied()) {
          hm.first += survive;
          break;
        }
        if (cell.known()) {
          hm.second += survive;
        } else {
          hm.first += survive * q;
          hm.second += survive * (1.0 - q);
          survive *= 1.0 - q;
          if (survive < 0.02) break;
        }
      }
    }
  // The march can miss a cell whose corner the beam clips within 0.2 mm: allow a few.
  EXPECT_NEAR(static_cast<double>(cells), static_cast<double>(brute_cells), 0.002 * brute_cells);
  EXPECT_NEAR(overlay.EntropyReductionBits(g), Reduction(g, e), 0.005 * Reduction(g, e));
  EXPECT_GT(Reduction(g, e), 100.0);  // the unknown half holds information to gain
}

// One beam down a known-free corridor to a wall: every free cell gets one miss, the wall cell
// one hit; the gain is the closed form sum of those updates' entropy drops.
TEST(SimulateScans, OneBeamThroughKnownFreeCellsToAWall) {
  const mapper::MapperOptions mo = mapper::LoadMapperOptions("", {});
  mapper::OccupancyGrid g(mapper::GridParamsFrom(mo));
  const std::vector<testing::Segment> corridor = {{-1, -1, 5, -1}, {-1, 1, 5, 1}, {5, -1, 5, 1}};
  testing::MapFromTruth(g, corridor, {Pose2{0.0, 0.0, 0.0}}, 30.0);
  InformationGainOptions o;
  o.beams = 1;
  SensorModel sensor{{0.0}, 8.0};
  CellOverlay overlay;
  const Pose2 at{0.01, 0.01, 0.0};  // inside cell (0, 0), beam along the row j = 0
  SimulateScans(g, {at}, sensor, o, &overlay);
  Expected e;
  int i = 1;
  for (; !g.At(i, 0).occupied(); ++i) e[{i, 0}] = {0.0, 1.0};
  e[{i, 0}] = {1.0, 0.0};
  EXPECT_EQ(i, 100);  // the wall at x = 5 m
  EXPECT_NEAR(overlay.EntropyReductionBits(g), Reduction(g, e), 1e-3);
  // Stored: the cells off the bounds (the beams of the one scan crossed those nearest the robot
  // often enough to clamp them).
  size_t off_bounds = 0;
  for (const auto& [cell, hm] : e) {
    const int l = g.At(cell.first, cell.second).log_odds;
    off_bounds += l != g.min_log_odds() && l != g.max_log_odds();
  }
  EXPECT_GT(off_bounds, 50u);
  EXPECT_EQ(overlay.size(), off_bounds);

  // Seen eight times, the free cells sit at the lower bound and the wall at the upper one: the
  // beam tells nothing new, and those cells are not even stored.
  for (int k = 0; k < 7; ++k) testing::MapFromTruth(g, corridor, {Pose2{0.0, 0.0, 0.0}}, 30.0);
  ASSERT_EQ(g.At(50, 0).log_odds, g.min_log_odds());
  ASSERT_EQ(g.At(100, 0).log_odds, g.max_log_odds());
  overlay.Clear();
  SimulateScans(g, {at}, sensor, o, &overlay);
  EXPECT_EQ(overlay.size(), 0u);
  EXPECT_EQ(overlay.EntropyReductionBits(g), 0.0);
  EXPECT_EQ(Reduction(g, e), 0.0);  // the closed form agrees: no change at the bounds
}

TEST(InformationGain, WeightOrderedSubsetCoversTheMassHeaviestFirst) {
  std::vector<ParticleView> ps(4);
  const double w[] = {0.05, 0.5, 0.3, 0.15};
  for (int k = 0; k < 4; ++k) ps[static_cast<size_t>(k)].weight = w[k];
  InformationGainOptions o;
  o.particle_mass = 0.9;
  o.max_particles = 10;
  const auto sub = WeightOrderedSubset(ps, o);
  ASSERT_EQ(sub.size(), 3u);
  EXPECT_NEAR(sub[0].weight, 0.5 / 0.95, 1e-12);
  EXPECT_NEAR(sub[1].weight, 0.3 / 0.95, 1e-12);
  EXPECT_NEAR(sub[2].weight, 0.15 / 0.95, 1e-12);
  o.max_particles = 1;
  ASSERT_EQ(WeightOrderedSubset(ps, o).size(), 1u);
  EXPECT_EQ(WeightOrderedSubset(ps, o)[0].weight, 1.0);
}

TEST(InformationGain, ScanPosesEveryPathStepThenTheTurnAtTheGoal) {
  InformationGainOptions o;
  const auto along = ScanPosesAlong({{0, 0}, {2.5, 0}, {2.5, 1.0}}, o);
  ASSERT_EQ(along.size(), 3u);  // at 1, 2 and 3 m of the 3.5 m path
  EXPECT_NEAR(along[0].x, 1.0, 1e-12);
  EXPECT_NEAR(along[1].x, 2.0, 1e-12);
  EXPECT_NEAR(along[2].x, 2.5, 1e-12);
  EXPECT_NEAR(along[2].y, 0.5, 1e-12);
  EXPECT_NEAR(along[2].theta, M_PI / 2, 1e-12);
  o.turn_tolerance_rad = 0.0;
  const auto turn = GoalTurnPoses(0.0, Pose2{1, 1, 1.2}, o);
  ASSERT_EQ(turn.size(), 4u);  // arrival, then 1.2 rad in three steps of 0.4
  EXPECT_NEAR(turn[0].theta, 0.0, 1e-12);
  EXPECT_NEAR(turn[1].theta, 0.4, 1e-12);
  EXPECT_NEAR(turn[3].theta, 1.2, 1e-12);
  // As the navigation turns: only until the goal's heading is within the tolerance.
  o.turn_tolerance_rad = 1.0;
  const auto part = GoalTurnPoses(0.0, Pose2{1, 1, 1.2}, o);
  ASSERT_EQ(part.size(), 2u);  // arrival, then 0.2 rad in one step
  EXPECT_NEAR(part[1].theta, 0.2, 1e-12);
  const auto right = GoalTurnPoses(0.0, Pose2{1, 1, -2.0}, o);
  ASSERT_EQ(right.size(), 3u);  // 1.0 rad clockwise in two steps
  EXPECT_NEAR(right[2].theta, -1.0, 1e-12);
  EXPECT_EQ(GoalTurnPoses(0.0, Pose2{1, 1, 0.9}, o).size(), 1u);  // within: no turn
}

TEST(Navigation, TurnInPlaceTargetStopsAtTheToleranceOnTheNearSide) {
  EXPECT_DOUBLE_EQ(TurnInPlaceTarget(0.3, 0.5, 0.5), 0.3);
  EXPECT_NEAR(TurnInPlaceTarget(0.0, 2.0, 0.5), 1.5, 1e-12);
  EXPECT_NEAR(TurnInPlaceTarget(0.0, -2.0, 0.5), -1.5, 1e-12);
  // Across +-pi: from 3.0 to -3.0 is 0.28 rad counter-clockwise.
  EXPECT_NEAR(TurnInPlaceTarget(3.0, -3.0, 0.1), mapper::NormalizeAngle(-3.0 - 0.1), 1e-12);
  EXPECT_NEAR(TurnInPlaceTarget(0.0, 2.0, 0.0), 2.0, 1e-12);
}

// Two particles whose maps disagree on where a wall is (x = 3 or 3.5 m) and agree on another
// (x = -2 m), and whose paths differ by 0.1 m: looking at the disputed wall would tell them
// apart (the trajectory entropy drops); looking at the agreed one tells nothing.
// GMapping's tempered likelihood (ogain 3, lsigma 0.075): with a sharper one the agreed wall's
// rasterization alone tells the two maps apart (0.34 bits with rbpf-explore's lsigma 0.01).
TEST(TrajectoryGain, ObservingWhereTheMapsDisagreeConcentratesTheParticles) {
  const mapper::MapperOptions mo = mapper::LoadMapperOptions("", {"ogain=3"});
  auto world = [](double x) {
    return std::vector<testing::Segment>{{x, -3, x, 3}, {-2, -3, -2, 3}};
  };
  mapper::OccupancyGrid ma(mapper::GridParamsFrom(mo)), mb(mapper::GridParamsFrom(mo));
  testing::MapFromTruth(ma, world(3.0), {Pose2{0, 0, 0}, Pose2{0, 0, M_PI}}, 30.0);
  testing::MapFromTruth(mb, world(3.5), {Pose2{0, 0, 0}, Pose2{0, 0, M_PI}}, 30.0);
  auto path = [](double y) {
    auto n0 = std::make_shared<const mapper::TrajectoryNode>(Pose2{0, y, 0}, 0, nullptr);
    return std::make_shared<const mapper::TrajectoryNode>(Pose2{0.5, y, 0}, 1, n0);
  };
  const auto na = path(0.0), nb = path(0.1);
  const std::vector<ParticleView> subset = {{&ma, 0.5, na->pose(), na.get()},
                                            {&mb, 0.5, nb->pose(), nb.get()}};
  const SensorModel sensor = HalfCircleLaser();
  const InformationGainOptions o;
  const double disputed = TrajectoryGainBits(subset, na->pose(), {Pose2{0.5, 0, 0}}, sensor, mo, o);
  const double agreed =
      TrajectoryGainBits(subset, na->pose(), {Pose2{0.5, 0, M_PI}}, sensor, mo, o);
  EXPECT_GT(disputed, 1.0);
  EXPECT_NEAR(agreed, 0.0, 0.05);
  // One particle: nothing to tell apart.
  EXPECT_EQ(TrajectoryGainBits({subset[0]}, na->pose(), {Pose2{0.5, 0, 0}}, sensor, mo, o), 0.0);
}

// Every entropy after re-weighting is at least the floor's (the floor's variances are added to
// each step's fit), so an action's trajectory term is at most the trajectory entropy above the
// floor, whatever the maps: particles whose paths coincide give 0 even where their maps disagree.
// This bounds what the term can be worth when the filter's clouds are collapsed
// (docs/experiments/2026-12-18-why-ig-does-not-lower-the-ate.md).
TEST(TrajectoryGain, IsAtMostTheTrajectoryEntropyAboveTheFloor) {
  const mapper::MapperOptions mo = mapper::LoadMapperOptions("", {"ogain=3"});
  const SensorModel sensor = HalfCircleLaser();
  const InformationGainOptions o;
  const PoseEntropyFloor floor;
  const double floor_bits = GaussianEntropyBits(floor.Variances().asDiagonal());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const double spread : {0.0, 0.02, 0.1, 0.3}) {
    std::vector<mapper::OccupancyGrid> maps;
    std::vector<std::shared_ptr<const mapper::TrajectoryNode>> nodes;
    std::vector<ParticleView> subset;
    for (int k = 0; k < 4; ++k) maps.emplace_back(mapper::GridParamsFrom(mo));
    for (int k = 0; k < 4; ++k) {
      const double wall = 3.0 + 0.25 * k;  // the maps disagree on the wall ahead
      testing::MapFromTruth(maps[k], {{wall, -3, wall, 3}, {-2, -3, -2, 3}},
                            {Pose2{0, 0, 0}, Pose2{0, 0, M_PI}}, 30.0);
      std::shared_ptr<const mapper::TrajectoryNode> node;
      for (int t = 0; t < 5; ++t)
        node = std::make_shared<const mapper::TrajectoryNode>(
            Pose2{0.2 * t + spread * u(rng), spread * u(rng), 0.5 * spread * u(rng)}, t, node);
      nodes.push_back(node);
      subset.push_back({&maps[k], 0.25, node->pose(), node.get()});
    }
    std::vector<const mapper::TrajectoryNode*> leaves;
    for (const auto& n : nodes) leaves.push_back(n.get());
    const double before = MeanPoseEntropyBits(PoseCloudsAtSteps(leaves, o.trajectory_steps),
                                              std::vector<double>(4, 0.25), floor);
    const double gain = TrajectoryGainBits(subset, subset[0].pose,
                                           {Pose2{0.8, 0, 0}, Pose2{1.0, 0, 0.3}}, sensor, mo, o);
    SCOPED_TRACE(spread);
    EXPECT_LE(gain, before - floor_bits + 1e-9);
    if (spread == 0.0) {
      EXPECT_NEAR(before, floor_bits, 1e-9);
      EXPECT_NEAR(gain, 0.0, 1e-9);
    }
    if (spread == 0.3) {
      EXPECT_GT(gain, 1.0);  // not vacuous: spread clouds are told apart
    }
  }
}

// Prepare evaluates each distinct pose once for all actions; Bits must give the same number, bit
// for bit, with every pose prepared, with none (a deadline already past), and with some.
TEST(TrajectoryGain, PreparedPosesGiveTheSameBitsAsUnprepared) {
  const mapper::MapperOptions mo = mapper::LoadMapperOptions("", {});
  auto world = [](double x) {
    return std::vector<testing::Segment>{{x, -3, x, 3}, {-2, -3, -2, 3}, {-2, 2.5, 3.5, 2.5}};
  };
  std::vector<mapper::OccupancyGrid> maps;
  for (int k = 0; k < 3; ++k) maps.emplace_back(mapper::GridParamsFrom(mo));
  std::vector<std::shared_ptr<const mapper::TrajectoryNode>> nodes;
  std::vector<ParticleView> subset;
  for (int k = 0; k < 3; ++k) {
    testing::MapFromTruth(maps[k], world(3.0 + 0.2 * k), {Pose2{0, 0, 0}, Pose2{0, 0, M_PI}}, 30.0);
    auto n0 = std::make_shared<const mapper::TrajectoryNode>(Pose2{0, 0.05 * k, 0}, 0, nullptr);
    nodes.push_back(
        std::make_shared<const mapper::TrajectoryNode>(Pose2{0.5, 0.05 * k, 0.01 * k}, 1, n0));
    subset.push_back({&maps[k], k == 0 ? 0.5 : 0.25, nodes.back()->pose(), nodes.back().get()});
  }
  const SensorModel sensor = HalfCircleLaser();
  const InformationGainOptions o;
  // Two actions sharing their first two poses, and a third pose list prepared on its own.
  const std::vector<Pose2> a = {{0.5, 0, 0}, {1.0, 0.1, 0.2}, {1.5, 0.3, 0.4}};
  const std::vector<Pose2> b = {{0.5, 0, 0}, {1.0, 0.1, 0.2}, {1.2, -0.6, -1.0}, {1.2, -0.6, 2.0}};
  const std::vector<Pose2> c = {{0.2, 1.0, 1.5}};
  const Pose2 on = subset[0].pose;
  TrajectoryGain plain(subset, on, sensor, mo, o), all(subset, on, sensor, mo, o),
      none(subset, on, sensor, mo, o), some(subset, on, sensor, mo, o);
  all.Prepare({&a, &b, &c});
  const auto past = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  none.Prepare({&a, &b, &c}, &past);
  some.Prepare({&a});
  some.Prepare({&a, &c});  // a second call keeps the first's poses
  for (const auto* poses : {&a, &b, &c}) {
    const double expected = plain.Bits(*poses);
    EXPECT_EQ(all.Bits(*poses), expected);
    EXPECT_EQ(none.Bits(*poses), expected);
    EXPECT_EQ(some.Bits(*poses), expected);
  }
  EXPECT_GT(std::abs(plain.Bits(a)), 1e-6);  // not vacuous: the maps disagree where a looks
}

}  // namespace
}  // namespace rbpf::exploration
