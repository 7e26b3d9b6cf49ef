// The exploration loop's options (exploration/config/default.yaml documents every key), their
// loading, and the strategy they name. No simulator types: a robot's own program builds them
// too.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "exploration/information_gain.h"
#include "exploration/planner.h"
#include "exploration/strategy.h"
#include "mapper/options.h"
#include "mapper/settings.h"

namespace rbpf::exploration {

// The loop's options (exploration/config/default.yaml documents every key).
struct ExplorerOptions {
  std::string strategy = "frontier";
  double max_distance_m = 1000.0, max_time_s = 3600.0;
  PlannerConfig planner;
  double hysteresis = 2.0, ratio = 0.5;
  double progress_timeout_s = 15.0;
  // At a goal the robot turns in place only until the goal's heading (a frontier goal faces the
  // unknown) is this far inside the laser's field of view: fov/2 - view_margin_rad from its own
  // (at least kMinTurnTolerance_rad); with a 360-degree laser it never turns.
  double view_margin_rad = 30.0 * M_PI / 180.0;
  // When every remaining frontier was tried, the goals set aside after failures get this many
  // more rounds (from wherever the robot is then) before the run ends `complete`.
  int retry_rounds = 1;
  ExploreLiteParams explore_lite;
  InformationGainOptions ig;
};

const std::string& DefaultExplorerYaml();
// Every key of DefaultExplorerYaml() with its range and its member of ExplorerOptions: loads
// the options, and checks a struct a program filled itself (Check: "" when valid).
const mapper::SettingsTable<ExplorerOptions>& ExplorerSettings();

// The mapper's options for exploration: mapper/config/default.yaml, then the exploration profile
// exploration/config/mapper.yaml, then `config_path` (if not empty), then `sets`.
mapper::MapperOptions LoadExplorationMapperOptions(const std::string& config_path,
                                                   const std::vector<std::string>& sets,
                                                   std::string* merged_yaml = nullptr);
// Defaults + config file + "KEY=VALUE" overrides; InputError on unknown keys or bad values.
// With `merged_yaml`: the merged settings as YAML text too (--print-config).
ExplorerOptions LoadExplorerOptions(const std::string& config_path,
                                    const std::vector<std::string>& sets,
                                    std::string* merged_yaml = nullptr);
// rbpf-explore's --set routing: "mapper.KEY=V" sets a mapper key, "explore.KEY=V" a loop key,
// any other "KEY=V" a world key (the prefixes are removed).
struct SetAssignments {
  std::vector<std::string> world, mapper, explore;
};
SetAssignments RouteSetAssignments(const std::vector<std::string>& sets);

// The strategy named in the options; InputError for an unknown name.
std::unique_ptr<Strategy> MakeStrategy(const ExplorerOptions& options);

}  // namespace rbpf::exploration
