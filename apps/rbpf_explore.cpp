// rbpf-explore: a simulated robot explores a world on its own, mapping with the RBPF.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "exploration/explorer.h"
#include "exploration/strategy_registry.h"
#include "mapper/error.h"
#include "mapper/options.h"
#include "mapper/output_dir.h"
#include "sim/world.h"

namespace {

using namespace rbpf;

// Ctrl-C ends the run where it is; the outputs so far are written (termination `interrupted`).
std::atomic<bool> g_interrupted{false};
extern "C" void OnInterrupt(int) { g_interrupted.store(true); }

constexpr const char* kUsage =
    "usage: rbpf-explore --world W.yaml [--config C.yaml] [--mapper-config M.yaml]\n"
    "                    [--set KEY=VALUE]... [--strategy S] [--seed N] [--max-distance M]\n"
    "                    [--max-time T] [--frames] [--log] --out DIR\n"
    "Explores the world from an empty map until no reachable frontier is left (complete), the\n"
    "budget is spent, or the robot cannot move. --strategy (default frontier), one of:\n"
    "%STRATEGIES%"
    "--set explore.KEY=V sets a loop key (exploration/config/default.yaml), --set mapper.KEY=V a\n"
    "mapper key (mapper/config/default.yaml; rbpf-explore runs the profile\n"
    "exploration/config/mapper.yaml over it, then --mapper-config), --set KEY=V a world key\n"
    "(sim/config/world_default.yaml).\n"
    "Writes summary.json, entropy.csv, decisions.jsonl, map.pgm + map.yaml, final.png,\n"
    "entropy.png (with gnuplot), trajectory.tum (the best particle's path per mapper update, map\n"
    "frame) and truth.tum (the true poses then, world frame) into DIR; with --frames, "
    "DIR/frames/decision_NNNN.png per "
    "decision; with --log, DIR/log.clf (the run's odometry and scans as a CARMEN log, for\n"
    "rbpf-slam) and DIR/truth.txt (the true pose per scan, for rbpf-eval).\n";

int Run(int argc, char** argv) {
  const apps::Args args(argc, argv,
                        {"--world", "--config", "--mapper-config", "--set", "--strategy", "--seed",
                         "--max-distance", "--max-time", "--out"},
                        {"--frames", "--log", "--help", "-h"});
  std::string usage = kUsage;
  usage.replace(usage.find("%STRATEGIES%"), 12, exploration::StrategyUsage());
  if (args.Has("--help") || args.Has("-h")) {
    std::cout << usage;
    return 0;
  }
  if (!args.Has("--world") || !args.Has("--out"))
    throw mapper::InputError("usage: --world and --out are required\n" + usage);
  exploration::SetAssignments sets = exploration::RouteSetAssignments(args.GetAll("--set"));
  std::vector<std::string>& explore_sets = sets.explore;
  if (args.Has("--strategy")) explore_sets.push_back("strategy=" + args.Get("--strategy"));
  if (args.Has("--max-distance"))
    explore_sets.push_back("maxDistance=" + args.Get("--max-distance"));
  if (args.Has("--max-time")) explore_sets.push_back("maxTime=" + args.Get("--max-time"));
  const exploration::ExplorerOptions options =
      exploration::LoadExplorerOptions(args.Get("--config"), explore_sets);
  const mapper::MapperOptions mapper =
      exploration::LoadExplorationMapperOptions(args.Get("--mapper-config"), sets.mapper);
  const sim::World world = sim::LoadWorld(args.Get("--world"), sets.world);
  const std::uint64_t seed =
      args.Has("--seed") ? apps::ParseSeed(args.Get("--seed")) : world.options().seed;
  // Checked before the run; the outputs move into --out together at the end, and those of an
  // earlier run into the same folder that this one does not write (frames/, log.clf) go.
  mapper::OutputDir out_dir(
      args.Get("--out"),
      {"summary.json", "entropy.csv", "decisions.jsonl", "map.pgm", "map.yaml", "final.png",
       "entropy.png", "trajectory.tum", "truth.tum", "frames", "log.clf", "truth.txt"});
  const std::string out = out_dir.staging();

  exploration::ExplorationRun run(world, mapper, options, seed);
  if (args.Has("--frames")) {
    apps::MakeDirs(out + "/frames");
    run.SetFramesDir(out + "/frames");
  }
  if (args.Has("--log"))
    run.RecordLog({"written by rbpf-explore: world " + args.Get("--world") + ", strategy " +
                   options.strategy + ", seed " + std::to_string(seed)});
  run.SetStopFlag(&g_interrupted);
  std::signal(SIGINT, OnInterrupt);
  // The fraction is of the budget, which a run that completes does not use up.
  apps::Progress progress("rbpf-explore", "budget left at most");
  const exploration::ExplorationResult r = run.Run([&](const exploration::ProgressInfo& p) {
    char b[160];
    std::snprintf(b, sizeof b, "coverage %3.0f%%, %.1f m, simulated %.0f s, goal (%.1f, %.1f)",
                  100.0 * p.coverage, p.distance_m, p.time_s, p.goal.x, p.goal.y);
    progress.Update(p.fraction, b);
  });
  progress.Finish();
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C while writing stops at once
  const bool plotted = run.Write(out, r);
  out_dir.Commit();
  std::printf("%s: %s, coverage %.3f, %.1f m, %.0f s, %ld decisions, %ld collisions\n",
              r.strategy.c_str(), exploration::ToString(r.termination), r.coverage, r.distance_m,
              r.time_s, r.decisions, r.collisions);
  std::printf(
      "ATE %.3f m, map accuracy %.3f, map entropy %.0f bits, decision p50 %.1f ms, p95 %.1f ms, "
      "wall %.1f s\n",
      r.ate_rmse_m, r.map_accuracy, r.map_entropy_bits, 1e3 * r.decision_time_p50_s,
      1e3 * r.decision_time_p95_s, r.wall_s);
  std::printf(
      "wrote %s/{summary.json,entropy.csv,decisions.jsonl,map.pgm,map.yaml,final.png,"
      "trajectory.tum,truth.tum%s%s}\n",
      out_dir.dir().c_str(), plotted ? ",entropy.png" : "",
      args.Has("--log") ? ",log.clf,truth.txt" : "");
  if (!plotted)
    std::printf(
        "(no entropy.png: gnuplot is not installed; scripts/install-deps.sh installs it)\n");
  if (r.termination == exploration::Termination::kInterrupted) {
    std::printf("interrupted: the outputs so far are in %s\n", out_dir.dir().c_str());
    return 130;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return rbpf::apps::RunMain("rbpf-explore", Run, argc, argv); }
