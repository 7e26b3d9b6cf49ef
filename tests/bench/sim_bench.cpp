// Simulator speed (issue: one 360-beam scan with 10 m range at 0.05 m; a whole route on office).
#include <benchmark/benchmark.h>

#include <string>

#include "sim/simulator.h"

namespace {

using namespace rbpf::sim;

const std::string kWorlds = std::string(RBPF_SOURCE_DIR) + "/worlds";

void BM_Scan360Beams10m(benchmark::State& state) {
  const World world = LoadWorld(kWorlds + "/office/world.yaml",
                                {"laser.beams=360", "laser.fov=360", "laser.maxRange=10"});
  Simulator sim(world, 1);
  // Poses along the office's middle corridor and a room: long and short beams.
  const Pose2 poses[] = {{17.0, 6.0, 0.3}, {17.0, 12.0, 1.6}, {9.5, 10.0, -2.0}, {2.0, 18.0, 0.0}};
  size_t k = 0;
  for (auto _ : state) {
    SimScan s = sim.ScanAt(poses[k++ % 4], 0.0);
    benchmark::DoNotOptimize(s.scan.ranges_m.data());
  }
  state.SetItemsProcessed(state.iterations() * 360);
}
BENCHMARK(BM_Scan360Beams10m);

void BM_OfficeRoute(benchmark::State& state) {
  const World world = LoadWorld(kWorlds + "/office/world.yaml", {});
  const Route route = LoadRoute(kWorlds + "/office/route.yaml", world);
  double sim_s = 0.0;
  for (auto _ : state) {
    Simulator sim(world, 1);
    const RouteResult r = RunRoute(sim, route, nullptr, [](const SimScan& s) {
      benchmark::DoNotOptimize(s.scan.ranges_m.data());
    });
    sim_s += r.time_s;
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OfficeRoute)->Unit(benchmark::kMillisecond);

}  // namespace
