// rbpf-study report: runs.csv, summary.md (medians, IQRs, paired Wilcoxon tests) and gnuplot
// plots from finished run folders.
#include "study/report.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "mapper/error.h"
#include "mapper/gnuplot.h"
#include "mapper/json.h"
#include "mapper/map_io.h"
#include "stats/statistics.h"
#include "study/cluster.h"

namespace rbpf::study {

extern const char* const kCurvesPlotGp;        // generated from plots/curves.gp
extern const char* const kDistanceTo95PlotGp;  // generated from plots/distance_to_95.gp

namespace {

using mapper::InputError;
using stats::Quantile;
using stats::Spread;
using stats::SpreadOf;
using stats::WilcoxonResult;
using stats::WilcoxonSignedRank;
namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ParseNumber(const std::string& s) {
  if (s.empty()) return kNaN;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return *end == '\0' ? v : kNaN;
}

std::string Field(const mapper::Json& n, const fs::path& file, const std::string& key) {
  if (!n.contains(key) || !(n[key].is_string() || n[key].is_number() || n[key].is_boolean()))
    throw InputError(file.string() + ": missing field '" + key + "'");
  return mapper::ScalarText(n[key]);
}

RunRecord ReadRun(const fs::path& dir) {
  const fs::path run_json = dir / "run.json", summary_json = dir / "summary.json";
  const mapper::Json r = mapper::ReadJsonFile(run_json.string());
  RunRecord rec;
  rec.dir = dir.string();
  rec.id = Field(r, run_json, "id");
  rec.study = Field(r, run_json, "study");
  rec.world = Field(r, run_json, "world");
  rec.label = Field(r, run_json, "label");
  rec.strategy = Field(r, run_json, "strategy");
  rec.machine = Field(r, run_json, "machine");
  rec.version = Field(r, run_json, "version");
  rec.seed = std::strtoull(Field(r, run_json, "seed").c_str(), nullptr, 10);
  rec.max_distance_m = ParseNumber(Field(r, run_json, "max_distance_m"));
  rec.max_time_s = ParseNumber(Field(r, run_json, "max_time_s"));
  rec.run_wall_s = ParseNumber(Field(r, run_json, "wall_s"));
  if (r.contains("sets") && r["sets"].is_array())
    for (const auto& s : r["sets"])
      rec.sets += (rec.sets.empty() ? "" : " ") + mapper::ScalarText(s);
  const mapper::Json s = mapper::ReadJsonFile(summary_json.string());
  for (const auto& [key, value] : s.items())
    rec.summary.emplace_back(key, mapper::ScalarText(value));
  return rec;
}

std::vector<std::string> Split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(item);
  return out;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string Fmt(double v, int digits) {
  if (std::isnan(v)) return "–";
  if (std::isinf(v)) return "∞";
  if (std::fabs(v) < 0.5 * std::pow(10.0, -digits)) v = 0.0;  // no "-0.000"
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string Pval(double p) {
  if (std::isnan(p)) return "–";
  char b[32];
  std::snprintf(b, sizeof b, p < 0.001 ? "%.1e" : "%.3f", p);
  return b;
}

// "median [q1, q3]".
std::string MedIqr(const std::vector<double>& v, int digits, double scale = 1.0) {
  const Spread s = SpreadOf(v);
  if (s.n == 0) return "–";
  return Fmt(s.median * scale, digits) + " [" + Fmt(s.q1 * scale, digits) + ", " +
         Fmt(s.q3 * scale, digits) + "]";
}

// A milestone distance: +inf when the run never reached it.
double Milestone(const RunRecord& r, const std::string& key) {
  const double v = r.Number(key);
  return std::isnan(v) ? kInf : v;
}

// One run's entropy.csv as step functions of the distance driven.
struct Curve {
  std::vector<double> distance, coverage, joint, map, trajectory;
  // The last row at or before distance x (the first row before the first; the last after).
  size_t At(double x) const {
    const auto it = std::upper_bound(distance.begin(), distance.end(), x);
    return it == distance.begin() ? 0 : static_cast<size_t>(it - distance.begin()) - 1;
  }
};

Curve ReadCurve(const RunRecord& r) {
  const fs::path file = fs::path(r.dir) / "entropy.csv";
  std::ifstream in(file);
  Curve c;
  std::string line;
  if (!in || !std::getline(in, line)) return c;
  const std::vector<std::string> header = Split(line, ',');
  auto col = [&](const std::string& name) -> int {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int cd = col("distance_m"), cc = col("coverage"), cj = col("joint_entropy_bits"),
            cm = col("map_entropy_bits"), ct = col("trajectory_entropy_bits");
  if (cd < 0 || cc < 0 || cm < 0)
    throw InputError(file.string() + ":1: needs columns distance_m, coverage, map_entropy_bits");
  auto get = [](const std::vector<std::string>& f, int i) {
    return i >= 0 && static_cast<size_t>(i) < f.size() ? ParseNumber(f[static_cast<size_t>(i)])
                                                       : kNaN;
  };
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto f = Split(line, ',');
    const double d = get(f, cd);
    if (std::isnan(d) || (!c.distance.empty() && d < c.distance.back())) continue;
    c.distance.push_back(d);
    c.coverage.push_back(get(f, cc));
    c.map.push_back(get(f, cm));
    c.joint.push_back(get(f, cj));
    c.trajectory.push_back(get(f, ct));
  }
  return c;
}

using mapper::GnuplotString;

// Runs a gnuplot script that writes `png_tmp`, then renames it to `png`; gnuplot's messages are
// shown, and a failure is an error.
void Gnuplot(const std::string& script, const std::string& png_tmp, const std::string& png) {
  const std::string why = mapper::RunGnuplot(script, png_tmp, png, /*show_messages=*/true);
  if (!why.empty()) throw std::runtime_error(why);
}

const char* const kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                               "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string Color(size_t i) { return kColors[i % (sizeof kColors / sizeof kColors[0])]; }

struct Group {
  std::string world;
  std::vector<std::string> labels;                                // in study order
  std::map<std::string, std::vector<const RunRecord*>> by_label;  // label -> runs
};

std::vector<Group> GroupRuns(const std::vector<RunRecord>& runs) {
  std::vector<Group> groups;
  for (const auto& r : runs) {
    auto g = std::find_if(groups.begin(), groups.end(),
                          [&](const Group& x) { return x.world == r.world; });
    if (g == groups.end()) {
      groups.push_back({r.world, {}, {}});
      g = groups.end() - 1;
    }
    if (!g->by_label.count(r.label)) g->labels.push_back(r.label);
    g->by_label[r.label].push_back(&r);
  }
  return groups;
}

std::vector<double> Values(const std::vector<const RunRecord*>& runs,
                           double (*get)(const RunRecord&, const std::string&),
                           const std::string& key) {
  std::vector<double> v;
  for (const RunRecord* r : runs) v.push_back(get(*r, key));
  return v;
}

double Plain(const RunRecord& r, const std::string& key) { return r.Number(key); }

std::string Reached(const std::vector<const RunRecord*>& runs, const std::string& key) {
  size_t k = 0;
  for (const RunRecord* r : runs) k += std::isfinite(Milestone(*r, key)) ? 1 : 0;
  const std::vector<double> v = Values(runs, Milestone, key);
  const Spread s = SpreadOf(v);
  return (std::isinf(s.median) ? std::string("not reached") : MedIqr(v, 0)) + " (" +
         std::to_string(k) + "/" + std::to_string(runs.size()) + ")";
}

// Median paired difference (a - b over the seeds both have) and its Wilcoxon p-value.
std::string Paired(const std::vector<const RunRecord*>& a, const std::vector<const RunRecord*>& b,
                   double (*get)(const RunRecord&, const std::string&), const std::string& key,
                   int digits, double scale = 1.0) {
  std::map<std::uint64_t, double> bv;
  for (const RunRecord* r : b) bv[r->seed] = get(*r, key);
  std::vector<double> d;
  for (const RunRecord* r : a) {
    const auto it = bv.find(r->seed);
    if (it == bv.end()) continue;
    const double x = get(*r, key), y = it->second;
    if (std::isfinite(x) && std::isfinite(y)) d.push_back((x - y) * scale);
  }
  if (d.empty()) return "– (0)";
  const WilcoxonResult w = WilcoxonSignedRank(d);
  const std::string median = Fmt(Quantile(d, 0.5), digits);
  const bool positive = median.find_first_of("123456789") != std::string::npos && median[0] != '-';
  return (positive ? "+" : "") + median + " (p " + Pval(w.p) + ", n " + std::to_string(d.size()) +
         ")";
}

// Counts over one world x strategy's runs.
struct Tally {
  std::map<std::string, int> terminations;
  size_t explored = 0;  // complete with coverage >= 0.99
  size_t reached_95 = 0;
  double collisions = 0.0;
};

Tally TallyOf(const std::vector<const RunRecord*>& runs) {
  Tally t;
  for (const RunRecord* r : runs) {
    ++t.terminations[r->Text("termination")];
    t.explored += r->Text("termination") == "complete" && r->Number("coverage") >= 0.99;
    t.reached_95 += std::isfinite(Milestone(*r, "distance_to_95_m"));
    const double c = r->Number("collisions");
    if (std::isfinite(c)) t.collisions += c;
  }
  return t;
}

std::string SummaryMd(const std::vector<RunRecord>& runs, const std::vector<Group>& groups) {
  std::set<std::string> studies, machines, versions;
  double wall = 0.0;
  for (const auto& r : runs) {
    studies.insert(r.study);
    machines.insert(r.machine);
    versions.insert(r.version);
    if (std::isfinite(r.run_wall_s)) wall += r.run_wall_s;
  }
  auto join = [](const std::set<std::string>& s) {
    std::string out;
    for (const auto& x : s) out += (out.empty() ? "" : "; ") + x;
    return out;
  };
  std::ostringstream md;
  md << "# Study report\n\n"
     << "- studies: " << join(studies) << "\n"
     << "- runs: " << runs.size() << " (sum of their wall times " << Fmt(wall / 60.0, 1)
     << " min)\n"
     << "- machines: " << join(machines) << "\n"
     << "- versions: " << join(versions) << "\n\n"
     << "Cells are median [first quartile, third quartile] over the seeds (quantile definition 7). "
        "Distances to a coverage level count a run that never reached it as infinitely far; "
        "\"(k/n)\": k of the n runs reached it. ATE and map accuracy as in `summary.json`; "
        "joint entropy at the end of the run in kbit.\n";
  // Overview: one row per world x strategy, medians only.
  md << "\n## Overview\n\n"
     << "| world | strategy | runs | complete, coverage ≥ 0.99 | coverage | to 95 % [m] | ATE [m] "
        "| map accuracy | collisions |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& g : groups)
    for (const auto& label : g.labels) {
      const auto& rs = g.by_label.at(label);
      const Tally t = TallyOf(rs);
      const double to95 = Quantile(Values(rs, Milestone, "distance_to_95_m"), 0.5);
      md << "| " << g.world << " | " << label << " | " << rs.size() << " | " << t.explored << "/"
         << rs.size() << " | " << Fmt(Quantile(Values(rs, Plain, "coverage"), 0.5), 3) << " | "
         << (std::isinf(to95) ? std::string("not reached") : Fmt(to95, 0)) << " (" << t.reached_95
         << "/" << rs.size() << ") | " << Fmt(Quantile(Values(rs, Plain, "ate_rmse_m"), 0.5), 3)
         << " | " << Fmt(Quantile(Values(rs, Plain, "map_accuracy"), 0.5), 3) << " | "
         << Fmt(t.collisions, 0) << " |\n";
    }
  for (const auto& g : groups) {
    md << "\n## " << g.world << "\n\n"
       << "| strategy | runs | terminations | coverage | to 90 % [m] | to 95 % [m] | to 99 % [m] | "
          "distance [m] | ATE [m] | map accuracy | joint entropy [kbit] | decision p95 [ms] | "
          "collisions | complete, coverage ≥ 0.99 |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& label : g.labels) {
      const auto& rs = g.by_label.at(label);
      const Tally tally = TallyOf(rs);
      std::string terms;
      for (const auto& [t, n] : tally.terminations)
        terms += (terms.empty() ? "" : ", ") + (t.empty() ? "?" : t) + " " + std::to_string(n);
      md << "| " << label << " | " << rs.size() << " | " << terms << " | "
         << MedIqr(Values(rs, Plain, "coverage"), 3) << " | " << Reached(rs, "distance_to_90_m")
         << " | " << Reached(rs, "distance_to_95_m") << " | " << Reached(rs, "distance_to_99_m")
         << " | " << MedIqr(Values(rs, Plain, "distance_m"), 0) << " | "
         << MedIqr(Values(rs, Plain, "ate_rmse_m"), 3) << " | "
         << MedIqr(Values(rs, Plain, "map_accuracy"), 3) << " | "
         << MedIqr(Values(rs, Plain, "joint_entropy_bits"), 1, 1e-3) << " | "
         << MedIqr(Values(rs, Plain, "decision_time_p95_s"), 0, 1e3) << " | "
         << Fmt(tally.collisions, 0) << " | " << tally.explored << "/" << rs.size() << " |\n";
    }
  }
  // The filter's stated pose uncertainty against its real error (summary.json's NEES keys; runs
  // written before they existed count as missing).
  md << "\n## Pose consistency\n\n"
        "Per run, the NEES of the filter's pose estimate against the truth at every mapper update "
        "(3 DOF; a consistent filter gives a median near 2.37, a mean of 3, and the truth inside "
        "its 95 % region in 95 % of the updates); the estimate is the particle cloud plus the "
        "mapper's drift covariance, and the last two columns score the cloud alone. Cells are "
        "median [IQR] over the runs.\n\n"
     << "| world | strategy | runs | NEES median | NEES p95 | truth in 95 % | NEES x-y median | "
        "truth in 95 % (x-y) | cloud alone: NEES median | truth in 95 % |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& g : groups)
    for (const auto& label : g.labels) {
      const auto& rs = g.by_label.at(label);
      md << "| " << g.world << " | " << label << " | " << rs.size() << " | "
         << MedIqr(Values(rs, Plain, "nees_median"), 1) << " | "
         << MedIqr(Values(rs, Plain, "nees_p95"), 1) << " | "
         << MedIqr(Values(rs, Plain, "truth_in_95"), 3) << " | "
         << MedIqr(Values(rs, Plain, "nees_xy_median"), 1) << " | "
         << MedIqr(Values(rs, Plain, "truth_in_95_xy"), 3) << " | "
         << MedIqr(Values(rs, Plain, "cloud_nees_median"), 1) << " | "
         << MedIqr(Values(rs, Plain, "cloud_truth_in_95"), 3) << " |\n";
    }
  md << "\n## Paired comparisons against frontier\n\n"
        "Median of the per-seed differences (strategy − frontier) over the seeds both ran, the "
        "two-sided Wilcoxon signed-rank p-value (exact without ties and for n ≤ 50, else the "
        "normal approximation; zero differences dropped) and the number of pairs. Distance to "
        "95 %: pairs where both reached it.\n\n";
  bool any = false;
  std::ostringstream rows;
  for (const auto& g : groups) {
    if (!g.by_label.count("frontier")) continue;
    const auto& base = g.by_label.at("frontier");
    for (const auto& label : g.labels) {
      if (label == "frontier") continue;
      const auto& rs = g.by_label.at(label);
      any = true;
      rows << "| " << g.world << " | " << label << " | " << Paired(rs, base, Plain, "coverage", 3)
           << " | " << Paired(rs, base, Milestone, "distance_to_95_m", 1) << " | "
           << Paired(rs, base, Plain, "ate_rmse_m", 3) << " | "
           << Paired(rs, base, Plain, "map_accuracy", 3) << " | "
           << Paired(rs, base, Plain, "joint_entropy_bits", 2, 1e-3) << " |\n";
    }
  }
  if (any)
    md << "| world | strategy | Δ coverage | Δ to 95 % [m] | Δ ATE [m] | Δ map accuracy | "
          "Δ joint entropy [kbit] |\n|---|---|---|---|---|---|---|\n"
       << rows.str();
  else
    md << "(no world has `frontier` runs and another strategy's)\n";
  md << "\nPlots: `coverage_<world>.png`, `entropy_<world>.png` (median line, IQR band per "
        "strategy, against the distance driven) and `distance_to_95.png`.\n";
  return md.str();
}

// Curves on a common distance grid: median, q1, q3 across a label's runs at each grid point
// (a run that has ended keeps its last value).
void WriteCurves(const Group& g, const std::string& data_file, double* x_max) {
  std::map<std::string, std::vector<Curve>> curves;
  *x_max = 0.0;
  for (const auto& label : g.labels)
    for (const RunRecord* r : g.by_label.at(label)) {
      curves[label].push_back(ReadCurve(*r));
      if (!curves[label].back().distance.empty())
        *x_max = std::max(*x_max, curves[label].back().distance.back());
    }
  const int points = 200;
  std::ostringstream out;
  out << "# distance_m";
  for (const auto& label : g.labels)
    for (const char* m : {"coverage", "joint_kbit", "map_kbit", "trajectory_bits"})
      out << " " << label << "." << m << ".median q1 q3";
  out << "\n";
  for (int i = 0; i <= points; ++i) {
    const double x = *x_max * i / points;
    out << x;
    for (const auto& label : g.labels) {
      std::vector<double> v[4];
      for (const Curve& c : curves[label]) {
        if (c.distance.empty()) continue;
        const size_t k = c.At(x);
        v[0].push_back(c.coverage[k]);
        v[1].push_back(c.joint[k] * 1e-3);
        v[2].push_back(c.map[k] * 1e-3);
        v[3].push_back(c.trajectory[k]);
      }
      for (const auto& vals : v) {
        const Spread s = SpreadOf(vals);
        auto w = [&](double y) { out << " " << (std::isfinite(y) ? std::to_string(y) : "?"); };
        w(s.median);
        w(s.q1);
        w(s.q3);
      }
    }
    out << "\n";
  }
  mapper::WriteFileAtomic(data_file, out.str());
}

// The variables plots/*.gp expect of the labels: their count, names and colours.
std::string LabelVars(const std::vector<std::string>& labels) {
  std::string names, colors;
  for (size_t i = 0; i < labels.size(); ++i) {
    names += (i ? " " : "") + labels[i];
    colors += (i ? " " : "") + Color(i);
  }
  return "n = " + std::to_string(labels.size()) + "\nlabels = " + GnuplotString(names) +
         "\ncolors = " + GnuplotString(colors) + "\n";
}

void PlotWorld(const Group& g, const fs::path& out) {
  const std::string data = (out / "data" / (g.world + ".curves.dat")).string();
  double x_max = 0.0;
  WriteCurves(g, data, &x_max);
  for (const std::string kind : {"coverage", "entropy"}) {
    const std::string png = (out / (kind + "_" + g.world + ".png")).string();
    const std::string tmp = png + ".tmp";
    Gnuplot("out = " + GnuplotString(tmp) + "\ndata = " + GnuplotString(data) + "\nworld = " +
                GnuplotString(g.world) + "\nxmax = " + std::to_string(std::max(x_max, 1.0)) +
                "\nplot_kind = '" + kind + "'\n" + LabelVars(g.labels) + kCurvesPlotGp,
            tmp, png);
  }
}

void PlotDistanceTo95(const std::vector<Group>& groups, const std::vector<std::string>& labels,
                      const fs::path& out) {
  const std::string data = (out / "data" / "distance_to_95.dat").string();
  std::ostringstream d;
  d << "# world";
  for (const auto& l : labels) d << " " << l << ".median q1 q3";
  d << "\n";
  bool any = false;
  for (const auto& g : groups) {
    d << g.world;
    for (const auto& l : labels) {
      const auto it = g.by_label.find(l);
      if (it == g.by_label.end()) {
        d << " ? ? ?";
        continue;
      }
      // Never reached counts as infinitely far; a bar shows a finite median, its error bar is
      // capped at the budget.
      const Spread s = SpreadOf(Values(it->second, Milestone, "distance_to_95_m"));
      const double cap = it->second.front()->max_distance_m;
      if (!std::isfinite(s.median)) {
        d << " ? ? ?";
        continue;
      }
      d << " " << s.median << " " << s.q1 << " " << (std::isfinite(s.q3) ? s.q3 : cap);
      any = true;
    }
    d << "\n";
  }
  mapper::WriteFileAtomic(data, d.str());
  const std::string png = (out / "distance_to_95.png").string();
  const std::string tmp = png + ".tmp";
  Gnuplot("out = " + GnuplotString(tmp) + "\ndata = " + GnuplotString(data) + "\n" +
              LabelVars(labels) + (any ? "" : "empty = 1\n") + kDistanceTo95PlotGp,
          tmp, png);
}

}  // namespace

double RunRecord::Number(const std::string& key) const { return ParseNumber(Text(key)); }

std::string RunRecord::Text(const std::string& key) const {
  for (const auto& [k, v] : summary)
    if (k == key) return v;
  return "";
}

std::vector<RunRecord> CollectRuns(const std::vector<std::string>& given) {
  // A sharded study folder (a submit folder, GNU parallel's) stands for its shard folders.
  std::vector<std::string> dirs;
  std::set<std::string> shard_dirs;
  for (const auto& d : given) {
    if (!fs::is_directory(d)) throw InputError(d + ": no such folder");
    const std::vector<std::string> shards = ShardFolders(d);
    if (!fs::exists(fs::path(d) / "run.json") && !fs::is_directory(fs::path(d) / "runs") &&
        !shards.empty()) {
      dirs.insert(dirs.end(), shards.begin(), shards.end());
      shard_dirs.insert(shards.begin(), shards.end());
    } else {
      dirs.push_back(d);
    }
  }
  std::vector<RunRecord> runs;
  std::map<std::string, std::string> where;
  for (const auto& d : dirs) {
    const fs::path dir(d);
    std::vector<fs::path> candidates;
    if (fs::is_regular_file(dir / "run.json")) {
      candidates.push_back(dir);
    } else {
      const fs::path runs_dir = fs::is_directory(dir / "runs") ? dir / "runs" : dir;
      for (const auto& e : fs::directory_iterator(runs_dir))
        if (e.is_directory() && e.path().filename().string().rfind(".tmp.", 0) != 0 &&
            fs::is_regular_file(e.path() / "run.json"))
          candidates.push_back(e.path());
    }
    std::sort(candidates.begin(), candidates.end());
    if (candidates.empty()) {
      if (shard_dirs.count(d)) continue;  // a shard with nothing finished yet
      throw InputError(d + ": no finished runs (no runs/<id>/run.json)");
    }
    for (const auto& c : candidates) {
      RunRecord r = ReadRun(c);
      const auto [it, fresh] = where.emplace(r.id, c.string());
      if (!fresh)
        throw InputError("run '" + r.id + "' found twice: " + it->second + " and " + c.string());
      runs.push_back(std::move(r));
    }
  }
  if (runs.empty()) throw InputError(given.front() + ": no finished runs in its shard folders");
  // Worlds and labels in the order the studies list them (each folder's copy of its study file,
  // the first folder first), then any others by name; seeds ascending.
  std::map<std::string, size_t> world_rank, label_rank;
  for (const auto& d : dirs) {
    try {
      const YAML::Node study = YAML::LoadFile((fs::path(d) / "study.yaml").string());
      for (const auto& w : study["worlds"])
        world_rank.emplace(w.IsMap() ? w["name"].Scalar() : w.Scalar(), world_rank.size());
      for (const auto& l : study["strategies"])
        label_rank.emplace(
            l.IsMap() ? (l["label"] ? l["label"] : l["strategy"]).Scalar() : l.Scalar(),
            label_rank.size());
    } catch (const std::exception&) {
      // no study file beside the runs (a runs/ folder given directly): order by name
    }
  }
  auto rank = [](const std::map<std::string, size_t>& ranks, const std::string& name) {
    const auto it = ranks.find(name);
    return it == ranks.end() ? ranks.size() : it->second;
  };
  std::stable_sort(runs.begin(), runs.end(), [&](const RunRecord& a, const RunRecord& b) {
    return std::make_tuple(rank(world_rank, a.world), a.world, rank(label_rank, a.label), a.label,
                           a.seed) < std::make_tuple(rank(world_rank, b.world), b.world,
                                                     rank(label_rank, b.label), b.label, b.seed);
  });
  return runs;
}

bool WriteReport(const std::vector<RunRecord>& runs, const std::string& out_dir) {
  const fs::path out(out_dir);
  std::error_code ec;
  fs::create_directories(out / "data", ec);
  if (!fs::is_directory(out / "data")) throw InputError(out_dir + ": cannot create the folder");

  // runs.csv: the union of the summary fields, in the order first seen.
  std::vector<std::string> keys;
  const std::set<std::string> own = {"strategy", "seed"};
  for (const auto& r : runs)
    for (const auto& kv : r.summary)
      if (!own.count(kv.first) && std::find(keys.begin(), keys.end(), kv.first) == keys.end())
        keys.push_back(kv.first);
  std::ostringstream csv;
  csv << "id,study,world,label,strategy,seed,max_distance_m,max_time_s,sets";
  for (const auto& k : keys) csv << "," << k;
  csv << ",run_wall_s,machine,version\n";
  char num[64];
  auto n = [&](double v) {
    std::snprintf(num, sizeof num, "%.15g", v);
    return std::string(num);
  };
  for (const auto& r : runs) {
    csv << CsvField(r.id) << "," << CsvField(r.study) << "," << r.world << "," << r.label << ","
        << r.strategy << "," << r.seed << "," << n(r.max_distance_m) << "," << n(r.max_time_s)
        << "," << CsvField(r.sets);
    for (const auto& k : keys) csv << "," << CsvField(r.Text(k));
    csv << "," << n(r.run_wall_s) << "," << CsvField(r.machine) << "," << CsvField(r.version)
        << "\n";
  }
  mapper::WriteFileAtomic((out / "runs.csv").string(), csv.str());

  const std::vector<Group> groups = GroupRuns(runs);
  mapper::WriteFileAtomic((out / "summary.md").string(), SummaryMd(runs, groups));
  if (!mapper::HaveGnuplot()) return false;
  std::vector<std::string> labels;
  for (const auto& r : runs)
    if (std::find(labels.begin(), labels.end(), r.label) == labels.end()) labels.push_back(r.label);
  for (const auto& g : groups) PlotWorld(g, out);
  PlotDistanceTo95(groups, labels, out);
  return true;
}

}  // namespace rbpf::study
