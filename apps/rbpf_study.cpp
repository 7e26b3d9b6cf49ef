// rbpf-study: many rbpf-explore runs (worlds x strategies x seeds), resumable and shardable,
// and the report that merges them.
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli.h"
#include "mapper/error.h"
#include "study/report.h"
#include "study/runner.h"
#include "study/study.h"

namespace {

using namespace rbpf;

constexpr const char* kUsage =
    "usage: rbpf-study run STUDY.yaml --out DIR [--jobs J] [--shard K/N] [--explorer PATH]\n"
    "       rbpf-study list STUDY.yaml [--shard K/N]\n"
    "       rbpf-study report DIR... --out REPORT\n"
    "run:    runs the study's matrix (worlds x strategies x seeds; study/config/default.yaml\n"
    "        documents the file), J rbpf-explore processes at a time (default: the cores), each\n"
    "        into DIR/runs/<world>.<label>.s<seed>/. Rerunning skips finished runs and redoes\n"
    "        interrupted or failed ones and those whose parameters changed; a run that ended on\n"
    "        its own short of a changed budget is kept (it would be the same run).\n"
    "        --shard K/N runs the K-th of N disjoint slices.\n"
    "        --explorer: the rbpf-explore to run (default: the one beside rbpf-study).\n"
    "list:   prints the run ids (of one shard), one per line, without running anything.\n"
    "report: merges the finished runs of one or more study folders (e.g. one per shard) into\n"
    "        REPORT/{runs.csv,summary.md} and plots (coverage_<world>.png, entropy_<world>.png,\n"
    "        distance_to_95.png; gnuplot).\n"
    "Exit codes: 0 done, 1 some runs failed, 2 bad input (nothing run), 130 interrupted\n"
    "(SIGINT/SIGTERM: running runs stopped and removed).\n";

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

std::vector<study::StudyRun> Selected(const study::Study& s, const apps::Args& args) {
  if (!args.Has("--shard")) return s.runs;
  const auto [k, n] = study::ParseShard(args.Get("--shard"));
  return study::ShardOf(s.runs, k, n);
}

std::string Clock(double s) {
  if (s < 0) return "?";
  char b[32];
  const long t = std::lround(s);
  std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return b;
}

int Run(const apps::Args& args) {
  if (args.positional().size() != 2 || !args.Has("--out"))
    throw mapper::InputError(std::string("usage: run needs STUDY.yaml and --out DIR\n") + kUsage);
  const study::Study s = study::LoadStudy(args.positional()[1]);
  const std::vector<study::StudyRun> runs = Selected(s, args);
  study::RunnerOptions o;
  o.out_dir = args.Get("--out");
  o.jobs = args.Has("--jobs") ? PositiveInt("--jobs", args.Get("--jobs"))
                              : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  o.explorer = args.Get("--explorer", SelfDir() + "/rbpf-explore");
  o.version = RBPF_VERSION;
  std::printf("%s: %zu runs (%zu worlds x %zu strategies x %zu seeds%s), %d at a time\n",
              s.name.c_str(), runs.size(), s.worlds.size(), s.labels.size(), s.seeds.size(),
              args.Has("--shard") ? (", shard " + args.Get("--shard")).c_str() : "", o.jobs);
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
            const YAML::Node j = YAML::LoadFile(o.out_dir + "/runs/" + r.id + "/summary.json");
            char d[200];
            std::snprintf(d, sizeof d, "%s, coverage %.3f, %.0f m, ATE %.3f m",
                          j["termination"].Scalar().c_str(), j["coverage"].as<double>(),
                          j["distance_m"].as<double>(), j["ate_rmse_m"].as<double>());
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

int List(const apps::Args& args) {
  if (args.positional().size() != 2)
    throw mapper::InputError(std::string("usage: list needs STUDY.yaml\n") + kUsage);
  const study::Study s = study::LoadStudy(args.positional()[1]);
  for (const auto& r : Selected(s, args)) std::printf("%s\n", r.id.c_str());
  return 0;
}

int Report(const apps::Args& args) {
  if (args.positional().size() < 2 || !args.Has("--out"))
    throw mapper::InputError(std::string("usage: report needs DIR... and --out REPORT\n") + kUsage);
  const std::vector<std::string> dirs(args.positional().begin() + 1, args.positional().end());
  const std::vector<study::RunRecord> runs = study::CollectRuns(dirs);
  const std::string out = args.Get("--out");
  const bool plotted = study::WriteReport(runs, out);
  std::printf("%zu runs from %zu folder%s -> %s/{runs.csv,summary.md%s}\n", runs.size(),
              dirs.size(), dirs.size() == 1 ? "" : "s", out.c_str(),
              plotted ? ",coverage_*.png,entropy_*.png,distance_to_95.png" : "");
  if (!plotted)
    std::printf("(no plots: gnuplot is not installed; scripts/install-deps.sh installs it)\n");
  return 0;
}

int Main(int argc, char** argv) {
  const apps::Args args(argc, argv, {"--out", "--jobs", "--shard", "--explorer"}, {"--help", "-h"},
                        true);
  if (args.Has("--help") || args.Has("-h")) {
    std::cout << kUsage;
    return 0;
  }
  const std::string cmd = args.positional().empty() ? "" : args.positional()[0];
  if (cmd == "run") return Run(args);
  if (cmd == "list") return List(args);
  if (cmd == "report") return Report(args);
  throw mapper::InputError("usage: unknown command '" + cmd + "' (run, list, report)\n" + kUsage);
}

}  // namespace

int main(int argc, char** argv) { return rbpf::apps::RunMain("rbpf-study", Main, argc, argv); }
