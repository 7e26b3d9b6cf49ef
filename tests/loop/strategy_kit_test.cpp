// The kit every exploration strategy passes: it explores `tiny` completely without contact, the
// same seed gives the same run whatever the thread count, and it stops at its budget. The kit
// runs over every registered strategy, including a toy one registered here, which shows what a
// new strategy needs: a class and a RegisterStrategy call (or, for a built-in, one line in
// strategy_registry.cpp's table).
#include <gtest/gtest.h>

#include <string>

#include "exploration/information_gain.h"
#include "exploration/options.h"
#include "exploration/strategy_registry.h"
#include "loop/exploration_run.h"
#include "mapper/error.h"
#include "mapper/rbpf.h"
#include "sim/world.h"

namespace rbpf::exploration {
namespace {

using loop::ExplorationResult;
using loop::ExplorationRun;

// The toy: the reachable frontier with the most cells first, whatever the path.
class LargestFrontierStrategy : public Strategy {
 public:
  std::string name() const override { return "toy-largest"; }
  double progress_timeout_s() const override { return 15.0; }
  std::vector<Candidate> Candidates(const DecisionInput& in) const override {
    std::vector<Candidate> out;
    for (size_t i = 0; i < in.frontiers->size(); ++i) {
      const Frontier& f = (*in.frontiers)[i];
      if (!f.reachable()) continue;
      Candidate c = CandidateAt(*in.map, CandidateType::kFrontier, static_cast<int>(i),
                                f.nearest_goal, f.heading, f.nearest_cost_m);
      c.score = f.size_m;
      c.terms = {{"size_m", f.size_m}};
      out.push_back(std::move(c));
    }
    return out;
  }
};

const bool kToyRegistered = [] {
  RegisterStrategy(
      {"toy-largest", "the largest reachable frontier first (a test's toy)",
       [](const ExplorerOptions&) { return std::make_unique<LargestFrontierStrategy>(); }});
  return true;
}();

sim::World Tiny() {
  return sim::LoadWorld(std::string(RBPF_SOURCE_DIR) + "/worlds/tiny/world.yaml", {});
}

class StrategyKit : public ::testing::TestWithParam<std::string> {};

TEST_P(StrategyKit, ExploresTinyCompletelyAndReproducibly) {
  ASSERT_TRUE(kToyRegistered);
  const sim::World world = Tiny();
  mapper::MapperOptions mo = LoadExplorationMapperOptions("", {"particles=10"});
  const ExplorerOptions eo = LoadExplorerOptions("", {"maxTime=600", "strategy=" + GetParam()});
  ExplorationRun a(world, mo, eo, 3);
  const ExplorationResult ra = a.Run();
  EXPECT_EQ(ra.strategy, GetParam());
  EXPECT_EQ(ra.termination, Termination::kComplete);
  EXPECT_GE(ra.coverage, 0.95);
  EXPECT_EQ(ra.collisions, 0);
  mo.threads = 1;
  ExplorationRun b(world, mo, eo, 3);
  b.Run();
  EXPECT_EQ(a.decisions_jsonl(), b.decisions_jsonl());
  EXPECT_EQ(a.entropy_csv(), b.entropy_csv());
  if (GetParam() == "ig-map" || GetParam() == "ig") {
    EXPECT_NE(a.decisions_jsonl().find("map_gain_bits"), std::string::npos);
  }
}

TEST_P(StrategyKit, StopsAtItsBudget) {
  const sim::World world = Tiny();
  const mapper::MapperOptions mo = LoadExplorationMapperOptions("", {"particles=5"});
  const ExplorerOptions eo = LoadExplorerOptions("", {"maxDistance=0.5", "strategy=" + GetParam()});
  ExplorationRun run(world, mo, eo, 1);
  const ExplorationResult r = run.Run();
  EXPECT_EQ(r.termination, Termination::kBudget);
  EXPECT_GE(r.distance_m, 0.5);
  EXPECT_LT(r.distance_m, 0.55);  // stopped within a few integration steps of the budget
}

INSTANTIATE_TEST_SUITE_P(Registered, StrategyKit, ::testing::ValuesIn(StrategyNames()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           std::string n = p.param;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

TEST(StrategyRegistry, NamesTheBuiltInsFirstAndRefusesUnknownNames) {
  const std::vector<std::string> names = StrategyNames();
  ASSERT_GE(names.size(), 4u);
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 4),
            (std::vector<std::string>{"frontier", "explore-lite", "ig-map", "ig"}));
  EXPECT_NE(StrategyUsage().find("explore-lite"), std::string::npos);
  try {
    LoadExplorerOptions("", {"strategy=nope"});
    FAIL() << "an unknown strategy was accepted";
  } catch (const mapper::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown strategy 'nope' (frontier, explore-lite"),
              std::string::npos)
        << e.what();
  }
}

// Without a budget the decision evaluates the full scans (path and goal) of every action at once;
// under a budget (here one that never runs out) it evaluates the goal scans of all actions first,
// then the full scans. Both must give the same candidates, term for term, bit for bit.
TEST(InformationGainStrategy, NoBudgetGivesTheTermsOfABudgetThatNeverRunsOut) {
  const sim::World world =
      sim::LoadWorld(std::string(RBPF_SOURCE_DIR) + "/worlds/unreachable/world.yaml", {});
  ExplorationRun run(world, LoadExplorationMapperOptions("", {"particles=6"}),
                     LoadExplorerOptions("", {"maxTime=40", "strategy=frontier"}), 1);
  run.Run();
  const auto& laser = world.options().laser;
  SensorModel sensor;
  for (int b = 0; b < laser.beams; ++b)
    sensor.angles_rad.push_back(-0.5 * laser.fov_rad + b * laser.fov_rad / (laser.beams - 1));
  sensor.max_range_m = laser.max_range_m;
  const mapper::RbpfSlam& slam = run.slam();
  const FilterState filter{ViewOf(slam), sensor, &slam.options()};
  std::vector<std::vector<Candidate>> out;
  for (const double budget : {0.0, 1e9}) {
    ExplorerOptions eo = LoadExplorerOptions("", {"strategy=ig"});
    eo.ig.budget_s = budget;
    eo.planner.robot_radius_m = world.options().robot.radius_m;
    ExplorationPlanner planner(eo.planner, MakeStrategy(eo));
    const Decision d = planner.Decide(slam.best().map, slam.best().pose, true, &filter);
    out.emplace_back();
    for (const auto& r : d.ranked) out.back().push_back(r.candidate);
  }
  ASSERT_EQ(out[0].size(), out[1].size());
  ASSERT_GE(out[0].size(), 2u);
  for (size_t k = 0; k < out[0].size(); ++k) {
    EXPECT_EQ(out[0][k].type, out[1][k].type);
    EXPECT_EQ(out[0][k].score, out[1][k].score) << k;
    EXPECT_EQ(out[0][k].terms, out[1][k].terms) << k;
  }
  double gain = 0.0;  // the comparison is not vacuous: some action expects to learn
  for (const auto& c : out[0])
    for (const auto& t : c.terms)
      if (t.first == "map_gain_bits") gain = std::max(gain, t.second);
  EXPECT_GT(gain, 10.0);
}

}  // namespace
}  // namespace rbpf::exploration
