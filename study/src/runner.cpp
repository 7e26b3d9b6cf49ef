// The study runner: rbpf-explore processes in parallel, each run committed by one rename.
#include "study/runner.h"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <thread>

#include "mapper/error.h"
#include "mapper/json.h"
#include "mapper/map_io.h"
#include "mapper/output_dir.h"
#include "mapper/text.h"

namespace rbpf::study {
namespace {

using mapper::InputError;
namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void OnStopSignal(int) { g_stop = 1; }

// Installs the SIGINT/SIGTERM handlers for the runner's lifetime.
class StopSignals {
 public:
  StopSignals() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = OnStopSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

std::string Num(double v) { return mapper::Significant(v, 15); }

// run.json: one line, numbers with 15 significant digits (budgets and wall times as given).
std::string WriteRunJson(const mapper::Json& j) {
  return mapper::WriteJson(j, {/*indent=*/-1, /*digits=*/15}) + "\n";
}

mapper::Json RunJsonValue(const Study& study, const StudyRun& r, const RunOutcome& o,
                          const std::string& machine, const std::string& version) {
  mapper::Json j;
  j["id"] = r.id;
  j["study"] = study.name;
  j["world"] = r.world;
  j["label"] = r.label;
  j["strategy"] = r.strategy;
  j["seed"] = r.seed;
  j["max_distance_m"] = r.max_distance_m;
  j["max_time_s"] = r.max_time_s;
  j["sets"] = r.sets;
  j["exit_code"] = o.exit_code;
  j["wall_s"] = o.wall_s;
  j["machine"] = machine;
  j["version"] = version;
  j["fingerprint"] = RunFingerprint(r);
  return j;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string LastLine(const std::string& text) {
  size_t end = text.find_last_not_of("\r\n");
  if (end == std::string::npos) return "";
  const size_t start = text.find_last_of("\r\n", end);
  return text.substr(start == std::string::npos ? 0 : start + 1,
                     end - (start == std::string::npos ? 0 : start + 1) + 1);
}

// True when OUT/runs/<id>/ holds a finished run with the same parameters. A run of the same
// parameters under another budget counts too when it ended on its own (not at its budget) short
// of the new budget: the loop checks the budget only to stop, so the run would be the same
// byte for byte. Its run.json then gets the new budget (and the old one under "ran_under").
bool Finished(const fs::path& dir, const Study& study, const StudyRun& run) {
  const fs::path json = dir / "run.json";
  if (!fs::is_regular_file(json) || !fs::is_regular_file(dir / "summary.json")) return false;
  // The outputs rbpf-explore committed are all there and whole (a truncated summary.json, a
  // missing map.pgm): otherwise the run is done again.
  if (!mapper::VerifyOutputs(dir.string()).empty()) return false;
  try {
    const mapper::Json n = mapper::ReadJsonFile(json.string());
    const auto text = [&](const mapper::Json& o, const char* key) {
      return o.contains(key) && o[key].is_string() ? o[key].get<std::string>() : std::string();
    };
    const auto number = [&](const mapper::Json& o, const char* key) {
      return o.contains(key) && o[key].is_number() ? o[key].get<double>() : kNaN;
    };
    if (text(n, "fingerprint") == RunFingerprint(run)) return true;
    StudyRun old = run;
    old.max_distance_m = number(n, "max_distance_m");
    old.max_time_s = number(n, "max_time_s");
    if (!(std::isfinite(old.max_distance_m) && std::isfinite(old.max_time_s))) return false;
    if (text(n, "fingerprint") != RunFingerprint(old)) return false;
    const mapper::Json s = mapper::ReadJsonFile((dir / "summary.json").string());
    if (text(s, "termination").empty() || text(s, "termination") == "budget" ||
        !(number(s, "distance_m") < run.max_distance_m) || !(number(s, "time_s") < run.max_time_s))
      return false;
    RunOutcome o;
    o.exit_code = n.contains("exit_code") && n["exit_code"].is_number_integer()
                      ? n["exit_code"].get<int>()
                      : 0;
    o.wall_s = std::isfinite(number(n, "wall_s")) ? number(n, "wall_s") : 0.0;
    mapper::Json j = RunJsonValue(study, run, o, text(n, "machine"), text(n, "version"));
    // The budget it ran under: the first one, when it was carried over before.
    const mapper::Json& under =
        n.contains("ran_under") && n["ran_under"].is_object() ? n["ran_under"] : n;
    j["ran_under"] = {{"max_distance_m", number(under, "max_distance_m")},
                      {"max_time_s", number(under, "max_time_s")}};
    mapper::WriteFileAtomic(json.string(), WriteRunJson(j));
    return true;
  } catch (const InputError&) {
    return false;
  }
}

struct Child {
  StudyRun run;
  fs::path tmp;
  Clock::time_point start;
};

pid_t Spawn(const std::string& explorer, const std::vector<std::string>& args,
            const fs::path& log) {
  std::vector<std::string> argv_s = {explorer};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid != 0) return pid;  // parent (or -1)
  // Child: die with the runner; stdout and stderr into the run's log. In a process group of its
  // own, so that a Ctrl-C at the terminal reaches the runner alone, which stops the runs.
  setpgid(0, 0);
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(128 + SIGKILL);
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
  }
  const int devnull = open("/dev/null", O_RDONLY);
  if (devnull >= 0) dup2(devnull, STDIN_FILENO);
  execv(explorer.c_str(), argv.data());
  std::fprintf(stderr, "rbpf-study: cannot run %s: %s\n", explorer.c_str(), std::strerror(errno));
  _exit(127);
}

}  // namespace

void RunWallTimes::Add(const StudyRun& run, double wall_s) {
  for (const std::string& key : {run.world + "." + run.label, run.world}) {
    by_[key].first += wall_s;
    ++by_[key].second;
  }
  sum_ += wall_s;
  ++count_;
}

double RunWallTimes::Estimate(const StudyRun& run) const {
  for (const std::string& key : {run.world + "." + run.label, run.world}) {
    const auto it = by_.find(key);
    if (it != by_.end()) return it->second.first / it->second.second;
  }
  return count_ > 0 ? sum_ / static_cast<double>(count_) : kNaN;
}

std::string RunFingerprint(const StudyRun& r) {
  std::string f = r.world + "|" + r.label + "|" + r.strategy + "|" + std::to_string(r.seed) + "|" +
                  Num(r.max_distance_m) + "|" + Num(r.max_time_s);
  for (const auto& s : r.sets) f += "|" + s;
  return f;
}

std::string RunJson(const Study& study, const StudyRun& r, const RunOutcome& o,
                    const std::string& machine, const std::string& version) {
  return WriteRunJson(RunJsonValue(study, r, o, machine, version));
}

int UsableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

std::string MachineDescription() {
  std::string model = "unknown CPU";
  {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("model name", 0) == 0) {
        const auto colon = line.find(':');
        if (colon != std::string::npos) model = line.substr(line.find_first_not_of(' ', colon + 1));
        break;
      }
  }
  std::string os = "Linux";
  {
    std::ifstream in("/etc/os-release");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("PRETTY_NAME=", 0) == 0) {
        os = line.substr(12);
        os.erase(std::remove(os.begin(), os.end(), '"'), os.end());
      }
  }
  return model + ", " + std::to_string(std::max(1u, std::thread::hardware_concurrency())) +
         " cores, " + os;
}

RunnerStatus RunStudy(const Study& study, const std::vector<StudyRun>& runs,
                      const RunnerOptions& options,
                      const std::function<void(const RunnerStatus&)>& on_status,
                      const std::function<void(const StudyRun&, const RunOutcome&)>& on_finish) {
  const int cores = UsableCores();
  const int jobs = options.jobs > 0 ? options.jobs : cores;
  const int threads = options.threads > 0 ? options.threads : std::max(1, cores / jobs);
  if (access(options.explorer.c_str(), X_OK) != 0)
    throw InputError(options.explorer + ": rbpf-explore not found or not executable");
  const fs::path out(options.out_dir);
  const fs::path runs_dir = out / "runs", failed_dir = out / "failed";
  std::error_code ec;
  fs::create_directories(runs_dir, ec);
  fs::create_directories(failed_dir, ec);
  if (!fs::is_directory(runs_dir) || !fs::is_directory(failed_dir))
    throw InputError(options.out_dir + ": cannot create the study's output folders");
  // One runner per folder: a second one would remove the first one's runs in progress.
  const int lock_fd =
      open((out / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (lock_fd < 0)
    throw InputError((out / ".lock").string() + ": cannot open: " + std::strerror(errno));
  struct LockFile {
    int fd;
    ~LockFile() { close(fd); }
  } lock{lock_fd};
  if (flock(lock_fd, LOCK_EX | LOCK_NB) != 0)
    throw InputError(options.out_dir +
                     ": another rbpf-study is running in this folder; give each runner (each "
                     "shard) its own --out");
  mapper::WriteFileAtomic((out / "study.yaml").string(), ReadFile(study.path));

  // Leftovers of interrupted invocations: their runs were never committed.
  for (const auto& e : fs::directory_iterator(runs_dir))
    if (e.path().filename().string().rfind(".tmp.", 0) == 0) fs::remove_all(e.path(), ec);

  const std::string machine = MachineDescription();
  RunnerStatus st;
  st.total = runs.size();
  std::vector<StudyRun> pending;
  for (const auto& r : runs) {
    if (Finished(runs_dir / r.id, study, r))
      ++st.skipped;
    else
      pending.push_back(r);
  }
  std::reverse(pending.begin(), pending.end());  // pop_back takes them in study order
  const auto t0 = Clock::now();
  // The ETA estimates each pending or running run from the finished ones.
  RunWallTimes walls;
  auto estimate = [&](const StudyRun& r) { return walls.Estimate(r); };
  std::map<pid_t, Child> children;
  auto status = [&] {
    st.running = children.size();
    st.elapsed_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (st.done + st.failed > 0) {
      double work = 0.0;
      for (const auto& r : pending) work += estimate(r);
      for (const auto& [pid, c] : children)
        work += std::max(
            0.0, estimate(c.run) - std::chrono::duration<double>(Clock::now() - c.start).count());
      st.eta_s = work / jobs;
    }
    if (on_status) on_status(st);
  };
  auto last_status = Clock::now();
  const StopSignals stop_signals;
  while (!pending.empty() || !children.empty()) {
    if (g_stop) {
      for (const auto& [pid, c] : children) kill(pid, SIGTERM);
      for (const auto& [pid, c] : children) {
        waitpid(pid, nullptr, 0);
        fs::remove_all(c.tmp, ec);
      }
      children.clear();
      st.interrupted = true;
      break;
    }
    while (static_cast<int>(children.size()) < jobs && !pending.empty()) {
      StudyRun r = std::move(pending.back());
      pending.pop_back();
      const fs::path tmp = runs_dir / (".tmp." + r.id + "." + std::to_string(getpid()));
      fs::remove_all(tmp, ec);
      fs::create_directories(tmp, ec);
      if (!fs::is_directory(tmp)) throw InputError(tmp.string() + ": cannot create run folder");
      std::vector<std::string> args = r.ExploreArgs(tmp.string());
      args.insert(args.end() - 2, {"--set", "mapper.threads=" + std::to_string(threads)});
      const pid_t pid = Spawn(options.explorer, args, tmp / "log.txt");
      if (pid < 0) throw std::runtime_error("fork failed");
      children[pid] = Child{std::move(r), tmp, Clock::now()};
    }
    int wstatus = 0;
    const pid_t pid = waitpid(-1, &wstatus, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (Clock::now() - last_status > std::chrono::milliseconds(200)) {
        last_status = Clock::now();
        status();
      }
      continue;
    }
    const auto it = children.find(pid);
    if (it == children.end()) continue;
    Child c = std::move(it->second);
    children.erase(it);
    if (g_stop) {
      // The stop reached the run too (a scheduler signals the whole job): interrupted, not
      // failed; it is redone by the next invocation.
      fs::remove_all(c.tmp, ec);
      continue;
    }
    RunOutcome o;
    o.wall_s = std::chrono::duration<double>(Clock::now() - c.start).count();
    o.exit_code = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
    o.ok = o.exit_code == 0 && fs::is_regular_file(c.tmp / "summary.json");
    const fs::path final_dir = runs_dir / c.run.id;
    const fs::path failed_log = failed_dir / (c.run.id + ".log");
    if (o.ok) {
      mapper::WriteFileAtomic((c.tmp / "run.json").string(),
                              RunJson(study, c.run, o, machine, options.version));
      fs::remove_all(final_dir, ec);  // a stale run of changed parameters
      fs::rename(c.tmp, final_dir, ec);
      if (ec) throw InputError(final_dir.string() + ": cannot commit the run: " + ec.message());
      fs::remove(failed_log, ec);
      ++st.done;
    } else {
      const std::string log = ReadFile((c.tmp / "log.txt").string());
      o.message = LastLine(log);
      if (o.exit_code == 0) o.message = "exited 0 without writing summary.json";
      mapper::WriteFileAtomic(failed_log.string(), log + "\n[rbpf-study] exit code " +
                                                       std::to_string(o.exit_code) + "\n");
      fs::remove_all(c.tmp, ec);
      ++st.failed;
    }
    walls.Add(c.run, o.wall_s);
    status();
    if (on_finish) on_finish(c.run, o);
  }
  status();
  return st;
}

}  // namespace rbpf::study
