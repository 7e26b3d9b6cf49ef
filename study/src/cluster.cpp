// A study on a Slurm cluster: job scripts, sbatch's arguments, submit.json, and the progress of
// the shards from their folders and from squeue / sacct.
#include "study/cluster.h"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <limits>
#include <sstream>
#include <type_traits>

#include "mapper/error.h"
#include "mapper/json.h"
#include "mapper/map_io.h"
#include "study/runner.h"

namespace rbpf::study {
namespace {

using mapper::InputError;
namespace fs = std::filesystem;

std::string RecordPath(const std::string& dir) { return (fs::path(dir) / kSubmitRecord).string(); }

// The shard number of a folder name "shardK" (K >= 1), or 0.
int ShardNumber(const std::string& name) {
  if (name.size() < 6 || name.compare(0, 5, "shard") != 0) return 0;
  int k = 0;
  for (size_t i = 5; i < name.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(name[i])) || k > 100000000) return 0;
    k = k * 10 + (name[i] - '0');
  }
  return name[5] == '0' ? 0 : k;
}

// The first word of a state sacct writes ("CANCELLED by 0" -> "CANCELLED").
std::string FirstWord(const std::string& s) {
  const size_t b = s.find_first_not_of(' ');
  if (b == std::string::npos) return "";
  return s.substr(b, s.find(' ', b) - b);
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(line);
  return out;
}

}  // namespace

bool IsSubmitFolder(const std::string& dir) { return fs::is_regular_file(RecordPath(dir)); }

namespace {
// A member of a submit record, of the type T; InputError naming the file and the key.
template <class T>
T Field(const mapper::Json& o, const std::string& key, const std::string& path) {
  const char* want = std::is_same_v<T, std::string> ? "a string"
                     : std::is_same_v<T, bool>      ? "true or false"
                     : std::is_same_v<T, int>       ? "an integer"
                                                    : "a list of integers";
  if (!o.is_object() || !o.contains(key))
    throw InputError(path + ": not a submit record: key '" + key + "' is missing");
  const mapper::Json& v = o[key];
  const bool ok = std::is_same_v<T, std::string> ? v.is_string()
                  : std::is_same_v<T, bool>      ? v.is_boolean()
                  : std::is_same_v<T, int>       ? v.is_number_integer()
                                                 : v.is_array();
  try {
    if (ok) return v.get<T>();
  } catch (const nlohmann::json::exception&) {
  }
  throw InputError(path + ": not a submit record: key '" + key + "' must be " + want);
}
}  // namespace

SubmitRecord ReadSubmitRecord(const std::string& dir) {
  const std::string path = RecordPath(dir);
  if (!fs::is_regular_file(path))
    throw InputError(dir + ": not a submitted study (no " + kSubmitRecord +
                     "; rbpf-study submit writes it)");
  const mapper::Json j = mapper::ReadJsonFile(path);
  SubmitRecord r;
  r.name = Field<std::string>(j, "name", path);
  r.study = Field<std::string>(j, "study", path);
  r.tool = Field<std::string>(j, "tool", path);
  r.shards = Field<int>(j, "shards", path);
  if (!j.contains("slurm") || !j["slurm"].is_object())
    throw InputError(path + ": not a submit record: key 'slurm' must be an object");
  const mapper::Json& s = j["slurm"];
  r.slurm.cpus = Field<int>(s, "cpus", path);
  r.slurm.time = Field<std::string>(s, "time", path);
  r.slurm.partition = Field<std::string>(s, "partition", path);
  r.slurm.mem = Field<std::string>(s, "mem", path);
  r.slurm.account = Field<std::string>(s, "account", path);
  r.slurm.qos = Field<std::string>(s, "qos", path);
  r.slurm.throttle = Field<int>(s, "throttle", path);
  r.slurm.report = Field<bool>(s, "report", path);
  if (!j.contains("submissions") || !j["submissions"].is_array())
    throw InputError(path + ": not a submit record: key 'submissions' must be a list");
  for (const auto& e : j["submissions"]) {
    Submission sub;
    sub.array_job = Field<std::string>(e, "array_job", path);
    sub.shards = Field<std::vector<int>>(e, "shards", path);
    sub.report_job = Field<std::string>(e, "report_job", path);
    sub.time = Field<std::string>(e, "time", path);
    r.submissions.push_back(std::move(sub));
  }
  if (r.shards < 1 || r.slurm.cpus < 1)
    throw InputError(path + ": not a submit record: shards and cpus must be at least 1");
  for (const auto& sub : r.submissions)
    for (int k : sub.shards)
      if (k < 1 || k > r.shards)
        throw InputError(path + ": submission " + sub.array_job + " names shard " +
                         std::to_string(k) + " of " + std::to_string(r.shards));
  return r;
}

void WriteSubmitRecord(const std::string& dir, const SubmitRecord& r) {
  mapper::Json j;
  j["name"] = r.name;
  j["study"] = r.study;
  j["tool"] = r.tool;
  j["shards"] = r.shards;
  j["slurm"] = {{"cpus", r.slurm.cpus},           {"time", r.slurm.time},
                {"partition", r.slurm.partition}, {"mem", r.slurm.mem},
                {"account", r.slurm.account},     {"qos", r.slurm.qos},
                {"throttle", r.slurm.throttle},   {"report", r.slurm.report}};
  mapper::Json subs = mapper::Json::array();
  for (const auto& s : r.submissions)
    subs.push_back({{"array_job", s.array_job},
                    {"shards", s.shards},
                    {"report_job", s.report_job},
                    {"time", s.time}});
  j["submissions"] = subs;
  mapper::WriteFileAtomic(RecordPath(dir), mapper::WriteJson(j, {/*indent=*/2}) + "\n");
}

std::vector<std::string> ShardFolders(const std::string& dir) {
  std::vector<std::pair<int, std::string>> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const int k = ShardNumber(e.path().filename().string());
    if (k > 0 && e.is_directory()) found.emplace_back(k, e.path().string());
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

std::string ArraySpec(std::vector<int> ids, int throttle) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::string spec;
  for (size_t i = 0; i < ids.size();) {
    size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    spec += (spec.empty() ? "" : ",") + std::to_string(ids[i]);
    if (j > i) spec += "-" + std::to_string(ids[j]);
    i = j + 1;
  }
  if (throttle > 0) spec += "%" + std::to_string(throttle);
  return spec;
}

std::string ParseJobId(const std::string& out) {
  const size_t b = out.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  size_t e = b;
  while (e < out.size() && std::isdigit(static_cast<unsigned char>(out[e]))) ++e;
  if (e == b ||
      (e < out.size() && out[e] != ';' && !std::isspace(static_cast<unsigned char>(out[e]))))
    return "";
  return out.substr(b, e - b);
}

std::string ShellQuote(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string JobScript(const SubmitRecord& r, const std::string& dir) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
       "# Written by rbpf-study submit: array task K runs shard K/N of the study into "
       "OUT/shardK.\n"
       "# Every node needs the build and OUT at these paths (a shared file system).\n"
       "set -u\n"
    << "tool=" << ShellQuote(r.tool) << "\n"
    << "study=" << ShellQuote(r.study) << "\n"
    << "out=" << ShellQuote(dir) << "\n"
    << "n=" << r.shards << "\n"
    << "k=${SLURM_ARRAY_TASK_ID:?runs as a task of the array rbpf-study submit sends}\n"
       "fail() { echo \"rbpf-study job (shard $k/$n) on $(hostname): $*\" >&2; exit 2; }\n"
       "[ -x \"$tool\" ] || fail \"$tool: not found or not executable on this node; every node "
       "needs the build at this path (a shared file system)\"\n"
       "version=$(\"$tool\" --version 2>&1) || fail \"$tool cannot run on this node: "
       "$version\"\n"
       "[ -r \"$study\" ] || fail \"$study: not readable on this node; the study and its "
       "worlds must be on a shared file system\"\n"
       "{ [ -d \"$out\" ] && [ -w \"$out\" ]; } || fail \"$out: not a writable folder on this "
       "node; the study folder must be on a shared file system\"\n"
       "echo \"rbpf-study job: shard $k/$n on $(hostname), $version, "
       "${SLURM_CPUS_PER_TASK:-1} runs at a time\"\n"
       "\"$tool\" run \"$study\" --shard \"$k/$n\" --jobs \"${SLURM_CPUS_PER_TASK:-1}\" --out "
       "\"$out/shard$k\"\n"
       "rc=$?\n"
       "# 1: some runs failed; their logs are in shardK/failed/ and the shard went on.\n"
       "if [ \"$rc\" = 1 ]; then\n"
       "  echo \"rbpf-study job: some runs of shard $k failed (logs in $out/shard$k/failed/)\"\n"
       "  exit 0\n"
       "fi\n"
       "exit \"$rc\"\n";
  return s.str();
}

std::string ReportScript(const SubmitRecord& r, const std::string& dir) {
  return "#!/bin/bash\n"
         "# Written by rbpf-study submit: the report of the study's shards, after the array.\n"
         "exec " +
         ShellQuote(r.tool) + " report " + ShellQuote(dir) + " --out " +
         ShellQuote((fs::path(dir) / "report").string()) + "\n";
}

namespace {
void AddSlurmPlacement(const SlurmOptions& o, std::vector<std::string>* a) {
  a->push_back("--time=" + o.time);
  if (!o.partition.empty()) a->push_back("--partition=" + o.partition);
  if (!o.account.empty()) a->push_back("--account=" + o.account);
  if (!o.qos.empty()) a->push_back("--qos=" + o.qos);
}
}  // namespace

std::vector<std::string> ArrayArgs(const SubmitRecord& r, const std::string& dir,
                                   const std::vector<int>& shards) {
  std::vector<std::string> a = {
      "--parsable", "--job-name=rbpf-study-" + r.name,
      "--array=" + ArraySpec(shards, r.slurm.throttle),
      "--cpus-per-task=" + std::to_string(r.slurm.cpus),
      "--output=" + (fs::path(dir) / "logs" / "shard%a.job%A.log").string()};
  AddSlurmPlacement(r.slurm, &a);
  if (!r.slurm.mem.empty()) a.push_back("--mem=" + r.slurm.mem);
  return a;
}

std::vector<std::string> ReportArgs(const SubmitRecord& r, const std::string& dir,
                                    const std::string& array_job,
                                    const std::vector<std::string>& also_after) {
  std::vector<std::string> a = {"--parsable", "--job-name=rbpf-study-" + r.name + "-report"};
  if (!array_job.empty()) {
    std::string dep = "--dependency=afterok:" + array_job;
    if (!also_after.empty()) {
      dep += ",afterany";
      for (const auto& j : also_after) dep += ":" + j;
    }
    a.insert(a.end(), {dep, "--kill-on-invalid-dep=yes"});
  }
  a.insert(a.end(), {"--cpus-per-task=1",
                     "--output=" + (fs::path(dir) / "logs" / "report.job%j.log").string()});
  AddSlurmPlacement(r.slurm, &a);
  return a;
}

FolderProgress ReadProgress(const Study& study, int shards, const std::string& dir) {
  FolderProgress p;
  RunWallTimes walls;  // of the finished runs, for the estimate
  std::vector<const StudyRun*> left;
  for (int k = 1; k <= shards; ++k) {
    ShardProgress sp;
    sp.shard = k;
    const fs::path shard = fs::path(dir) / ("shard" + std::to_string(k));
    std::vector<std::string> tmp_names;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(shard / "runs", ec))
      if (e.path().filename().string().rfind(".tmp.", 0) == 0)
        tmp_names.push_back(e.path().filename().string());
    size_t index = 0;
    for (const StudyRun& run : study.runs) {
      if (static_cast<int>(index++ % static_cast<size_t>(shards)) != k - 1) continue;
      ++sp.runs;
      bool done = false;
      try {
        const fs::path run_dir = shard / "runs" / run.id;
        if (fs::is_regular_file(run_dir / "run.json") &&
            fs::is_regular_file(run_dir / "summary.json")) {
          const mapper::Json j = mapper::ReadJsonFile((run_dir / "run.json").string());
          if (j.value("fingerprint", std::string()) == RunFingerprint(run)) {
            done = true;
            const double w = j.value("wall_s", std::numeric_limits<double>::quiet_NaN());
            if (std::isfinite(w)) walls.Add(run, w);
          }
        }
      } catch (const InputError&) {
        done = false;  // a run.json being written or broken: not a finished run
      }
      if (done) {
        ++sp.done;
        continue;
      }
      left.push_back(&run);
      const std::string prefix = ".tmp." + run.id + ".";
      const bool running = std::any_of(tmp_names.begin(), tmp_names.end(), [&](const auto& n) {
        return n.compare(0, prefix.size(), prefix) == 0;
      });
      if (running)
        ++sp.running;
      else if (fs::is_regular_file(shard / "failed" / (run.id + ".log")))
        ++sp.failed;
    }
    p.shards.push_back(sp);
  }
  if (walls.empty()) {
    p.remaining_s = left.empty() ? 0.0 : std::numeric_limits<double>::quiet_NaN();
    return p;
  }
  for (const StudyRun* r : left) p.remaining_s += walls.Estimate(*r);
  return p;
}

bool OnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  std::string d;
  while (std::getline(dirs, d, ':'))
    if (!d.empty() && access((fs::path(d) / program).c_str(), X_OK) == 0) return true;
  return false;
}

CommandResult RunCommand(const std::vector<std::string>& argv) {
  CommandResult res;
  if (argv.empty()) return res;
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0) return res;
  if (pipe(err_pipe) != 0) {
    close(out_pipe[0]);
    close(out_pipe[1]);
    return res;
  }
  std::vector<std::string> args = argv;
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out_pipe[1], STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    close(out_pipe[0]);
    close(out_pipe[1]);
    close(err_pipe[0]);
    close(err_pipe[1]);
    execvp(cargs[0], cargs.data());
    std::fprintf(stderr, "cannot run %s: %s\n", cargs[0], std::strerror(errno));
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (pid < 0) {
    close(out_pipe[0]);
    close(err_pipe[0]);
    res.err = std::string("fork failed: ") + std::strerror(errno);
    return res;
  }
  // Both pipes at once, so that a child filling one never blocks on the other.
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&res.out, &res.err};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[i]->append(buf, static_cast<size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) close(f.fd);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  res.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return res;
}

bool IsActive(const std::string& state) {
  static const char* const kActive[] = {"PENDING",      "RUNNING",  "COMPLETING",   "CONFIGURING",
                                        "SUSPENDED",    "REQUEUED", "RESIZING",     "SIGNALING",
                                        "STAGE_OUT",    "STOPPED",  "REQUEUE_HOLD", "REQUEUE_FED",
                                        "RESV_DEL_HOLD"};
  return std::find_if(std::begin(kActive), std::end(kActive),
                      [&](const char* s) { return state == s; }) != std::end(kActive);
}

std::map<int, std::string> TaskStates(const SubmitRecord& r, std::string* report_state,
                                      std::string* error) {
  std::map<int, std::string> states;
  if (report_state) report_state->clear();
  if (error) error->clear();
  const bool squeue = OnPath("squeue"), sacct = OnPath("sacct");
  // job id -> (task or -1 for the job itself) -> state
  auto query = [&](const std::string& job) {
    std::map<int, std::string> found;
    auto parse = [&](const std::string& text) {
      for (const std::string& line : Lines(text)) {
        const size_t bar = line.find('|');
        if (bar == std::string::npos) continue;
        const std::string id = line.substr(0, bar), state = FirstWord(line.substr(bar + 1));
        if (id == job) {
          found.emplace(-1, state);
        } else if (id.compare(0, job.size() + 1, job + "_") == 0) {
          const std::string task = id.substr(job.size() + 1);
          if (!task.empty() && std::all_of(task.begin(), task.end(), ::isdigit))
            found.emplace(std::atoi(task.c_str()), state);
        }
      }
    };
    if (squeue) {
      // All states: an ended task stays in squeue for MinJobAge (300 s by default).
      const CommandResult q =
          RunCommand({"squeue", "-h", "-r", "-t", "all", "-j", job, "-o", "%i|%T"});
      if (q.exit_code == 0) {
        parse(q.out);
      } else if (error && error->empty() && q.err.find("Invalid job id") == std::string::npos) {
        const std::vector<std::string> lines = Lines(q.err.empty() ? q.out : q.err);
        *error = "squeue -j " + job + ": " +
                 (lines.empty() ? "exit " + std::to_string(q.exit_code) : lines.front());
      }
    }
    if (sacct) {
      // Only where accounting is on; without it sacct fails and says so, which is no state.
      const CommandResult a =
          RunCommand({"sacct", "-n", "-P", "-X", "-j", job, "-o", "JobID,State"});
      if (a.exit_code == 0) parse(a.out);  // emplace: squeue's current state wins
    }
    return found;
  };
  for (const Submission& s : r.submissions) {
    const std::map<int, std::string> tasks = query(s.array_job);
    for (int k : s.shards) {
      const auto it = tasks.find(k);
      if (it != tasks.end())
        states[k] = it->second;
      else
        states.erase(k);  // this submission's task is unknown now: an older state is stale
    }
    if (report_state && !s.report_job.empty()) {
      const std::map<int, std::string> rep = query(s.report_job);
      const auto it = rep.find(-1);
      *report_state = it != rep.end() ? it->second : "";
    }
  }
  return states;
}

}  // namespace rbpf::study
