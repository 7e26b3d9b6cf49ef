// Decision time of the information-gain planner (issue: 30 particles, <= 64 candidates, 0.05 m
// grid, 8 m laser, p95 <= 1 s on 2 cores) and how it grows with particles and candidates. The
// filter state is made once, reproducibly: the office explored with ig-map for 450 simulated
// seconds (seed 1, rbpf-explore's mapper profile, 30 particles, alpha 50, whose route leaves
// many frontiers open), when its map offers 64 candidate goals.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>

#include "exploration/information_gain.h"
#include "exploration/options.h"
#include "exploration/planner.h"
#include "loop/exploration_run.h"
#include "sim/world.h"

namespace {

using namespace rbpf;
using namespace rbpf::exploration;
using rbpf::loop::ExplorationRun;

const std::string kWorlds = std::string(RBPF_SOURCE_DIR) + "/worlds";

struct SavedState {
  sim::World world = sim::LoadWorld(kWorlds + "/office/world.yaml", {});
  mapper::MapperOptions mapper = LoadExplorationMapperOptions("", {});
  std::unique_ptr<ExplorationRun> run;
  SensorModel sensor;
  SavedState() {
    const ExplorerOptions eo =
        LoadExplorerOptions("", {"maxTime=450", "strategy=ig-map", "ig.alpha=50"});
    run = std::make_unique<ExplorationRun>(world, mapper, eo, 1);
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

// Args: particles evaluated, candidates evaluated (exploratory ones; ig adds its loop-closing
// and revisiting actions); `budget` > 0 evaluates the goal-scan tier first (as a decision under
// a time budget does; this one never runs out); `strategy` ig-map or ig (its trajectory term
// too).
void IgDecision(benchmark::State& state, double budget, const std::string& strategy) {
  const SavedState& s = State();
  ExplorerOptions eo = LoadExplorerOptions("", {"strategy=" + strategy});
  eo.ig.budget_s = budget;
  eo.ig.max_particles = static_cast<int>(state.range(0));
  eo.ig.particle_mass = 1.0;
  eo.ig.max_candidates = static_cast<int>(state.range(1));
  eo.planner.robot_radius_m = s.world.options().robot.radius_m;
  const mapper::RbpfSlam& slam = s.run->slam();
  const FilterState filter{ViewOf(slam), s.sensor, &s.mapper};
  size_t candidates = 0;
  double ray_cells = 0.0;  // cells the simulated beams traversed, over every tier
  for (auto _ : state) {
    ExplorationPlanner planner(eo.planner, MakeStrategy(eo));
    const Decision d = planner.Decide(slam.best().map, slam.best().pose, true, &filter);
    candidates = d.ranked.size();
    ray_cells = 0.0;
    for (const RankedCandidate& r : d.ranked)
      for (const auto& [name, value] : r.candidate.terms)
        if (name == "ray_cells") ray_cells += value;
    benchmark::DoNotOptimize(d.chosen);
  }
  state.counters["candidates"] = static_cast<double>(candidates);
  state.counters["ray_cells"] = ray_cells;
  state.counters["particles"] = static_cast<double>(slam.particles().size());
}
void BM_IgMapDecision(benchmark::State& state) { IgDecision(state, 0.0, "ig-map"); }
void BM_IgMapDecisionTwoTiers(benchmark::State& state) { IgDecision(state, 1e9, "ig-map"); }
void BM_IgDecision(benchmark::State& state) { IgDecision(state, 0.0, "ig"); }
BENCHMARK(BM_IgDecision)->Unit(benchmark::kMillisecond)->Args({10, 64})->Args({30, 64});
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
