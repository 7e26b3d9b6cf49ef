// rbpf-study: many rbpf-explore runs (worlds x strategies x seeds), resumable and shardable,
// and the report that merges them.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli.h"
#include "mapper/error.h"
#include "mapper/json.h"
#include "study/report.h"
#include "study/runner.h"
#include "study/study.h"

namespace {

using namespace rbpf;

// The command line of the three commands.
struct Command {
  std::string study_file, out, jobs, shard, explorer;
  std::vector<std::string> dirs;
};

std::string SelfDir() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

int PositiveInt(const std::string& flag, const std::string& s) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || v < 1 || v > 1024)
    throw mapper::InputError(flag + " " + s + ": must be an integer from 1 to 1024");
  return static_cast<int>(v);
}

std::vector<study::StudyRun> Selected(const study::Study& s, const Command& c) {
  if (c.shard.empty()) return s.runs;
  const auto [k, n] = study::ParseShard(c.shard);
  return study::ShardOf(s.runs, k, n);
}

std::string Clock(double s) {
  if (s < 0) return "?";
  char b[32];
  const long t = std::lround(s);
  std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return b;
}

int Run(const Command& c) {
  const study::Study s = study::LoadStudy(c.study_file);
  const std::vector<study::StudyRun> runs = Selected(s, c);
  study::RunnerOptions o;
  o.out_dir = c.out;
  o.jobs = !c.jobs.empty() ? PositiveInt("--jobs", c.jobs)
                           : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  o.explorer = c.explorer.empty() ? SelfDir() + "/rbpf-explore" : c.explorer;
  o.version = apps::Version();
  std::printf("%s: %zu runs (%zu worlds x %zu strategies x %zu seeds%s), %d at a time\n",
              s.name.c_str(), runs.size(), s.worlds.size(), s.labels.size(), s.seeds.size(),
              c.shard.empty() ? "" : (", shard " + c.shard).c_str(), o.jobs);
  std::fflush(stdout);
  apps::Progress progress("rbpf-study");
  size_t finished = 0, skipped = 0, failed = 0;
  double eta_s = -1.0;
  const study::RunnerStatus st = study::RunStudy(
      s, runs, o,
      [&](const study::RunnerStatus& x) {
        skipped = x.skipped;
        failed = x.failed;
        eta_s = x.eta_s;
        const size_t settled = x.skipped + x.done + x.failed;
        char b[160];
        std::snprintf(b, sizeof b, "%zu/%zu done, %zu running, %zu failed, %s elapsed", settled,
                      x.total, x.running, x.failed, Clock(x.elapsed_s).c_str());
        progress.Update(x.total ? static_cast<double>(settled) / static_cast<double>(x.total) : 1.0,
                        b, x.eta_s);
      },
      [&](const study::StudyRun& r, const study::RunOutcome& out) {
        ++finished;
        char b[400];
        if (out.ok) {
          std::string detail;
          try {
            const mapper::Json j =
                mapper::ReadJsonFile(o.out_dir + "/runs/" + r.id + "/summary.json");
            char d[200];
            std::snprintf(d, sizeof d, "%s, coverage %.3f, %.0f m, ATE %.3f m",
                          j.at("termination").get<std::string>().c_str(),
                          j.at("coverage").get<double>(), j.at("distance_m").get<double>(),
                          j.at("ate_rmse_m").get<double>());
            detail = d;
          } catch (const std::exception&) {
            detail = "finished";
          }
          std::snprintf(b, sizeof b, "[%zu/%zu] %s: %s (%.0f s; %zu failed so far, ETA %s)",
                        skipped + finished, runs.size(), r.id.c_str(), detail.c_str(), out.wall_s,
                        failed, Clock(eta_s).c_str());
        } else {
          std::snprintf(b, sizeof b, "[%zu/%zu] %s: FAILED (exit %d): %s", skipped + finished,
                        runs.size(), r.id.c_str(), out.exit_code, out.message.c_str());
        }
        progress.Line(b);
      });
  progress.Finish();
  std::printf("%zu runs: %zu skipped (finished earlier), %zu done, %zu failed, %s wall\n", st.total,
              st.skipped, st.done, st.failed, Clock(st.elapsed_s).c_str());
  if (st.failed > 0)
    std::printf("failed runs keep their logs in %s/failed/; rerun to retry them\n",
                o.out_dir.c_str());
  if (st.interrupted) {
    std::printf("interrupted: the running runs were stopped and removed; rerun to continue\n");
    return 130;
  }
  return st.failed > 0 ? 1 : 0;
}

int List(const Command& c) {
  const study::Study s = study::LoadStudy(c.study_file);
  for (const auto& r : Selected(s, c)) std::printf("%s\n", r.id.c_str());
  return 0;
}

int Report(const Command& c) {
  const std::vector<std::string>& dirs = c.dirs;
  const std::vector<study::RunRecord> runs = study::CollectRuns(dirs);
  const std::string& out = c.out;
  const bool plotted = study::WriteReport(runs, out);
  std::printf("%zu runs from %zu folder%s -> %s/{runs.csv,summary.md%s}\n", runs.size(),
              dirs.size(), dirs.size() == 1 ? "" : "s", out.c_str(),
              plotted ? ",coverage_*.png,entropy_*.png,distance_to_95.png" : "");
  if (!plotted)
    std::printf("(no plots: gnuplot is not installed; scripts/install-deps.sh installs it)\n");
  return 0;
}

int Main(int argc, char** argv) {
  const auto app = apps::NewApp(
      "rbpf-study",
      "Many rbpf-explore runs (worlds x strategies x seeds), resumable and shardable, and the "
      "report that merges them.",
      "Exit codes: 0 done, 1 some runs failed, 2 bad input (nothing run), 130 interrupted "
      "(SIGINT/SIGTERM: running runs stopped and removed; the same command continues).");
  app->require_subcommand(1);
  Command c;
  CLI::App* run = app->add_subcommand(
      "run",
      "Runs the study's matrix (study/config/default.yaml documents the file) into "
      "DIR/runs/<world>.<label>.s<seed>/. Rerunning skips finished runs and redoes interrupted "
      "or failed ones and those whose parameters changed; a run that ended on its own short of "
      "a changed budget is kept (it would be the same run).");
  run->add_option("STUDY", c.study_file, "study file")->required();
  run->add_option("--out", c.out, "study folder")->required();
  run->add_option("--jobs", c.jobs, "rbpf-explore processes at a time (default: the cores)");
  run->add_option("--shard", c.shard, "K/N: the K-th of N disjoint slices of the matrix");
  run->add_option("--explorer", c.explorer, "the rbpf-explore to run (default: the one beside)");
  CLI::App* list = app->add_subcommand("list", "Prints the run ids (of one shard), one per line.");
  list->add_option("STUDY", c.study_file, "study file")->required();
  list->add_option("--shard", c.shard, "K/N: the K-th of N disjoint slices of the matrix");
  CLI::App* report = app->add_subcommand(
      "report",
      "Merges the finished runs of one or more study folders (e.g. one per shard) into "
      "REPORT/{runs.csv,summary.md}, plots (coverage_<world>.png, entropy_<world>.png, "
      "distance_to_95.png; gnuplot) and their numbers in REPORT/data/.");
  report->add_option("DIRS", c.dirs, "study folders")->required();
  report->add_option("--out", c.out, "report folder")->required();
  if (!apps::ParseCommandLine(*app, argc, argv)) return 0;
  if (*run) return Run(c);
  if (*list) return List(c);
  return Report(c);
}

}  // namespace

int main(int argc, char** argv) { return rbpf::apps::RunMain("rbpf-study", Main, argc, argv); }
