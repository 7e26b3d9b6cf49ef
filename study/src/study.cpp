// Study files: the matrix worlds x strategies x seeds of rbpf-explore runs, checked up front.
#include "study/study.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "exploration/options.h"
#include "exploration/strategy_registry.h"
#include "mapper/error.h"
#include "mapper/yaml_config.h"
#include "sim/world.h"

namespace rbpf::study {

extern const char* const kDefaultStudyYaml;

namespace {

using mapper::InputError;
namespace fs = std::filesystem;

std::string Line(const std::string& file, const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? file + ":" + std::to_string(m.line + 1) : file;
}

std::string NumText(double v) {
  std::ostringstream s;
  s.precision(15);
  s << v;
  return s.str();
}

bool IsName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) return false;
  return true;
}

void CheckName(const std::string& file, const YAML::Node& n, const std::string& what,
               const std::string& name) {
  if (!IsName(name))
    throw InputError(Line(file, n) + ": " + what + " '" + name +
                     "' must be letters, digits, '-' or '_' (it names run folders)");
}

// Checks that a mapping item has only the allowed keys.
void CheckKeys(const std::string& file, const YAML::Node& item, const std::string& list,
               const std::set<std::string>& allowed) {
  for (const auto& kv : item) {
    const std::string key = kv.first.Scalar();
    if (!allowed.count(key)) {
      std::string names;
      for (const auto& a : allowed) names += (names.empty() ? "" : ", ") + a;
      throw InputError(Line(file, kv.first) + ": unknown key '" + list + "." + key + "' (" + names +
                       ")");
    }
  }
}

std::string Scalar(const std::string& file, const YAML::Node& n, const std::string& what) {
  if (!n.IsScalar()) throw InputError(Line(file, n) + ": " + what + " must be a scalar");
  return n.Scalar();
}

double Number(const std::string& file, const YAML::Node& n, const std::string& what) {
  const std::string s = Scalar(file, n, what);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || errno != 0 || !std::isfinite(v) || v <= 0.0)
    throw InputError(Line(file, n) + ": " + what + " must be a positive number, got '" + s + "'");
  return v;
}

std::vector<std::string> SetList(const std::string& file, const YAML::Node& n,
                                 const std::string& what) {
  if (!n.IsSequence()) throw InputError(Line(file, n) + ": " + what + " must be a list");
  std::vector<std::string> out;
  for (const auto& item : n) {
    const std::string s = Scalar(file, item, what + " item");
    if (s.find('=') == std::string::npos || s.front() == '=')
      throw InputError(Line(file, item) + ": " + what + " item '" + s + "': expected KEY=VALUE");
    out.push_back(s);
  }
  return out;
}

std::uint64_t ParseSeedText(const std::string& file, const YAML::Node& n, const std::string& s) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno != 0 || v < 0)
    throw InputError(Line(file, n) + ": seed '" + s +
                     "' must be a non-negative integer or a range A-B");
  return static_cast<std::uint64_t>(v);
}

struct WorldItem {
  std::string name, path;
  double max_distance_m, max_time_s;
  std::vector<std::string> sets;
  YAML::Node node;
};

struct StrategyItem {
  std::string label, strategy;
  std::vector<std::string> sets;
  YAML::Node node;
};

}  // namespace

std::vector<std::string> StudyRun::ExploreArgs(const std::string& out_dir) const {
  std::vector<std::string> a = {
      "--world",    world_path,           "--strategy",     strategy,
      "--seed",     std::to_string(seed), "--max-distance", NumText(max_distance_m),
      "--max-time", NumText(max_time_s)};
  for (const auto& s : sets) {
    a.push_back("--set");
    a.push_back(s);
  }
  a.push_back("--out");
  a.push_back(out_dir);
  return a;
}

Study LoadStudy(const std::string& path) {
  mapper::StrictConfig cfg(kDefaultStudyYaml, "study/config/default.yaml");
  cfg.MergeFile(path, "study file");
  Study study;
  study.path = path;
  study.name = cfg.GetString("name");
  const fs::path base = fs::path(path).parent_path();
  const fs::path worlds_dir = base / cfg.GetString("worldsDir");
  const double max_distance = cfg.GetDouble("maxDistance");
  const double max_time = cfg.GetDouble("maxTime");
  if (max_distance <= 0.0) throw InputError(cfg.Where("maxDistance") + " must be > 0");
  if (max_time <= 0.0) throw InputError(cfg.Where("maxTime") + " must be > 0");
  const std::vector<std::string> study_sets = SetList(path, cfg.GetNode("set"), "set");

  // Worlds.
  std::vector<WorldItem> worlds;
  for (const auto& n : cfg.GetNode("worlds")) {
    WorldItem w{"", "", max_distance, max_time, {}, n};
    if (n.IsScalar()) {
      w.name = n.Scalar();
    } else if (n.IsMap()) {
      CheckKeys(path, n, "worlds", {"name", "path", "maxDistance", "maxTime", "set"});
      if (!n["name"]) throw InputError(Line(path, n) + ": a worlds item needs a name");
      w.name = Scalar(path, n["name"], "worlds.name");
      if (n["path"]) w.path = (base / Scalar(path, n["path"], "worlds.path")).string();
      if (n["maxDistance"]) w.max_distance_m = Number(path, n["maxDistance"], "worlds.maxDistance");
      if (n["maxTime"]) w.max_time_s = Number(path, n["maxTime"], "worlds.maxTime");
      if (n["set"]) w.sets = SetList(path, n["set"], "worlds.set");
    } else {
      throw InputError(Line(path, n) + ": a worlds item must be a name or a mapping");
    }
    CheckName(path, n, "world", w.name);
    if (w.path.empty()) w.path = (worlds_dir / w.name / "world.yaml").string();
    if (!fs::is_regular_file(w.path))
      throw InputError(Line(path, n) + ": unknown world '" + w.name + "': no file " + w.path);
    for (const auto& o : worlds)
      if (o.name == w.name) throw InputError(Line(path, n) + ": world '" + w.name + "' twice");
    worlds.push_back(std::move(w));
    study.worlds.push_back(worlds.back().name);
  }
  if (worlds.empty()) throw InputError(path + ": key 'worlds' is empty: the study has no runs");

  // Strategies.
  std::vector<StrategyItem> strategies;
  for (const auto& n : cfg.GetNode("strategies")) {
    StrategyItem s{"", "", {}, n};
    if (n.IsScalar()) {
      s.strategy = s.label = n.Scalar();
    } else if (n.IsMap()) {
      CheckKeys(path, n, "strategies", {"label", "strategy", "set"});
      if (!n["strategy"]) throw InputError(Line(path, n) + ": a strategies item needs a strategy");
      s.strategy = Scalar(path, n["strategy"], "strategies.strategy");
      s.label = n["label"] ? Scalar(path, n["label"], "strategies.label") : s.strategy;
      if (n["set"]) s.sets = SetList(path, n["set"], "strategies.set");
    } else {
      throw InputError(Line(path, n) + ": a strategies item must be a name or a mapping");
    }
    if (!exploration::FindStrategy(s.strategy))
      throw InputError(Line(path, n) + ": unknown strategy '" + s.strategy + "' (" +
                       exploration::StrategyNameList() + ")");
    CheckName(path, n, "strategy label", s.label);
    for (const auto& o : strategies)
      if (o.label == s.label)
        throw InputError(Line(path, n) + ": strategy label '" + s.label +
                         "' twice (give variants a label)");
    strategies.push_back(std::move(s));
    study.labels.push_back(strategies.back().label);
  }
  if (strategies.empty())
    throw InputError(path + ": key 'strategies' is empty: the study has no runs");

  // Seeds.
  std::set<std::uint64_t> seen;
  for (const auto& n : cfg.GetNode("seeds")) {
    const std::string s = Scalar(path, n, "a seeds item");
    const auto dash = s.find('-', 1);
    std::uint64_t a, b;
    if (dash == std::string::npos) {
      a = b = ParseSeedText(path, n, s);
    } else {
      a = ParseSeedText(path, n, s.substr(0, dash));
      b = ParseSeedText(path, n, s.substr(dash + 1));
      if (b < a || b - a > 100000)
        throw InputError(Line(path, n) + ": seed range '" + s + "' is empty or too large");
    }
    for (std::uint64_t v = a; v <= b; ++v) {
      if (!seen.insert(v).second)
        throw InputError(Line(path, n) + ": seed " + std::to_string(v) + " twice");
      study.seeds.push_back(v);
    }
  }
  if (study.seeds.empty()) throw InputError(path + ": key 'seeds' is empty: the study has no runs");

  // Every world x strategy combination is loaded the way rbpf-explore will load it, so a bad
  // override fails now and not in run 137.
  std::set<std::string> worlds_checked;  // world file + overrides already loaded
  for (const auto& w : worlds) {
    for (const auto& s : strategies) {
      std::vector<std::string> sets = study_sets;
      sets.insert(sets.end(), w.sets.begin(), w.sets.end());
      sets.insert(sets.end(), s.sets.begin(), s.sets.end());
      // Every run passes its overrides to rbpf-explore as arguments: bounded well below the
      // kernel's limit on a command line (ARG_MAX, 2 MB here).
      size_t bytes = 0;
      for (const auto& a : sets) bytes += a.size() + 8;
      if (sets.size() > kMaxRunSets || bytes > kMaxRunSetBytes)
        throw InputError(Line(path, s.node) + ": world '" + w.name + "', strategy '" + s.label +
                         "': " + std::to_string(sets.size()) + " set items (" +
                         std::to_string(bytes) + " bytes) for one run, more than " +
                         std::to_string(kMaxRunSets) + " items or " +
                         std::to_string(kMaxRunSetBytes) + " bytes");
      const exploration::SetAssignments routed = exploration::RouteSetAssignments(sets);
      std::vector<std::string> explore = routed.explore;
      explore.push_back("strategy=" + s.strategy);
      explore.push_back("maxDistance=" + NumText(w.max_distance_m));
      explore.push_back("maxTime=" + NumText(w.max_time_s));
      try {
        exploration::LoadExplorerOptions("", explore);
        exploration::LoadExplorationMapperOptions("", routed.mapper);
        std::string key = w.path;
        for (const auto& ws : routed.world) key += "\n" + ws;
        if (worlds_checked.insert(key).second) sim::LoadWorld(w.path, routed.world);
      } catch (const InputError& e) {
        throw InputError(Line(path, s.node) + ": world '" + w.name + "', strategy '" + s.label +
                         "': " + e.what());
      }
      for (std::uint64_t seed : study.seeds) {
        StudyRun r;
        r.world = w.name;
        r.world_path = w.path;
        r.label = s.label;
        r.strategy = s.strategy;
        r.seed = seed;
        r.max_distance_m = w.max_distance_m;
        r.max_time_s = w.max_time_s;
        r.sets = sets;
        r.id = w.name + "." + s.label + ".s" + std::to_string(seed);
        study.runs.push_back(std::move(r));
      }
    }
  }
  return study;
}

std::pair<int, int> ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  const auto bad = [&] {
    return InputError("--shard " + text + ": expected K/N with 1 <= K <= N");
  };
  if (slash == std::string::npos) throw bad();
  char* end = nullptr;
  const std::string ks = text.substr(0, slash), ns = text.substr(slash + 1);
  const long k = std::strtol(ks.c_str(), &end, 10);
  if (ks.empty() || *end != '\0') throw bad();
  const long n = std::strtol(ns.c_str(), &end, 10);
  if (ns.empty() || *end != '\0' || n < 1 || k < 1 || k > n || n > 1000000) throw bad();
  return {static_cast<int>(k), static_cast<int>(n)};
}

std::vector<StudyRun> ShardOf(const std::vector<StudyRun>& runs, int k, int n) {
  std::vector<StudyRun> out;
  for (size_t i = 0; i < runs.size(); ++i)
    if (static_cast<int>(i % static_cast<size_t>(n)) == k - 1) out.push_back(runs[i]);
  return out;
}

}  // namespace rbpf::study
