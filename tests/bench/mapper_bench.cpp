// Micro-benchmarks of the mapper's inner loops (Google Benchmark). Run:
//   build/tests/mapper_bench --benchmark_min_time=0.2
// Debian's libbenchmark is a debug build; compare ratios within one run, not absolute times.
#include <benchmark/benchmark.h>

#include <random>

#include "../mapper/test_world.h"
#include "mapper/options.h"
#include "mapper/proposal.h"
#include "mapper/rbpf.h"
#include "mapper/scan_matcher.h"

namespace {

using namespace rbpf::mapper;

struct Fixture {
  MapperOptions o = LoadMapperOptions("", {});
  OccupancyGrid map{GridParamsFrom(o)};
  ScanMatcher matcher{o};
  LaserScan scan;
  std::vector<Eigen::Vector2f> pts;
  Pose2 truth{0.3, -0.8, 0.9};
  Fixture() {
    const auto room = rbpf::testing::TestRoom();
    rbpf::testing::MapFromTruth(map, room, {Pose2{0, -2, 0}, Pose2{2, 0, 1.5}, Pose2{-3, 2, -0.5}});
    scan = rbpf::testing::MakeScan(room, truth, truth, 0.0);
    pts = matcher.MatchPoints(scan);
  }
};

void BM_Evaluate(benchmark::State& state) {
  Fixture f;
  for (auto _ : state) benchmark::DoNotOptimize(f.matcher.Evaluate(f.map, f.truth, f.pts));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(f.pts.size()));
}
BENCHMARK(BM_Evaluate);

void BM_HillClimb(benchmark::State& state) {
  Fixture f;
  const Pose2 start{f.truth.x + 0.05, f.truth.y - 0.04, f.truth.theta + 0.03};
  for (auto _ : state) benchmark::DoNotOptimize(f.matcher.Optimize(f.map, start, f.pts, nullptr));
}
BENCHMARK(BM_HillClimb);

void BM_Proposal(benchmark::State& state) {
  Fixture f;
  const MotionModel motion(f.o.srr, f.o.srt, f.o.str, f.o.stt);
  const ImprovedProposal proposal(f.o, f.matcher, motion);
  std::mt19937_64 rng(1);
  const Pose2 prev{0.0, -1.0, 0.5};
  const Pose2 u = Between(prev, f.truth);
  for (auto _ : state)
    benchmark::DoNotOptimize(proposal.Draw(f.map, prev, u, prev * u, f.pts, rng));
}
BENCHMARK(BM_Proposal);

void BM_IntegrateScan(benchmark::State& state) {
  Fixture f;
  std::vector<Eigen::Vector2d> ends;
  std::vector<bool> hit;
  for (size_t i = 0; i < f.scan.ranges_m.size(); ++i) {
    ends.push_back(f.truth * Eigen::Vector2d(f.scan.ranges_m[i] * std::cos(f.scan.angles_rad[i]),
                                             f.scan.ranges_m[i] * std::sin(f.scan.angles_rad[i])));
    hit.push_back(true);
  }
  for (auto _ : state) {
    OccupancyGrid copy = f.map;  // shared tiles: every write clones, as after a resampling
    copy.IntegrateScan(f.truth.translation(), ends, hit);
    benchmark::DoNotOptimize(copy.BlockCount());
  }
}
BENCHMARK(BM_IntegrateScan);

}  // namespace
