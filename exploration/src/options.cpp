// The loop's options and the strategies made from them: loaded from
// exploration/config/default.yaml over the defaults, with --set overrides and ranges.
#include "exploration/options.h"

#include <cmath>

#include "exploration/strategy_registry.h"
#include "mapper/error.h"
#include "mapper/settings.h"
#include "mapper/yaml_config.h"

namespace rbpf::exploration {

using mapper::InputError;

extern const char* const kDefaultExplorerYaml;    // generated from config/default.yaml
extern const char* const kExplorationMapperYaml;  // generated from config/mapper.yaml

const std::string& DefaultExplorerYaml() {
  static const std::string text(kDefaultExplorerYaml);
  return text;
}

mapper::MapperOptions LoadExplorationMapperOptions(const std::string& config_path,
                                                   const std::vector<std::string>& sets,
                                                   std::string* merged_yaml) {
  return mapper::LoadMapperOptions(
      {kExplorationMapperYaml, "exploration/config/mapper.yaml", "mapper."}, config_path, sets,
      merged_yaml);
}

const mapper::SettingsTable<ExplorerOptions>& ExplorerSettings() {
  // Every number within a range that keeps a decision's work and a run's length bounded
  // (wide: 10x and more what any world or study of the project uses).
  static const mapper::SettingsTable<ExplorerOptions> table = [] {
    constexpr double kTiny = 1e-9;  // the lower bound of a setting that must be > 0
    const auto radians = [](double deg) { return deg * M_PI / 180.0; };
    mapper::SettingsTable<ExplorerOptions> t;
    t.Text(
        "strategy", [](auto& o) -> auto& { return o.strategy; },
        [](const std::string& s) {
          return FindStrategy(s) ? std::string()
                                 : "unknown strategy '" + s + "' (" + StrategyNameList() + ")";
        });
    t.Number(
        "maxDistance", kTiny, 1e6, [](auto& o) -> auto& { return o.max_distance_m; });
    t.Number(
        "maxTime", kTiny, 1e7, [](auto& o) -> auto& { return o.max_time_s; });
    t.Number(
        "frontier.minSize", 0.0, 100.0,
        [](auto& o) -> auto& { return o.planner.frontier.min_size_m; });
    t.Number(
        "frontier.clusterGap", 0.0, 10.0,
        [](auto& o) -> auto& { return o.planner.frontier.cluster_gap_m; });
    t.Number(
        "frontier.minUnknownArea", 0.0, 1e4,
        [](auto& o) -> auto& { return o.planner.frontier.min_unknown_area_m2; });
    t.Number(
        "frontier.reachExtra", 0.0, 10.0,
        [](auto& o) -> auto& { return o.planner.frontier.reach_extra_m; });
    t.Number(
        "planner.maxIterations", 1, 10000000,
        [](auto& o) -> auto& { return o.planner.path.max_iterations; });
    t.Number(
        "planner.guideTube", 0.0, 1000.0,
        [](auto& o) -> auto& { return o.planner.path.guide_tube_m; });
    t.Number(
        "planner.attempts", 1, 10000, [](auto& o) -> auto& { return o.planner.path_attempts; });
    t.Number(
        "planner.setAsideWindow", kTiny, 1000.0,
        [](auto& o) -> auto& { return o.planner.set_aside_window_m; });
    t.Number(
        "safetyMargin", 0.0, 10.0, [](auto& o) -> auto& { return o.planner.safety_margin_m; });
    t.Number(
        "replan.hysteresis", 0.0, 1e6, [](auto& o) -> auto& { return o.hysteresis; });
    t.Number(
        "replan.ratio", 0.0, 1e3, [](auto& o) -> auto& { return o.ratio; });
    t.Number(
        "progressTimeout", kTiny, 1e6, [](auto& o) -> auto& { return o.progress_timeout_s; });
    t.Number(
        "viewMargin", 0.0, 180.0, [](auto& o) -> auto& { return o.view_margin_rad; }, +radians);
    t.Number(
        "retryFailed", 0, 1000, [](auto& o) -> auto& { return o.retry_rounds; });
    t.Number(
        "exploreLite.potentialScale", -1e6, 1e6,
        [](auto& o) -> auto& { return o.explore_lite.potential_scale; });
    t.Number(
        "exploreLite.gainScale", -1e6, 1e6,
        [](auto& o) -> auto& { return o.explore_lite.gain_scale; });
    t.Number(
        "exploreLite.progressTimeout", kTiny, 1e6,
        [](auto& o) -> auto& { return o.explore_lite.progress_timeout_s; });
    t.Number(
        "ig.alpha", 0.0, 1e9, [](auto& o) -> auto& { return o.ig.alpha; });
    t.Number(
        "ig.beams", 1, 10000, [](auto& o) -> auto& { return o.ig.beams; });
    t.Number(
        "ig.pathStep", 0.01, 1000.0, [](auto& o) -> auto& { return o.ig.path_step_m; });
    t.Number(
        "ig.turnStep", 0.01, 2.0 * M_PI, [](auto& o) -> auto& { return o.ig.turn_step_rad; });
    t.Number(
        "ig.unknownFreePath", kTiny, 1000.0,
        [](auto& o) -> auto& { return o.ig.unknown_free_path_m; });
    t.Number(
        "ig.particleMass", kTiny, 1.0, [](auto& o) -> auto& { return o.ig.particle_mass; });
    t.Number(
        "ig.maxParticles", 1, 10000, [](auto& o) -> auto& { return o.ig.max_particles; });
    t.Number(
        "ig.maxCandidates", 1, 10000, [](auto& o) -> auto& { return o.ig.max_candidates; });
    t.Number(
        "ig.budget", 0.0, 1e6, [](auto& o) -> auto& { return o.ig.budget_s; });
    t.Number(
        "ig.trajectorySteps", 1, 100000, [](auto& o) -> auto& { return o.ig.trajectory_steps; });
    t.Number(
        "ig.loopMin", 0.0, 1e6, [](auto& o) -> auto& { return o.ig.loop_min_m; });
    t.Number(
        "ig.loopRatio", kTiny, 1e3, [](auto& o) -> auto& { return o.ig.loop_ratio; });
    t.Number(
        "ig.maxLoopActions", 0, 10000, [](auto& o) -> auto& { return o.ig.max_loop_actions; });
    t.Number(
        "ig.maxRevisitActions", 0, 10000,
        [](auto& o) -> auto& { return o.ig.max_revisit_actions; });
    t.Number(
        "ig.revisitSpacing", 0.01, 1e6, [](auto& o) -> auto& { return o.ig.revisit_spacing_m; });
    return t;
  }();
  return table;
}

ExplorerOptions LoadExplorerOptions(const std::string& config_path,
                                    const std::vector<std::string>& sets,
                                    std::string* merged_yaml) {
  mapper::StrictConfig cfg(DefaultExplorerYaml(), "exploration/config/default.yaml");
  cfg.SetPrefix("explore.");
  if (!config_path.empty()) cfg.MergeFile(config_path);
  for (const auto& s : sets) cfg.Set(s);
  ExplorerOptions o;
  ExplorerSettings().Load(cfg, &o);
  if (merged_yaml) *merged_yaml = cfg.Yaml();
  return o;
}

SetAssignments RouteSetAssignments(const std::vector<std::string>& sets) {
  SetAssignments out;
  for (const auto& s : sets) {
    if (s.rfind("mapper.", 0) == 0)
      out.mapper.push_back(s.substr(7));
    else if (s.rfind("explore.", 0) == 0)
      out.explore.push_back(s.substr(8));
    else
      out.world.push_back(s);
  }
  return out;
}

std::unique_ptr<Strategy> MakeStrategy(const ExplorerOptions& o) {
  const StrategyInfo* s = FindStrategy(o.strategy);
  if (!s) throw InputError("unknown strategy '" + o.strategy + "' (" + StrategyNameList() + ")");
  return s->make(o);
}

}  // namespace rbpf::exploration
