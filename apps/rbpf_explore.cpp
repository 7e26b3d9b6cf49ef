// rbpf-explore: a simulated robot explores a world on its own, mapping with the RBPF.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "exploration/options.h"
#include "exploration/strategy_registry.h"
#include "loop/exploration_run.h"
#include "mapper/error.h"
#include "mapper/options.h"
#include "mapper/output_dir.h"
#include "mapper/text.h"
#include "sim/world.h"

namespace {

using namespace rbpf;

// Ctrl-C ends the run where it is; the outputs so far are written (termination `interrupted`).
std::atomic<bool> g_interrupted{false};
extern "C" void OnInterrupt(int) { g_interrupted.store(true); }

int Run(int argc, char** argv) {
  const exploration::ExplorerOptions defaults = exploration::LoadExplorerOptions("", {});
  const auto app = apps::NewApp(
      "rbpf-explore",
      "Explores a simulated world from an empty map, mapping with the RBPF, until no reachable "
      "frontier is left, the budget is spent or the robot cannot move; Ctrl-C stops it with the "
      "outputs so far. Writes summary.json, entropy.csv, decisions.jsonl, map.pgm + map.yaml, "
      "final.png, entropy.png, consistency.csv, nees.png, trajectory.tum and truth.tum into DIR "
      "(docs/formats.md).",
      "Strategies:\n" + exploration::StrategyUsage() +
          "Settings: --set explore.KEY=V sets a loop key (exploration/config/default.yaml), "
          "--set mapper.KEY=V a mapper key (mapper/config/default.yaml, under the profile "
          "exploration/config/mapper.yaml, then --mapper-config), --set KEY=V a world key "
          "(sim/config/world_default.yaml, then the world file). Exit codes: 0 done, 2 bad "
          "input, 130 interrupted.");
  std::string world_path, out_arg, config, mapper_config, strategy, seed_text, max_distance,
      max_time;
  std::vector<std::string> set_items;
  bool frames = false, log = false, print_config = false;
  app->add_option("--world", world_path, "world file (worlds/<name>/world.yaml)")->required();
  app->add_option("--out", out_arg, "output folder (its outputs replaced all at once)");
  app->add_option("--strategy", strategy,
                  "frontier | explore-lite | ig-map | ig | a registered one (default " +
                      defaults.strategy + ")");
  app->add_option("--seed", seed_text, "seed of the run (default: the world's seed)");
  app->add_option(
      "--max-distance", max_distance,
      "distance budget [m] (default " + mapper::JsonNumber(defaults.max_distance_m) + ")");
  app->add_option(
      "--max-time", max_time,
      "simulated time budget [s] (default " + mapper::JsonNumber(defaults.max_time_s) + ")");
  app->add_option("--config", config, "YAML file over the loop's defaults");
  app->add_option("--mapper-config", mapper_config, "YAML file over the mapper's profile");
  app->add_option("--set", set_items, "explore.KEY=V, mapper.KEY=V or KEY=V (repeatable)")
      ->expected(1)
      ->take_all();
  app->add_flag("--frames", frames, "also DIR/frames/decision_NNNN.png, one per decision");
  app->add_flag("--log", log,
                "also DIR/log.clf (the run's odometry and scans, for rbpf-slam) and DIR/truth.txt");
  app->add_flag("--print-config", print_config, "print the merged settings as YAML and exit");
  if (!apps::ParseCommandLine(*app, argc, argv)) return 0;
  exploration::SetAssignments sets = exploration::RouteSetAssignments(set_items);
  std::vector<std::string>& explore_sets = sets.explore;
  if (!strategy.empty()) explore_sets.push_back("strategy=" + strategy);
  if (!max_distance.empty()) explore_sets.push_back("maxDistance=" + max_distance);
  if (!max_time.empty()) explore_sets.push_back("maxTime=" + max_time);
  std::string explore_yaml, mapper_yaml, world_yaml;
  const exploration::ExplorerOptions options =
      exploration::LoadExplorerOptions(config, explore_sets, &explore_yaml);
  const mapper::MapperOptions mapper =
      exploration::LoadExplorationMapperOptions(mapper_config, sets.mapper, &mapper_yaml);
  if (print_config) {
    sim::LoadWorldOptions(world_path, sets.world, &world_yaml);
    const auto indent = [](const std::string& text) {
      std::string o;
      for (size_t i = 0; i < text.size(); ++i) {
        if (i == 0 || text[i - 1] == '\n') o += "  ";
        o += text[i];
      }
      return o;
    };
    std::cout << "# rbpf-explore: each layer's defaults, then its file, then --set\nexplore:\n"
              << indent(explore_yaml) << "mapper:\n"
              << indent(mapper_yaml) << "world:\n"
              << indent(world_yaml);
    return 0;
  }
  if (out_arg.empty()) throw mapper::InputError("usage: --out is required (see --help)");
  const sim::World world = sim::LoadWorld(world_path, sets.world);
  const std::uint64_t seed = seed_text.empty() ? world.options().seed : apps::ParseSeed(seed_text);
  // Checked before the run; the outputs move into --out together at the end, and those of an
  // earlier run into the same folder that this one does not write (frames/, log.clf) go.
  mapper::OutputDir out_dir(
      out_arg, {"summary.json", "entropy.csv", "decisions.jsonl", "map.pgm", "map.yaml",
                "final.png", "entropy.png", "trajectory.tum", "truth.tum", "frames", "log.clf",
                "truth.txt", "consistency.csv", "nees.png"});
  const std::string out = out_dir.staging();

  loop::ExplorationRun run(world, mapper, options, seed);
  if (frames) {
    apps::MakeDirs(out + "/frames");
    run.SetFramesDir(out + "/frames");
  }
  if (log)
    run.RecordLog({"written by rbpf-explore: world " + world_path + ", strategy " +
                   options.strategy + ", seed " + std::to_string(seed)});
  run.SetStopFlag(&g_interrupted);
  std::signal(SIGINT, OnInterrupt);
  // The bar is the budget used, which a run that completes does not use up: the time left it
  // gives is an upper bound.
  apps::Progress progress("rbpf-explore", "budget left at most");
  const loop::ExplorationResult r = run.Run([&](const loop::ProgressInfo& p) {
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
  const mapper::ConsistencyReport& c = r.consistency;
  std::printf("pose %s\n", mapper::ConsistencyLine(c).c_str());
  std::printf(
      "wrote %s/{summary.json,entropy.csv,consistency.csv,decisions.jsonl,map.pgm,map.yaml,"
      "final.png,trajectory.tum,truth.tum%s%s}\n",
      out_dir.dir().c_str(), plotted ? ",entropy.png,nees.png" : "",
      log ? ",log.clf,truth.txt" : "");
  if (!plotted)
    std::printf(
        "(no entropy.png or nees.png: gnuplot is not installed; scripts/install-deps.sh installs "
        "it)\n");
  if (r.termination == exploration::Termination::kInterrupted) {
    std::printf("interrupted: the outputs so far are in %s\n", out_dir.dir().c_str());
    return 130;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return rbpf::apps::RunMain("rbpf-explore", Run, argc, argv); }
