#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "exploration/strategy.h"

namespace rbpf::exploration {

struct ExplorerOptions;

// The strategies the loop, rbpf-explore and rbpf-study know, by name: one table, so a name is
// written once. The built-in ones (frontier, explore-lite, ig-map, ig) are in
// strategy_registry.cpp's table; a program or test that links the library adds its own with
// RegisterStrategy before it loads options. A new built-in strategy is its source file, one line
// in that table and one in exploration/CMakeLists.txt.
using StrategyFactory = std::function<std::unique_ptr<Strategy>(const ExplorerOptions&)>;

struct StrategyInfo {
  std::string name;     // as given to --strategy and in study files
  std::string summary;  // one line for usage texts
  StrategyFactory make;
};

// Adds `info` (or replaces the strategy of that name). Not for use while runs are being set up
// on other threads.
void RegisterStrategy(StrategyInfo info);
// The strategy of that name, or null.
const StrategyInfo* FindStrategy(const std::string& name);
// Every name, in registration order (the built-ins first).
std::vector<std::string> StrategyNames();
// "frontier, explore-lite, ig-map, ig": for messages.
std::string StrategyNameList();
// One line per strategy, "  name  summary", for usage texts.
std::string StrategyUsage();

}  // namespace rbpf::exploration
