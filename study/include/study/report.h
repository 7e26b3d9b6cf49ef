#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace rbpf::study {

// One finished run as the report reads it: run.json (study parameters) + summary.json.
struct RunRecord {
  std::string id, study, world, label, strategy, sets, machine, version;
  std::uint64_t seed = 0;
  double max_distance_m = 0.0, max_time_s = 0.0, run_wall_s = 0.0;
  // summary.json's fields in file order, as written (numbers exactly as in the file; "" for
  // null).
  std::vector<std::pair<std::string, std::string>> summary;
  std::string dir;  // the run folder

  // A summary field as a number: NaN when absent, null or not a number.
  double Number(const std::string& key) const;
  // A summary field's text ("" when absent or null).
  std::string Text(const std::string& key) const;
};

// The finished runs in the given folders: a study's output folder (its runs/ subfolder), a
// runs/ folder itself, or one run folder. Temporary folders of unfinished runs are not runs.
// Sorted by world, label and seed in the order the studies list them. Throws mapper::InputError
// when a folder does not exist, holds no finished run, a run file is malformed, or the same run
// id appears twice (shards are disjoint).
std::vector<RunRecord> CollectRuns(const std::vector<std::string>& dirs);

// Writes into out_dir: runs.csv (one row per run: study parameters, every summary.json field,
// the runner's wall time, machine, version), summary.md (per world x strategy medians and IQRs,
// termination counts, and paired comparisons against `frontier` with Wilcoxon signed-rank
// p-values), and with gnuplot: coverage_<world>.png, entropy_<world>.png (joint, map and
// trajectory entropy against distance, median line and IQR band per strategy) and
// distance_to_95.png; their data under out_dir/data/. Returns false when gnuplot is not
// installed (no PNGs), true otherwise.
bool WriteReport(const std::vector<RunRecord>& runs, const std::string& out_dir);

}  // namespace rbpf::study
