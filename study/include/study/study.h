#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace rbpf::study {

// One cell of a study's matrix: one rbpf-explore run.
struct StudyRun {
  std::string id;          // "<world>.<label>.s<seed>": the run's folder name
  std::string world;       // world name (the report's row)
  std::string world_path;  // its world.yaml
  std::string label;       // strategy label (the strategy's name unless a variant names it)
  std::string strategy;    // frontier | explore-lite | ig-map | ig
  std::uint64_t seed = 0;
  double max_distance_m = 0.0, max_time_s = 0.0;
  std::vector<std::string> sets;  // rbpf-explore --set overrides: study's, world's, strategy's

  // rbpf-explore's arguments (without the program name) for a run writing into out_dir.
  std::vector<std::string> ExploreArgs(const std::string& out_dir) const;
};

// A study file, loaded and checked (study/config/default.yaml documents its keys).
struct Study {
  std::string name;
  std::string path;                 // the study file
  std::vector<std::string> worlds;  // names, in file order
  std::vector<std::string> labels;  // strategy labels, in file order
  std::vector<std::uint64_t> seeds;
  std::vector<StudyRun> runs;  // world-major, then strategy, then seed
};

// Loads a study file and checks everything a run would check, before any run starts: keys
// (unknown ones are errors), worlds (each loaded with its overrides), strategies (known names,
// each variant's overrides applied to the loop's and the mapper's options), seeds, and a
// non-empty matrix without duplicate runs. Throws mapper::InputError naming the file, line and
// key.
Study LoadStudy(const std::string& path);

// The most `set` items (study, world and strategy ones together) one run may have, and their
// bytes on rbpf-explore's command line.
inline constexpr size_t kMaxRunSets = 1000;
inline constexpr size_t kMaxRunSetBytes = 256 * 1024;

// "K/N" (1 <= K <= N) -> {K, N}; InputError otherwise.
std::pair<int, int> ParseShard(const std::string& text);
// The K-th of N disjoint slices of the runs (run i belongs to slice i mod N + 1, so slow and
// fast worlds spread over the slices); the N slices together are all runs, each once.
std::vector<StudyRun> ShardOf(const std::vector<StudyRun>& runs, int k, int n);

}  // namespace rbpf::study
