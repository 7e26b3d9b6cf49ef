// The table of exploration strategies by name (see strategy_registry.h).
#include "exploration/strategy_registry.h"

#include <algorithm>
#include <deque>
#include <mutex>

#include "exploration/information_gain.h"
#include "exploration/options.h"

namespace rbpf::exploration {
namespace {

std::vector<StrategyInfo> BuiltIns() {
  return {
      {"frontier", "the nearest frontier by path length (Yamauchi 1997)",
       [](const ExplorerOptions& o) { return MakeFrontierStrategy(o.progress_timeout_s); }},
      {"explore-lite", "explore_lite's published frontier cost, with its defaults",
       [](const ExplorerOptions& o) { return MakeExploreLiteStrategy(o.explore_lite); }},
      {"ig-map", "expected map information gain minus alpha * path (Stachniss et al. 2005)",
       [](const ExplorerOptions& o) {
         return MakeInformationGainMapStrategy(o.ig, o.progress_timeout_s);
       }},
      {"ig", "map and trajectory information gain, with loop-closing and revisiting actions",
       [](const ExplorerOptions& o) {
         return MakeInformationGainStrategy(o.ig, o.progress_timeout_s);
       }},
  };
}

struct Registry {
  std::mutex mutex;
  std::deque<StrategyInfo> strategies;  // a deque: FindStrategy's pointers stay valid
  Registry() {
    for (auto& s : BuiltIns()) strategies.push_back(std::move(s));
  }
};

Registry& TheRegistry() {
  static Registry registry;
  return registry;
}

}  // namespace

void RegisterStrategy(StrategyInfo info) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (auto& s : r.strategies)
    if (s.name == info.name) {
      s = std::move(info);
      return;
    }
  r.strategies.push_back(std::move(info));
}

const StrategyInfo* FindStrategy(const std::string& name) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& s : r.strategies)
    if (s.name == name) return &s;
  return nullptr;
}

std::vector<std::string> StrategyNames() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& s : r.strategies) names.push_back(s.name);
  return names;
}

std::string StrategyNameList() {
  std::string out;
  for (const auto& n : StrategyNames()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string StrategyUsage() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  size_t width = 0;
  for (const auto& s : r.strategies) width = std::max(width, s.name.size());
  std::string out;
  for (const auto& s : r.strategies)
    out += "  " + s.name + std::string(width + 2 - s.name.size(), ' ') + s.summary + "\n";
  return out;
}

}  // namespace rbpf::exploration
