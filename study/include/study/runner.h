#pragma once

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "mapper/text.h"
#include "study/study.h"

namespace rbpf::study {

struct RunnerOptions {
  std::string out_dir;  // the study's output folder: OUT/runs/<id>/ per finished run
  int jobs = 0;         // parallel rbpf-explore processes (0 = UsableCores())
  int threads = 0;  // mapper threads per run (0 = max(1, UsableCores() / jobs)); the output does
                    // not depend on it
  std::string explorer;  // the rbpf-explore executable
  std::string version;   // recorded in each run.json
};

// Wall times of finished runs, by world x label and by world: a run's expected wall time is the
// mean of the most specific group it has (worlds differ by 100x), else the mean of all. The
// runner's ETA and `status` of a submitted study use it.
class RunWallTimes {
 public:
  void Add(const StudyRun& run, double wall_s);
  bool empty() const { return count_ == 0; }
  // NaN when empty.
  double Estimate(const StudyRun& run) const;

 private:
  std::map<std::string, std::pair<double, int>> by_;
  double sum_ = 0.0;
  int count_ = 0;
};

// What the runner is doing (for a progress display).
struct RunnerStatus {
  size_t total = 0;    // runs of this invocation (after sharding)
  size_t skipped = 0;  // already finished by an earlier invocation
  size_t done = 0;     // finished now
  size_t failed = 0;   // exited non-zero or wrote no summary.json
  size_t running = 0;
  double elapsed_s = 0.0;
  double eta_s = -1.0;       // -1: unknown yet
  bool interrupted = false;  // SIGINT or SIGTERM arrived: running runs were stopped and removed
};

// One run's end: `ok` false when it failed (its log is kept as OUT/failed/<id>.log).
struct RunOutcome {
  bool ok = false;
  int exit_code = 0;  // the process's exit code, or 128 + signal
  double wall_s = 0.0;
  std::string message;  // the last line of its log when it failed
};

// Runs the study's runs, `jobs` at a time, each as its own rbpf-explore process writing into
// OUT/runs/.tmp.<id>.<pid>/ and renamed to OUT/runs/<id>/ once it has exited 0 and run.json (the
// study parameters, machine and version) is written: a folder named after a run is a finished
// run. Resumable: runs whose folder exists with the same parameters are skipped; temporary
// folders of interrupted invocations are removed and their runs redone; failed runs are redone;
// a finished run whose parameters changed in the study file is redone. Children die with the
// runner (PR_SET_PDEATHSIG). On SIGINT or SIGTERM (Ctrl-C, a scheduler's time limit) the runner
// stops its running children, removes their temporary folders and returns `interrupted`.
// `on_status` is called about 5 times a second and after every run, `on_finish` after every run.
// Throws mapper::InputError when OUT cannot be written or the explorer is not executable.
RunnerStatus RunStudy(const Study& study, const std::vector<StudyRun>& runs,
                      const RunnerOptions& options,
                      const std::function<void(const RunnerStatus&)>& on_status,
                      const std::function<void(const StudyRun&, const RunOutcome&)>& on_finish);

// The cores this process may run on (its CPU affinity: what a scheduler such as Slurm gave it,
// else the machine's).
int UsableCores();

// "<cpu model>, <n> cores, <OS>" of this machine (no host name, no paths).
std::string MachineDescription();

// The run.json text of a run (one JSON object; `wall_s` and `exit_code` of the finished run).
std::string RunJson(const Study& study, const StudyRun& run, const RunOutcome& outcome,
                    const std::string& machine, const std::string& version);
// The parameter fingerprint stored in run.json and compared on resume.
std::string RunFingerprint(const StudyRun& run);

// JSON string literal of s (quotes, backslashes and control characters escaped).
using mapper::JsonString;

}  // namespace rbpf::study
