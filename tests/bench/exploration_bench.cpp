// Decision time of the information-gain planner (issue: 30 particles, <= 64 candidates, 0.05 m
// grid, 8 m laser, p95 <= 1 s on 2 cores) and how it grows with particles and candidates. The
// filter state is made once, reproducibly: the office explored with ig-map for 450 simulated
// seconds (seed 1, rbpf-explore's mapper profile, 30 particles, alpha 50: the default until
// session 7, whose route leaves many frontiers open), when its map offers 64 candidate goals.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>

#include "exploration/explorer.h"
#include "exploration/information_gain.h"
#include "exploration/planner.h"
#include "sim/world.h"

namespace {

using namespace rbpf;
using namespace rbpf::exploration;

const std::string kWorlds = std::string(RBPF_SOURCE_DIR) + "/worlds";

struct SavedState {
  sim::World world = sim::LoadWorld(kWorlds + "/office/world.yaml", {});
  std::unique_ptr<ExplorationRun> run;
  SensorModel sensor;
  SavedState() {
    const ExplorerOptions eo =
        LoadExplorerOptions("", {"maxTime=450", "strategy=ig-map", "ig.alpha=50"});
    run = std::make_unique<ExplorationRun>(world, LoadExplorationMapperOptions("", {}), eo, 1);
    run->Run();
    const auto& laser = world.options().laser;
    for (int b = 0; b < laser.beams; ++b)
      sensor.angles_rad.push_back(-0.5 * laser.fov_rad + b * laser.fov_rad / (laser.beams - 1));
    sensor.max_range_m = laser.max_range_m;
  }
};

const SavedState& State() {
  static const SavedState s;
  return s;
}

// Args: particles evaluated, candidates evaluated; `budget` > 0 evaluates the goal-scan tier
// first (as a decision under a time budget does; this one never runs out).
void IgMapDecision(benchmark::State& state, double budget) {
  const SavedState& s = State();
  ExplorerOptions eo = LoadExplorerOptions("", {"strategy=ig-map"});
  eo.ig.budget_s = budget;
  eo.ig.max_particles = static_cast<int>(state.range(0));
  eo.ig.particle_mass = 1.0;
  eo.ig.max_candidates = static_cast<int>(state.range(1));
  eo.planner.robot_radius_m = s.world.options().robot.radius_m;
  const mapper::RbpfSlam& slam = s.run->slam();
  const FilterState filter{ViewOf(slam), s.sensor};
  size_t candidates = 0;
  for (auto _ : state) {
    ExplorationPlanner planner(eo.planner, MakeStrategy(eo));
    const Decision d = planner.Decide(slam.best().map, slam.best().pose, true, &filter);
    candidates = d.ranked.size();
    benchmark::DoNotOptimize(d.chosen);
  }
  state.counters["candidates"] = static_cast<double>(candidates);
  state.counters["particles"] = static_cast<double>(slam.particles().size());
}
void BM_IgMapDecision(benchmark::State& state) { IgMapDecision(state, 0.0); }
void BM_IgMapDecisionTwoTiers(benchmark::State& state) { IgMapDecision(state, 1e9); }
BENCHMARK(BM_IgMapDecisionTwoTiers)->Unit(benchmark::kMillisecond)->Args({10, 64})->Args({30, 64});
BENCHMARK(BM_IgMapDecision)
    ->Unit(benchmark::kMillisecond)
    ->Args({1, 64})
    ->Args({5, 64})
    ->Args({10, 64})
    ->Args({20, 64})
    ->Args({30, 64})
    ->Args({30, 8})
    ->Args({30, 16})
    ->Args({30, 32});

// The frontier baseline on the same state, for scale.
void BM_FrontierDecision(benchmark::State& state) {
  const SavedState& s = State();
  ExplorerOptions eo = LoadExplorerOptions("", {});
  eo.planner.robot_radius_m = s.world.options().robot.radius_m;
  const mapper::RbpfSlam& slam = s.run->slam();
  for (auto _ : state) {
    ExplorationPlanner planner(eo.planner, MakeStrategy(eo));
    const Decision d = planner.Decide(slam.best().map, slam.best().pose, true);
    benchmark::DoNotOptimize(d.chosen);
  }
}
BENCHMARK(BM_FrontierDecision)->Unit(benchmark::kMillisecond);

}  // namespace
