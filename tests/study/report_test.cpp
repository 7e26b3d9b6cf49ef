// The smoke study (studies/smoke.yaml) with the real rbpf-explore: the report is produced and
// its numbers are those of the run folders.
#include "study/report.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>

#include "csv.h"
#include "stats/statistics.h"
#include "study/runner.h"
#include "study/study_test_util.h"

namespace rbpf::study {
namespace {

namespace fs = std::filesystem;
using rbpf::testing::ParseCsv;
using stats::Spread;
using stats::SpreadOf;
using testing::ReadText;
using testing::TempDir;

TEST(SmokeStudy, ReportMatchesTheRunFolders) {
  const auto dir = TempDir("smoke");
  const Study s = LoadStudy(std::string(RBPF_SOURCE_DIR) + "/studies/smoke.yaml");
  RunnerOptions o;
  o.out_dir = (dir / "out").string();
  o.jobs = 2;
  o.explorer = RBPF_EXPLORE_BIN;
  o.version = "test";
  const RunnerStatus st = RunStudy(s, s.runs, o, nullptr, nullptr);
  ASSERT_EQ(st.failed, 0u);
  ASSERT_EQ(st.done, s.runs.size());
  const std::vector<RunRecord> runs = CollectRuns({o.out_dir});
  ASSERT_EQ(runs.size(), s.runs.size());
  const bool plotted = WriteReport(runs, (dir / "report").string());

  // runs.csv: one row per run, every summary.json field exactly as the run folder has it.
  const auto rows = ParseCsv(ReadText(dir / "report/runs.csv"));
  ASSERT_EQ(rows.size(), s.runs.size() + 1);
  const auto& header = rows[0];
  auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<size_t>(it - header.begin());
  };
  for (size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    ASSERT_EQ(row.size(), header.size());
    EXPECT_EQ(row[col("id")], s.runs[i - 1].id);
    const YAML::Node j =
        YAML::LoadFile((dir / "out/runs" / row[col("id")] / "summary.json").string());
    size_t fields = 0;
    for (const auto& kv : j) {
      const std::string key = kv.first.Scalar();
      const std::string value = kv.second.IsNull() ? "" : kv.second.Scalar();
      EXPECT_EQ(row[col(key)], value) << row[0] << " " << key;
      ++fields;
    }
    EXPECT_GT(fields, 20u);
    EXPECT_EQ(row[col("world")], s.runs[i - 1].world);
    EXPECT_EQ(row[col("label")], s.runs[i - 1].label);
    EXPECT_EQ(row[col("sets")], "mapper.particles=10");
    EXPECT_EQ(row[col("version")], "test");
  }

  // summary.md: the median and IQR of each world x strategy's coverage, recomputed here.
  const std::string md = ReadText(dir / "report/summary.md");
  for (const auto& w : s.worlds)
    for (const auto& l : s.labels) {
      std::vector<double> cov;
      for (const auto& r : runs)
        if (r.world == w && r.label == l)
          cov.push_back(YAML::LoadFile(r.dir + "/summary.json")["coverage"].as<double>());
      const Spread sp = SpreadOf(cov);
      char cell[128];
      std::snprintf(cell, sizeof cell, "| %s | %zu | ", l.c_str(), cov.size());
      char numbers[128];
      std::snprintf(numbers, sizeof numbers, " | %.3f [%.3f, %.3f] |", sp.median, sp.q1, sp.q3);
      const auto section = md.find("## " + w + "\n");
      ASSERT_NE(section, std::string::npos) << w;
      const auto row = md.find(cell, section);
      ASSERT_NE(row, std::string::npos) << w << " " << l;
      EXPECT_NE(md.substr(row, md.find('\n', row) - row).find(numbers), std::string::npos)
          << md.substr(row, md.find('\n', row) - row) << " vs " << numbers;
    }
  EXPECT_NE(md.find("| tiny | ig-map |"), std::string::npos);  // paired against frontier

  // Reproducible whatever the parallelism: one job with all mapper threads gives the same
  // entropy.csv and map.pgm byte for byte.
  RunnerOptions serial = o;
  serial.out_dir = (dir / "serial").string();
  serial.jobs = 1;
  ASSERT_EQ(RunStudy(s, s.runs, serial, nullptr, nullptr).done, s.runs.size());
  for (const auto& r : s.runs)
    for (const char* f : {"entropy.csv", "map.pgm"})
      EXPECT_EQ(ReadText(dir / "out/runs" / r.id / f), ReadText(dir / "serial/runs" / r.id / f))
          << r.id << " " << f;

  if (!plotted) GTEST_SKIP() << "gnuplot not installed: no plots to check";
  for (const std::string png : {"coverage_tiny.png", "coverage_unreachable.png", "entropy_tiny.png",
                                "entropy_unreachable.png", "distance_to_95.png"}) {
    const std::string bytes = ReadText(dir / "report" / png);
    ASSERT_GT(bytes.size(), 1000u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
  }
}

}  // namespace
}  // namespace rbpf::study
