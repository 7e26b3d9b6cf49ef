// rbpf-study: many rbpf-explore runs (worlds x strategies x seeds), resumable and shardable,
// and the report that merges them.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli.h"
#include "mapper/error.h"
#include "mapper/json.h"
#include "mapper/map_io.h"
#include "study/cluster.h"
#include "study/report.h"
#include "study/runner.h"
#include "study/study.h"

namespace {

using namespace rbpf;

// The command line of the commands. Slurm options are text, "" when not given (a resumption
// keeps the recorded value of every option not given again).
struct Command {
  std::string study_file, out, jobs, shard, explorer;
  std::vector<std::string> dirs;
  std::string resume, tasks, cpus, time, partition, mem, account, qos, throttle;
  bool no_report = false, dry_run = false;
};

std::string SelfDir() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

int Count(const std::string& flag, const std::string& s, int lo, int hi) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || v < lo || v > hi)
    throw mapper::InputError(flag + " " + s + ": must be an integer from " + std::to_string(lo) +
                             " to " + std::to_string(hi));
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
  o.jobs = !c.jobs.empty() ? Count("--jobs", c.jobs, 1, 1024) : study::UsableCores();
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

// Checks a value sbatch gets as one argument.
const std::string& SlurmWord(const std::string& flag, const std::string& s) {
  if (s.empty() || s.find_first_of(" \t\r\n'\"\\") != std::string::npos)
    throw mapper::InputError(flag + " '" + s + "': must be one word without quotes");
  return s;
}

std::string Absolute(const std::string& path) {
  return std::filesystem::absolute(path).lexically_normal().string();
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

std::string Shards(const std::vector<int>& ks) {
  const std::string spec = study::ArraySpec(ks, 0);
  return (ks.size() == 1 ? "shard " : "shards ") + spec;
}

// The options given on the command line, over `o`.
void ApplySlurmOptions(const Command& c, study::SlurmOptions* o) {
  if (!c.cpus.empty()) o->cpus = Count("--cpus", c.cpus, 1, 1024);
  if (!c.time.empty()) o->time = SlurmWord("--time", c.time);
  if (!c.partition.empty()) o->partition = SlurmWord("--partition", c.partition);
  if (!c.mem.empty()) o->mem = SlurmWord("--mem", c.mem);
  if (!c.account.empty()) o->account = SlurmWord("--account", c.account);
  if (!c.qos.empty()) o->qos = SlurmWord("--qos", c.qos);
  if (!c.throttle.empty()) o->throttle = Count("--throttle", c.throttle, 1, 1000);
  if (c.no_report) o->report = false;
}

// sbatch, and the job id it printed; InputError with sbatch's message when it refused.
std::string Sbatch(const std::vector<std::string>& args, const std::string& script,
                   const std::string& what) {
  std::vector<std::string> argv = {"sbatch"};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.push_back(script);
  const study::CommandResult r = study::RunCommand(argv);
  const std::string id = study::ParseJobId(r.out);
  if (r.exit_code != 0 || id.empty()) {
    std::string msg = r.err.empty() ? r.out : r.err;
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == '\r')) msg.pop_back();
    throw mapper::InputError("sbatch refused the " + what + " (exit " +
                             std::to_string(r.exit_code) + "): " + msg);
  }
  return id;
}

void WriteScript(const std::string& path, const std::string& text) {
  mapper::WriteFileAtomic(path, text);
  std::filesystem::permissions(path,
                               std::filesystem::perms::owner_exec |
                                   std::filesystem::perms::group_exec |
                                   std::filesystem::perms::others_exec,
                               std::filesystem::perm_options::add);
}

// Sends DIR/report.sh as the latest submission's report job, after array `after` ended well (at
// once when "") and the arrays `also_after` ended at all, and records it.
void SubmitReport(study::SubmitRecord* record, const std::string& dir, const std::string& after,
                  const std::vector<std::string>& also_after = {}) {
  record->submissions.back().report_job =
      Sbatch(study::ReportArgs(*record, dir, after, also_after), dir + "/report.sh", "report job");
  study::WriteSubmitRecord(dir, *record);
}

// Sends the array of the given shards (and the report job after it, and after the arrays
// `also_after`) and records them.
void SubmitShards(study::SubmitRecord* record, const std::string& dir,
                  const std::vector<int>& shards, bool dry_run,
                  const std::vector<std::string>& also_after = {}) {
  const std::string job = dir + "/job.sh", report = dir + "/report.sh";
  std::filesystem::create_directories(dir + "/logs");
  WriteScript(job, study::JobScript(*record, dir));
  WriteScript(report, study::ReportScript(*record, dir));
  if (dry_run) {
    std::string line = "sbatch";
    for (const auto& a : study::ArrayArgs(*record, dir, shards)) line += " " + a;
    std::printf("would run: %s %s\n", line.c_str(), job.c_str());
    if (record->slurm.report) {
      line = "sbatch";
      for (const auto& a : study::ReportArgs(*record, dir, "<array job>", also_after))
        line += " " + a;
      std::printf("would run: %s %s\n", line.c_str(), report.c_str());
    }
    return;
  }
  study::Submission sub;
  sub.shards = shards;
  sub.time = UtcNow();
  sub.array_job = Sbatch(study::ArrayArgs(*record, dir, shards), job, "job array");
  record->submissions.push_back(sub);
  study::WriteSubmitRecord(dir, *record);  // the array is recorded even if the report fails
  if (record->slurm.report) SubmitReport(record, dir, sub.array_job, also_after);
}

void PrintWatch(const study::SubmitRecord& r, const std::string& dir) {
  const study::Submission& s = r.submissions.back();
  std::printf("  watch:  rbpf-study status %s   (squeue -j %s; task logs in %s/logs/)\n",
              dir.c_str(), s.array_job.c_str(), dir.c_str());
  std::printf("  resume: rbpf-study submit --resume %s   (tasks cancelled or out of time)\n",
              dir.c_str());
  std::printf("  cancel: rbpf-study cancel %s\n", dir.c_str());
  if (!s.report_job.empty())
    std::printf("  report: %s/report/ once job %s has run (rbpf-study report %s --out R)\n",
                dir.c_str(), s.report_job.c_str(), dir.c_str());
  else
    std::printf("  report: rbpf-study report %s --out R\n", dir.c_str());
}

int Submit(const Command& c) {
  if (!c.dry_run && !study::OnPath("sbatch"))
    throw mapper::InputError(
        "sbatch is not on the PATH: run this on a machine with Slurm's client commands (Debian: "
        "slurm-client), or use scripts/study-parallel.sh");
  if (!c.resume.empty()) {
    if (!c.study_file.empty() || !c.out.empty())
      throw mapper::InputError("submit --resume DIR takes no STUDY and no --out (DIR has them)");
    const std::string dir = Absolute(c.resume);
    study::SubmitRecord r = study::ReadSubmitRecord(dir);
    if (!c.tasks.empty() && Count("--tasks", c.tasks, 1, 1000) != r.shards)
      throw mapper::InputError("--tasks " + c.tasks + ": " + dir + " was submitted in " +
                               std::to_string(r.shards) + " shards; a resumption keeps them");
    ApplySlurmOptions(c, &r.slurm);
    const study::Study s = study::LoadStudy(r.study);
    const study::FolderProgress p = study::ReadProgress(s, r.shards, dir);
    std::string report_state, error;
    const std::map<int, std::string> states = study::TaskStates(r, &report_state, &error);
    if (!error.empty())
      throw mapper::InputError(error +
                               ": cannot tell which shards are still queued; nothing "
                               "resubmitted (try again when Slurm answers)");
    std::vector<int> todo, queued;
    for (const auto& sp : p.shards) {
      if (sp.finished()) continue;
      const auto it = states.find(sp.shard);
      (it != states.end() && study::IsActive(it->second) ? queued : todo).push_back(sp.shard);
    }
    if (!queued.empty())
      std::printf("%s still in Slurm's queue: not resubmitted\n", Shards(queued).c_str());
    if (todo.empty()) {
      const bool reported = std::filesystem::is_regular_file(dir + "/report/summary.md");
      if (queued.empty() && r.slurm.report && !reported && !study::IsActive(report_state)) {
        // Every shard finished, but the report job did not run (the last task ran out of time
        // as it ended, say): the report alone.
        if (c.dry_run) return 0;
        WriteScript(dir + "/report.sh", study::ReportScript(r, dir));
        SubmitReport(&r, dir, "");
        std::printf(
            "every shard is finished; sent the report job alone: Slurm job %s (%s/report/)\n",
            r.submissions.back().report_job.c_str(), dir.c_str());
        return 0;
      }
      std::printf("nothing to resume: %s\n",
                  queued.empty() ? "every shard is finished" : "the unfinished shards are queued");
      return 0;
    }
    // The old report job waits for the old array; the new one comes after the new array, and
    // after the older arrays whose tasks are still queued have ended.
    const std::string old_report = r.submissions.empty() ? "" : r.submissions.back().report_job;
    if (!c.dry_run && !old_report.empty() && study::IsActive(report_state))
      study::RunCommand({"scancel", old_report});
    std::vector<std::string> also_after;
    for (int k : queued)
      for (auto it = r.submissions.rbegin(); it != r.submissions.rend(); ++it)
        if (std::find(it->shards.begin(), it->shards.end(), k) != it->shards.end()) {
          if (std::find(also_after.begin(), also_after.end(), it->array_job) == also_after.end())
            also_after.push_back(it->array_job);
          break;
        }
    SubmitShards(&r, dir, todo, c.dry_run, also_after);
    if (c.dry_run) return 0;
    std::printf("%s: resubmitted %s of %d as Slurm job %s%s\n", r.name.c_str(),
                Shards(todo).c_str(), r.shards, r.submissions.back().array_job.c_str(),
                r.submissions.back().report_job.empty()
                    ? ""
                    : (", report job " + r.submissions.back().report_job + " after it").c_str());
    PrintWatch(r, dir);
    return 0;
  }
  if (c.study_file.empty() || c.out.empty())
    throw mapper::InputError("submit needs STUDY and --out DIR (or --resume DIR)");
  const study::Study s = study::LoadStudy(c.study_file);
  const std::string dir = Absolute(c.out);
  if (study::IsSubmitFolder(dir))
    throw mapper::InputError(dir +
                             ": a study was submitted into it already; rbpf-study submit "
                             "--resume " +
                             dir + " continues it, or give another --out");
  study::SubmitRecord r;
  r.name = s.name;
  r.study = Absolute(s.path);
  r.tool = SelfDir() + "/rbpf-study";
  const int max_tasks = static_cast<int>(std::min<size_t>(s.runs.size(), 1000));
  // Default: about 8 runs a task, so that a task's start-up is small beside its work.
  r.shards = c.tasks.empty() ? static_cast<int>(std::min<size_t>((s.runs.size() + 7) / 8, 1000))
                             : Count("--tasks", c.tasks, 1, max_tasks);
  ApplySlurmOptions(c, &r.slurm);
  std::vector<int> all(static_cast<size_t>(r.shards));
  for (int k = 1; k <= r.shards; ++k) all[static_cast<size_t>(k - 1)] = k;
  SubmitShards(&r, dir, all, c.dry_run);
  if (c.dry_run) return 0;
  std::printf(
      "%s: %zu runs in %d array task%s (at most %zu runs each, %d at a time) as Slurm job "
      "%s%s\n",
      s.name.c_str(), s.runs.size(), r.shards, r.shards == 1 ? "" : "s",
      (s.runs.size() + static_cast<size_t>(r.shards) - 1) / static_cast<size_t>(r.shards),
      r.slurm.cpus, r.submissions.back().array_job.c_str(),
      r.submissions.back().report_job.empty()
          ? ""
          : (", report job " + r.submissions.back().report_job + " after it").c_str());
  PrintWatch(r, dir);
  return 0;
}

int Status(const Command& c) {
  const std::string dir = Absolute(c.dirs.front());
  const study::SubmitRecord r = study::ReadSubmitRecord(dir);
  const study::Study s = study::LoadStudy(r.study);
  const study::FolderProgress p = study::ReadProgress(s, r.shards, dir);
  bool slurm = study::OnPath("squeue");
  std::string report_state, error;
  const std::map<int, std::string> states =
      slurm ? study::TaskStates(r, &report_state, &error) : std::map<int, std::string>{};
  if (!error.empty()) slurm = false;  // no answer: the folders alone tell
  std::string jobs;
  for (const auto& sub : r.submissions)
    jobs += (jobs.empty() ? "" : ", ") + sub.array_job + " (" + Shards(sub.shards) + ")";
  std::printf("%s: %zu runs in %d shard%s; Slurm job%s %s\n", r.name.c_str(), s.runs.size(),
              r.shards, r.shards == 1 ? "" : "s", r.submissions.size() == 1 ? "" : "s",
              jobs.c_str());
  std::printf("%5s  %-11s %6s %6s %8s %8s\n", "shard", "slurm", "done", "failed", "running",
              "pending");
  size_t done = 0, failed = 0, running = 0, pending = 0, runs = 0;
  int tasks_running = 0, tasks_queued = 0;
  std::vector<int> stopped;
  for (study::ShardProgress sp : p.shards) {
    const auto it = states.find(sp.shard);
    const std::string state = it != states.end() ? it->second : "";
    if (state == "RUNNING") ++tasks_running;
    if (study::IsActive(state)) ++tasks_queued;
    // A temporary folder whose task is no longer in Slurm's hands is a runner that was killed.
    if (slurm && !study::IsActive(state)) sp.running = 0;
    if (!sp.finished() && slurm && !study::IsActive(state)) stopped.push_back(sp.shard);
    std::printf("%5d  %-11s %6zu %6zu %8zu %8zu\n", sp.shard,
                !state.empty() ? state.c_str() : (sp.finished() ? "-" : "not queued"), sp.done,
                sp.failed, sp.running, sp.pending());
    done += sp.done;
    failed += sp.failed;
    running += sp.running;
    pending += sp.pending();
    runs += sp.runs;
  }
  std::printf("%5s  %-11s %6zu %6zu %8zu %8zu\n", "total", "", done, failed, running, pending);
  if (!error.empty())
    std::printf("(%s: the counts above are from the folders only)\n", error.c_str());
  else if (!slurm)
    std::printf("(squeue is not on the PATH: the counts above are from the folders only)\n");
  if (done == runs) {
    std::printf("all %zu runs done\n", runs);
  } else {
    // Runs at a time: those running now, else what the queued tasks will run.
    int slots = std::max<int>(static_cast<int>(running), tasks_running * r.slurm.cpus);
    if (slots == 0 && tasks_queued > 0)
      slots = (r.slurm.throttle > 0 ? std::min(tasks_queued, r.slurm.throttle) : tasks_queued) *
              r.slurm.cpus;
    if (slots == 0 && !slurm) slots = r.shards * r.slurm.cpus;
    if (slots > 0 && std::isfinite(p.remaining_s))
      std::printf(
          "ETA %s: the runs left at the mean wall time of the finished runs of their "
          "world and strategy, %d at a time\n",
          Clock(p.remaining_s / slots).c_str(), slots);
    else if (slots > 0)
      std::printf("ETA unknown until a run has finished\n");
  }
  if (failed > 0)
    std::printf(
        "%zu failed runs keep their logs in %s/shard*/failed/; submit --resume retries "
        "them\n",
        failed, dir.c_str());
  if (!stopped.empty())
    std::printf(
        "%s unfinished and not queued (cancelled, out of time or failed): rbpf-study "
        "submit --resume %s\n",
        Shards(stopped).c_str(), dir.c_str());
  const std::string report_job = r.submissions.empty() ? "" : r.submissions.back().report_job;
  if (std::filesystem::is_regular_file(dir + "/report/summary.md"))
    std::printf("report: %s/report/summary.md\n", dir.c_str());
  else if (!report_job.empty())
    std::printf("report: job %s %s%s\n", report_job.c_str(),
                report_state.empty() ? "(state unknown)" : report_state.c_str(),
                done == runs && slurm && !study::IsActive(report_state)
                    ? ("; rbpf-study submit --resume " + dir + " sends it again").c_str()
                    : "");
  return 0;
}

int Cancel(const Command& c) {
  const std::string dir = Absolute(c.dirs.front());
  const study::SubmitRecord r = study::ReadSubmitRecord(dir);
  if (!study::OnPath("scancel"))
    throw mapper::InputError(
        "scancel is not on the PATH: run this where Slurm's client "
        "commands are");
  std::vector<std::string> ids;
  for (const auto& sub : r.submissions) {
    ids.push_back(sub.array_job);
    if (!sub.report_job.empty()) ids.push_back(sub.report_job);
  }
  std::string cancelled;
  for (const auto& id : ids) {
    const study::CommandResult q = study::RunCommand({"squeue", "-h", "-j", id, "-o", "%i"});
    if (q.exit_code != 0 || q.out.find_first_not_of(" \n") == std::string::npos) continue;
    const study::CommandResult k = study::RunCommand({"scancel", id});
    if (k.exit_code != 0) throw mapper::InputError("scancel " + id + " failed: " + k.err);
    cancelled += (cancelled.empty() ? "" : ", ") + id;
  }
  if (cancelled.empty()) {
    std::printf("%s: no job of it is in Slurm's queue\n", r.name.c_str());
  } else {
    std::printf(
        "%s: cancelled Slurm job%s %s; the runs in progress stop and are removed, the "
        "finished ones stay\n",
        r.name.c_str(), cancelled.find(',') == std::string::npos ? "" : "s", cancelled.c_str());
    std::printf("  continue with: rbpf-study submit --resume %s\n", dir.c_str());
  }
  return 0;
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
  if (dirs.size() == 1 && study::IsSubmitFolder(dirs.front())) {
    try {
      const study::SubmitRecord r = study::ReadSubmitRecord(dirs.front());
      const size_t total = study::LoadStudy(r.study).runs.size();
      if (runs.size() < total)
        std::printf(
            "%zu of the study's %zu runs are finished; the report covers those "
            "(rbpf-study status %s)\n",
            runs.size(), total, dirs.front().c_str());
    } catch (const mapper::InputError&) {
      // the study file moved: the report is of the runs there are
    }
  }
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
      "Merges the finished runs of one or more study folders (e.g. one per shard, or a folder of "
      "shards: a submitted study, GNU parallel's) into "
      "REPORT/{runs.csv,summary.md}, plots (coverage_<world>.png, entropy_<world>.png, "
      "distance_to_95.png; gnuplot) and their numbers in REPORT/data/.");
  report->add_option("DIRS", c.dirs, "study folders")->required();
  report->add_option("--out", c.out, "report folder")->required();
  CLI::App* submit = app->add_subcommand(
      "submit",
      "Submits the study to Slurm as one job array: task K runs shard K/N into DIR/shardK/ "
      "(as `run --shard K/N` would), then a report job writes DIR/report/. DIR must be on a "
      "file system every node sees, and the build at the same path on every node. "
      "DIR/submit.json records the jobs; --resume DIR resubmits the shards that are unfinished "
      "and not queued (cancelled, out of time, failed runs to retry), with the recorded "
      "options unless given again.");
  submit->add_option("STUDY", c.study_file, "study file");
  submit->add_option("--out", c.out, "study folder");
  submit->add_option("--resume", c.resume, "a submitted study folder to continue");
  submit->add_option("--tasks", c.tasks,
                     "array tasks = shards (default: one per 8 runs, at most 1000)");
  submit->add_option("--cpus", c.cpus, "CPUs per task = its runs at a time (default 2)");
  submit->add_option("--time", c.time, "wall-time limit of a task (default 4:00:00)");
  submit->add_option("--partition", c.partition, "Slurm partition (default: the cluster's)");
  submit->add_option("--mem", c.mem, "memory per node of a task, e.g. 4G (sbatch --mem)");
  submit->add_option("--account", c.account, "Slurm account to charge");
  submit->add_option("--qos", c.qos, "Slurm quality of service");
  submit->add_option("--throttle", c.throttle, "at most K tasks at a time (--array=...%K)");
  submit->add_flag("--no-report", c.no_report, "no report job after the array");
  submit->add_flag("--dry-run", c.dry_run,
                   "write DIR/job.sh and DIR/report.sh and print the sbatch commands; submit "
                   "nothing");
  CLI::App* status = app->add_subcommand(
      "status",
      "A submitted study's runs done, failed, running and pending per shard and in total, from "
      "its folders and from squeue (sacct where Slurm keeps accounting), and an ETA.");
  status->add_option("DIR", c.dirs, "submitted study folder")->required()->expected(1);
  CLI::App* cancel = app->add_subcommand(
      "cancel", "Cancels a submitted study's jobs that are still queued or running.");
  cancel->add_option("DIR", c.dirs, "submitted study folder")->required()->expected(1);
  if (!apps::ParseCommandLine(*app, argc, argv)) return 0;
  if (*run) return Run(c);
  if (*list) return List(c);
  if (*submit) return Submit(c);
  if (*status) return Status(c);
  if (*cancel) return Cancel(c);
  return Report(c);
}

}  // namespace

int main(int argc, char** argv) { return rbpf::apps::RunMain("rbpf-study", Main, argc, argv); }
