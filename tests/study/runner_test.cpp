#include "study/runner.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>
#include <tuple>

#include "mapper/error.h"
#include "study/report.h"
#include "study/study_test_util.h"

namespace rbpf::study {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::StudyFile;
using testing::TempDir;
using testing::WriteText;

// A stand-in for rbpf-explore: writes a summary.json and entropy.csv whose numbers depend on
// the strategy and seed (other strategies than frontier are worse by `seed` in each number), logs
// each start to started.txt, hangs when hang.<seed> exists and fails when fail.<seed> exists.
std::string FakeExplorer(const fs::path& dir) {
  const fs::path p = dir / "fake-explore";
  WriteText(p, R"SH(#!/bin/sh
here=$(dirname "$0")
out=; seed=; strategy=; maxd=
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --strategy) strategy=$2; shift 2 ;;
    --max-distance) maxd=$2; shift 2 ;;
    *) shift ;;
  esac
done
echo "$strategy.$seed" >> "$here/started.txt"
if [ -f "$here/hang.$seed" ]; then exec sleep 60; fi
if [ -f "$here/fail.$seed" ]; then echo "fake: failing on purpose" >&2; exit 3; fi
extra=0; [ "$strategy" = frontier ] || extra=$seed
d95=$((5 * seed + extra)); [ "$seed" = 2 ] && d95=null
termination=complete; [ -f "$here/budget.$seed" ] && termination=budget
printf '{"termination": "%s", "time_s": 9, "coverage": 0.9%d, "distance_m": %d.5, "collisions": 0, "ate_rmse_m": 0.0%d%d, "map_accuracy": 0.9%d, "joint_entropy_bits": %d, "decision_time_p95_s": 0.01, "strategy": "%s", "seed": %s, "distance_to_95_m": %s, "budget": %s}\n' \
  "$termination" "$seed" "$((10 * seed + extra))" "$seed" "$extra" "$extra" "$((1000 - seed))" "$strategy" "$seed" "$d95" "$maxd" > "$out/summary.json"
printf 'time_s,distance_m,map_entropy_bits,coverage,ate_m,trajectory_entropy_bits,joint_entropy_bits\n0,0,2000,0.1,0,-3,1997\n5,%d,1500,0.5,0,-4,1496\n9,%d,1000,0.9,0,-5,995\n' \
  "$((5 * seed))" "$((10 * seed + extra))" > "$out/entropy.csv"
)SH" + std::string(RBPF_COMMIT_OUTPUTS_BIN) +
                   R"SH( "$out" summary.json entropy.csv || exit 1
echo "fake run done"
)SH");
  fs::permissions(p, fs::perms::owner_all);
  return p.string();
}

size_t CountLines(const std::string& text, const std::string& line) {
  size_t n = 0, pos = 0;
  const std::string l = line + "\n";
  while ((pos = text.find(l, pos)) != std::string::npos) {
    if (pos == 0 || text[pos - 1] == '\n') ++n;
    pos += l.size();
  }
  return n;
}

std::vector<std::string> TmpFolders(const fs::path& runs) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(runs))
    if (e.path().filename().string().rfind(".tmp.", 0) == 0) out.push_back(e.path().string());
  return out;
}

RunnerOptions Options(const fs::path& out, const std::string& explorer, int jobs) {
  RunnerOptions o;
  o.out_dir = out.string();
  o.jobs = jobs;
  o.explorer = explorer;
  o.version = "test";
  return o;
}

// Waits (at most a minute) until the fake explorer has logged the start of `run`, and a moment
// more so that it is running.
void WaitUntilStarted(const fs::path& dir, const std::string& run) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (ReadText(dir / "started.txt").find(run) == std::string::npos &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
}

// A temporary folder with the fake explorer, and a study of tiny x frontier x seeds 1..n.
struct Bench {
  explicit Bench(const std::string& name, int seeds)
      : dir(TempDir(name)),
        explorer(FakeExplorer(dir)),
        out(dir / "out"),
        study(LoadStudy(StudyFile(dir, "worlds: [tiny]\nstrategies: [frontier]\nseeds: [1-" +
                                           std::to_string(seeds) + "]\n"))) {}
  fs::path dir;
  std::string explorer;
  fs::path out;
  Study study;
};

TEST(Runner, ResumesAfterTheRunnerIsKilledMidRun) {
  const Bench b("resume", 4);
  const auto& [dir, explorer, out, s] = std::tie(b.dir, b.explorer, b.out, b.study);
  WriteText(dir / "hang.3", "");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    RunStudy(s, s.runs, Options(out, explorer, 1), nullptr, nullptr);
    _exit(0);
  }
  // Runs are started in study order, one at a time.
  WaitUntilStarted(dir, "frontier.3");
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_TRUE(fs::is_regular_file(out / "runs/tiny.frontier.s1/run.json"));
  EXPECT_TRUE(fs::is_regular_file(out / "runs/tiny.frontier.s2/run.json"));
  EXPECT_FALSE(fs::exists(out / "runs/tiny.frontier.s3"));  // never looks finished
  EXPECT_FALSE(fs::exists(out / "runs/tiny.frontier.s4"));
  EXPECT_EQ(TmpFolders(out / "runs").size(), 1u);

  fs::remove(dir / "hang.3");
  const RunnerStatus st = RunStudy(s, s.runs, Options(out, explorer, 2), nullptr, nullptr);
  EXPECT_EQ(st.total, 4u);
  EXPECT_EQ(st.skipped, 2u);
  EXPECT_EQ(st.done, 2u);
  EXPECT_EQ(st.failed, 0u);
  EXPECT_TRUE(TmpFolders(out / "runs").empty());
  const std::string started = ReadText(dir / "started.txt");
  EXPECT_EQ(CountLines(started, "frontier.1"), 1u);
  EXPECT_EQ(CountLines(started, "frontier.2"), 1u);
  EXPECT_EQ(CountLines(started, "frontier.3"), 2u);
  EXPECT_EQ(CountLines(started, "frontier.4"), 1u);
  for (int seed = 1; seed <= 4; ++seed) {
    const fs::path run = out / ("runs/tiny.frontier.s" + std::to_string(seed));
    EXPECT_NE(ReadText(run / "log.txt").find("fake run done"), std::string::npos);
    EXPECT_NE(ReadText(run / "run.json").find("\"seed\": " + std::to_string(seed)),
              std::string::npos);
  }
}

TEST(Runner, SigtermStopsRunningRunsAndLeavesNoTemporaryFolder) {
  const Bench b("sigterm", 3);
  WriteText(b.dir / "hang.2", "");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const RunnerStatus st =
        RunStudy(b.study, b.study.runs, Options(b.out, b.explorer, 1), nullptr, nullptr);
    _exit(st.interrupted ? 7 : 0);
  }
  WaitUntilStarted(b.dir, "frontier.2");
  kill(child, SIGTERM);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 7);  // interrupted
  EXPECT_TRUE(fs::is_regular_file(b.out / "runs/tiny.frontier.s1/run.json"));
  EXPECT_FALSE(fs::exists(b.out / "runs/tiny.frontier.s2"));
  EXPECT_FALSE(fs::exists(b.out / "runs/tiny.frontier.s3"));  // never started
  EXPECT_TRUE(TmpFolders(b.out / "runs").empty());
}

TEST(Runner, FailedRunsKeepTheirLogAndAreRedone) {
  const Bench b("failed", 3);
  const auto& [dir, explorer, out, s] = std::tie(b.dir, b.explorer, b.out, b.study);
  WriteText(dir / "fail.2", "");
  std::vector<std::string> failed;
  RunnerStatus st = RunStudy(s, s.runs, Options(out, explorer, 2), nullptr,
                             [&](const StudyRun& r, const RunOutcome& o) {
                               if (!o.ok) {
                                 failed.push_back(r.id);
                                 EXPECT_EQ(o.exit_code, 3);
                                 EXPECT_EQ(o.message, "fake: failing on purpose");
                               }
                             });
  EXPECT_EQ(st.done, 2u);
  EXPECT_EQ(st.failed, 1u);
  EXPECT_EQ(failed, (std::vector<std::string>{"tiny.frontier.s2"}));
  EXPECT_FALSE(fs::exists(out / "runs/tiny.frontier.s2"));
  EXPECT_NE(ReadText(out / "failed/tiny.frontier.s2.log").find("failing on purpose"),
            std::string::npos);
  EXPECT_TRUE(TmpFolders(out / "runs").empty());
  fs::remove(dir / "fail.2");
  st = RunStudy(s, s.runs, Options(out, explorer, 2), nullptr, nullptr);
  EXPECT_EQ(st.skipped, 2u);
  EXPECT_EQ(st.done, 1u);
  EXPECT_FALSE(fs::exists(out / "failed/tiny.frontier.s2.log"));
}

TEST(Runner, BrokenRunsAreRedone) {
  // A run whose outputs are not what its manifest says (a truncated summary.json, a missing
  // output) is not finished: resume runs it again instead of reporting from it.
  const auto dir = TempDir("broken");
  const std::string explorer = FakeExplorer(dir);
  const fs::path out = dir / "out";
  const Study s =
      LoadStudy(StudyFile(dir, "worlds: [tiny]\nstrategies: [frontier]\nseeds: [1-3]\n"));
  EXPECT_EQ(RunStudy(s, s.runs, Options(out, explorer, 1), nullptr, nullptr).done, 3u);
  const fs::path s1 = out / "runs/tiny.frontier.s1", s2 = out / "runs/tiny.frontier.s2";
  const std::string summary = ReadText(s1 / "summary.json");
  WriteText(s1 / "summary.json", summary.substr(0, summary.size() / 2));
  fs::remove(s2 / "entropy.csv");
  fs::remove(dir / "started.txt");
  const RunnerStatus st = RunStudy(s, s.runs, Options(out, explorer, 1), nullptr, nullptr);
  EXPECT_EQ(st.skipped, 1u);
  EXPECT_EQ(st.done, 2u);
  const std::string started = ReadText(dir / "started.txt");
  EXPECT_EQ(CountLines(started, "frontier.1"), 1u);
  EXPECT_EQ(CountLines(started, "frontier.2"), 1u);
  EXPECT_EQ(CountLines(started, "frontier.3"), 0u);
  EXPECT_EQ(ReadText(s1 / "summary.json"), summary);
}

TEST(Runner, ASecondRunnerInTheSameFolderIsRefused) {
  const auto dir = TempDir("locked");
  const std::string explorer = FakeExplorer(dir);
  const fs::path out = dir / "out";
  const Study s = LoadStudy(StudyFile(dir, "worlds: [tiny]\nstrategies: [frontier]\nseeds: [1]\n"));
  WriteText(dir / "hang.1", "");
  std::thread first([&] { RunStudy(s, s.runs, Options(out, explorer, 1), nullptr, nullptr); });
  for (int i = 0; i < 200 && !fs::exists(dir / "started.txt"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  try {
    RunStudy(s, s.runs, Options(out, explorer, 1), nullptr, nullptr);
    ADD_FAILURE() << "a second runner was let in";
  } catch (const mapper::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another rbpf-study is running in this folder"),
              std::string::npos);
  }
  ::kill(getpid(), SIGINT);  // stops the first runner (its handler), which kills its child
  first.join();
}

TEST(Runner, ChangedParametersAreRedoneAndAMissingExplorerIsAnInputError) {
  const auto dir = TempDir("changed");
  const std::string explorer = FakeExplorer(dir);
  const fs::path out = dir / "out";
  auto study = [&](const std::string& extra) {
    return LoadStudy(
        StudyFile(dir, "worlds: [tiny]\nstrategies: [frontier]\nseeds: [1-2]\n" + extra));
  };
  auto run = [&](const Study& s) {
    fs::remove(dir / "started.txt");
    return RunStudy(s, s.runs, Options(out, explorer, 1), nullptr, nullptr);
  };
  WriteText(dir / "budget.2", "");  // seed 2 ends at its budget, seed 1 complete at 10.5 m
  const Study a = study("maxDistance: 100\n");
  EXPECT_EQ(run(a).done, 2u);
  EXPECT_EQ(run(a).skipped, 2u);
  // Other parameters: redone.
  const Study b = study("maxDistance: 100\nset: [explore.ig.alpha=3]\n");
  RunnerStatus st = run(b);
  EXPECT_EQ(st.skipped, 0u);
  EXPECT_EQ(st.done, 2u);
  // A larger budget: the run that ended on its own short of it is kept (its run.json gets the
  // new budget and the one it ran under), the run that ended at its budget is redone.
  const Study c = study("maxDistance: 200\nset: [explore.ig.alpha=3]\n");
  st = run(c);
  EXPECT_EQ(st.skipped, 1u);
  EXPECT_EQ(st.done, 1u);
  EXPECT_EQ(ReadText(dir / "started.txt"), "frontier.2\n");
  EXPECT_NE(ReadText(out / "runs/tiny.frontier.s2/summary.json").find("\"budget\": 200"),
            std::string::npos);
  const Study d = study("maxDistance: 400\nmaxTime: 50\nset: [explore.ig.alpha=3]\n");
  st = run(d);
  EXPECT_EQ(st.skipped, 1u);
  EXPECT_EQ(ReadText(dir / "started.txt"), "frontier.2\n");
  const std::string run1 = ReadText(out / "runs/tiny.frontier.s1/run.json");
  EXPECT_NE(run1.find("\"max_distance_m\": 400, \"max_time_s\": 50"), std::string::npos) << run1;
  EXPECT_NE(run1.find("\"ran_under\": {\"max_distance_m\": 100, \"max_time_s\": 3600}"),
            std::string::npos)
      << run1;
  EXPECT_EQ(ReadText(out / "runs/tiny.frontier.s1/summary.json").find("\"budget\": 400"),
            std::string::npos);  // not rerun
  // A budget the run does not fit in (seed 1 took 9 s): redone.
  const Study e = study("maxDistance: 400\nmaxTime: 9\nset: [explore.ig.alpha=3]\n");
  EXPECT_EQ(run(e).done, 2u);
  EXPECT_THROW(RunStudy(e, e.runs, Options(out, (dir / "nothing").string(), 1), nullptr, nullptr),
               mapper::InputError);
}

std::string WithoutColumn(const std::string& csv, const std::string& column) {
  // Drops one (unquoted, never containing commas) column of a CSV text.
  std::istringstream in(csv);
  std::string line, out;
  int index = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cur;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) {
        f.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    f.push_back(cur);
    if (index < 0)
      for (size_t i = 0; i < f.size(); ++i)
        if (f[i] == column) index = static_cast<int>(i);
    std::string joined;
    for (size_t i = 0; i < f.size(); ++i)
      if (static_cast<int>(i) != index) joined += (joined.empty() ? "" : ",") + f[i];
    out += joined + "\n";
  }
  return out;
}

TEST(Report, MergingTwoShardFoldersEqualsTheFullStudy) {
  const auto dir = TempDir("shards");
  const std::string explorer = FakeExplorer(dir);
  const Study s = LoadStudy(
      StudyFile(dir,
                "name: shards\nworlds: [tiny, unreachable]\nstrategies: [frontier, ig-map]\n"
                "seeds: [1-3]\n"));
  ASSERT_EQ(s.runs.size(), 12u);
  const fs::path a = dir / "a", b = dir / "b", full = dir / "full";
  EXPECT_EQ(RunStudy(s, ShardOf(s.runs, 1, 2), Options(a, explorer, 2), nullptr, nullptr).done, 6u);
  EXPECT_EQ(RunStudy(s, ShardOf(s.runs, 2, 2), Options(b, explorer, 2), nullptr, nullptr).done, 6u);
  EXPECT_EQ(RunStudy(s, s.runs, Options(full, explorer, 2), nullptr, nullptr).done, 12u);
  const std::vector<RunRecord> merged = CollectRuns({a.string(), b.string()});
  const std::vector<RunRecord> whole = CollectRuns({full.string()});
  ASSERT_EQ(merged.size(), 12u);
  for (size_t i = 0; i < merged.size(); ++i) {
    EXPECT_EQ(merged[i].id, s.runs[i].id);  // the study's order, whichever shard ran it
    EXPECT_EQ(whole[i].id, s.runs[i].id);
    EXPECT_EQ(merged[i].summary, whole[i].summary);
  }
  WriteReport(merged, (dir / "report_merged").string());
  WriteReport(whole, (dir / "report_whole").string());
  EXPECT_EQ(WithoutColumn(ReadText(dir / "report_merged/runs.csv"), "run_wall_s"),
            WithoutColumn(ReadText(dir / "report_whole/runs.csv"), "run_wall_s"));
  // summary.md agrees except for the line with the summed wall time.
  auto without_wall = [](std::string md) {
    const auto p = md.find("- runs: ");
    return md.erase(p, md.find('\n', p) - p);
  };
  EXPECT_EQ(without_wall(ReadText(dir / "report_merged/summary.md")),
            without_wall(ReadText(dir / "report_whole/summary.md")));
  // A folder of shard folders (what `submit` and scripts/study-parallel.sh write) stands for
  // its shards; a shard with nothing finished yet is no error.
  const fs::path sharded = dir / "sharded";
  fs::create_directories(sharded / "shard3");
  fs::copy(a, sharded / "shard1", fs::copy_options::recursive);
  fs::copy(b, sharded / "shard2", fs::copy_options::recursive);
  const std::vector<RunRecord> from_shards = CollectRuns({sharded.string()});
  ASSERT_EQ(from_shards.size(), 12u);
  for (size_t i = 0; i < from_shards.size(); ++i) {
    EXPECT_EQ(from_shards[i].id, s.runs[i].id);
    EXPECT_EQ(from_shards[i].summary, whole[i].summary);
  }
  EXPECT_THROW(CollectRuns({a.string(), a.string()}), mapper::InputError);
  EXPECT_THROW(CollectRuns({(dir / "nothing").string()}), mapper::InputError);
  fs::create_directories(dir / "empty_shards" / "shard1");
  EXPECT_THROW(CollectRuns({(dir / "empty_shards").string()}), mapper::InputError);
}

TEST(Report, NoRunReaching95PercentIsAnEmptyPlotNotAnError) {
  const auto dir = TempDir("never95");
  const std::string explorer = FakeExplorer(dir);
  // The fake explorer's seed 2 never reaches 95 % coverage (distance_to_95_m null).
  const Study s = LoadStudy(StudyFile(
      dir, "name: never95\nworlds: [tiny]\nstrategies: [frontier, ig-map]\nseeds: [2]\n"));
  ASSERT_EQ(RunStudy(s, s.runs, Options(dir / "out", explorer, 2), nullptr, nullptr).done, 2u);
  const fs::path report = dir / "report";
  bool plotted = false;
  EXPECT_NO_THROW(plotted = WriteReport(CollectRuns({(dir / "out").string()}), report.string()));
  EXPECT_NE(ReadText(report / "data/distance_to_95.dat").find("tiny ? ? ? ? ? ?"),
            std::string::npos);
  if (plotted) {
    EXPECT_TRUE(fs::is_regular_file(report / "distance_to_95.png"));
  }
}

TEST(Report, SummaryTablesFromKnownRuns) {
  const auto dir = TempDir("tables");
  const std::string explorer = FakeExplorer(dir);
  const Study s = LoadStudy(
      StudyFile(dir, "name: tables\nworlds: [tiny]\nstrategies: [frontier, ig]\nseeds: [1-3]\n"));
  RunStudy(s, s.runs, Options(dir / "out", explorer, 2), nullptr, nullptr);
  WriteReport(CollectRuns({(dir / "out").string()}), (dir / "report").string());
  const std::string md = ReadText(dir / "report/summary.md");
  // frontier: coverage 0.91, 0.92, 0.93 -> median 0.920 [0.915, 0.925]; distance to 95 %:
  // 5, never, 15 -> median 15, q1 10, q3 inf, reached 2/3; distance 10.5, 20.5, 30.5.
  EXPECT_NE(md.find("| frontier | 3 | complete 3 | 0.920 [0.915, 0.925] |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| 15 [10, ∞] (2/3) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 20 [16, 26] | 0.020 [0.015, 0.025] |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0 | 0/3 |\n"), std::string::npos) << md;  // none reached 0.99 coverage
  // ig vs frontier: equal coverage (zero differences: no test); distance to 95 % +1 and +3 m on
  // the two seeds both reached it (exact p = 2/4); ATE +0.001, +0.002, +0.003 (exact p = 2/8).
  EXPECT_NE(
      md.find("| tiny | ig | 0.000 (p –, n 3) | +2.0 (p 0.500, n 2) | +0.002 (p 0.250, n 3) |"),
      std::string::npos)
      << md;
}

}  // namespace
}  // namespace rbpf::study
