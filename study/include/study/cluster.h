#pragma once
// A study on a Slurm cluster: one job array whose task K runs shard K/N of the study into
// DIR/shardK/ (the local runner's folder layout, so resuming, failed runs and the report work
// as they do on one machine), a report job after it, and what DIR/submit.json records of them.

#include <map>
#include <string>
#include <vector>

#include "study/study.h"

namespace rbpf::study {

// sbatch's options of a submission.
struct SlurmOptions {
  int cpus = 2;                  // --cpus-per-task; a task runs that many runs at a time
  std::string time = "4:00:00";  // --time: one task's wall-time limit
  std::string partition, mem, account, qos;  // "" = the cluster's default
  int throttle = 0;    // --array=...%K: at most K tasks at a time (0 = no limit)
  bool report = true;  // a report job after the array (--dependency=afterok)
};

// One sbatch of the array (the first submission or a resumption) and its report job.
struct Submission {
  std::string array_job;    // Slurm job id of the array
  std::vector<int> shards;  // the array's task ids = shard numbers
  std::string report_job;   // "" = none
  std::string time;         // when it was submitted (UTC, ISO 8601)
};

// DIR/submit.json.
struct SubmitRecord {
  std::string name;   // the study's name (the jobs' names)
  std::string study;  // the study file (absolute)
  std::string tool;   // the rbpf-study every task runs (absolute; the same path on every node)
  int shards = 0;     // N
  SlurmOptions slurm;
  std::vector<Submission> submissions;  // oldest first
};

inline constexpr const char* kSubmitRecord = "submit.json";

// Whether DIR holds a submit.json.
bool IsSubmitFolder(const std::string& dir);
// Reads DIR/submit.json; InputError naming the file and what is wrong.
SubmitRecord ReadSubmitRecord(const std::string& dir);
// Writes DIR/submit.json atomically.
void WriteSubmitRecord(const std::string& dir, const SubmitRecord& record);

// The shard folders of a sharded study folder (DIR/shard1, DIR/shard2, ... that exist, by
// number): a submit folder or the folder GNU parallel's shards wrote (scripts/study-parallel.sh).
// Empty when DIR has none.
std::vector<std::string> ShardFolders(const std::string& dir);

// sbatch's --array value of the given task ids: runs of consecutive ids as ranges, then the
// throttle: {1,2,3,5,7,8}, 2 -> "1-3,5,7-8%2".
std::string ArraySpec(std::vector<int> ids, int throttle);
// The job id sbatch --parsable printed ("1234" or "1234;cluster", a newline after it); "" when
// there is none.
std::string ParseJobId(const std::string& sbatch_output);
// `text` as one word for bash: single-quoted, a quote written '\''.
std::string ShellQuote(const std::string& text);

// The array's job script: every node checks first that it can run the tool, read the study and
// write DIR (one clear line and exit code 2 otherwise), then runs shard $SLURM_ARRAY_TASK_ID/N
// into DIR/shardK with --cpus runs at a time. Exit code 1 of the runner (some runs failed: kept
// in DIR/shardK/failed/ with their logs, the shard went on) ends the task 0, so that the report
// job still runs; 2 (bad input) and 130 (stopped) stay.
std::string JobScript(const SubmitRecord& record, const std::string& dir);
// The report job's script: rbpf-study report DIR --out DIR/report.
std::string ReportScript(const SubmitRecord& record, const std::string& dir);
// sbatch's options (before the script) for the array of the given shards and for the report
// job after array `array_job` ended well (at once when "") and after the arrays `also_after`
// ended at all (older arrays whose tasks are still queued when some shards are resubmitted).
std::vector<std::string> ArrayArgs(const SubmitRecord& record, const std::string& dir,
                                   const std::vector<int>& shards);
std::vector<std::string> ReportArgs(const SubmitRecord& record, const std::string& dir,
                                    const std::string& array_job,
                                    const std::vector<std::string>& also_after = {});

// What a shard's folder says about its runs.
struct ShardProgress {
  int shard = 0;
  size_t runs = 0;     // runs of the shard
  size_t done = 0;     // finished with the study's current parameters
  size_t failed = 0;   // DIR/shardK/failed/<id>.log and not done
  size_t running = 0;  // a temporary folder of a runner in progress
  size_t pending() const { return runs - done - failed - running; }
  bool finished() const { return done == runs; }
};

// The runs of each shard of `study` in N shards, counted from DIR/shard*/, and the estimated
// wall time of the runs not done (mean wall time of the finished runs of the same world and
// label, else of the world, else of all; NaN when no run has finished).
struct FolderProgress {
  std::vector<ShardProgress> shards;  // shard K at index K-1
  double remaining_s = 0.0;
};
FolderProgress ReadProgress(const Study& study, int shards, const std::string& dir);

// A command's exit code and output (argv[0] looked up on the PATH; no shell). Exit code 127
// when it cannot be started.
struct CommandResult {
  int exit_code = 127;
  std::string out, err;
};
CommandResult RunCommand(const std::vector<std::string>& argv);
// Whether `program` is on the PATH.
bool OnPath(const std::string& program);

// Slurm's states of the tasks of a record's jobs: shard -> state of its latest submission's
// task ("PENDING", "RUNNING", "COMPLETING", ... from squeue; "COMPLETED", "CANCELLED",
// "TIMEOUT", "FAILED", ... from sacct where accounting exists). A task neither knows is absent.
// `report_state` gets the latest report job's state ("" when unknown). `error` gets squeue's
// message when it failed for another reason than a job it no longer knows (the controller did
// not answer, say): then the absent states mean nothing.
std::map<int, std::string> TaskStates(const SubmitRecord& record, std::string* report_state,
                                      std::string* error = nullptr);
// Whether a state is a job still in Slurm's hands (pending, running, completing, ...).
bool IsActive(const std::string& state);

}  // namespace rbpf::study
