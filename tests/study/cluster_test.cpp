#include "study/cluster.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "mapper/error.h"
#include "study/runner.h"
#include "study/study_test_util.h"

namespace rbpf::study {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::StudyFile;
using testing::TempDir;
using testing::WriteText;

TEST(Cluster, ArraySpecJoinsConsecutiveTasksAndAddsTheThrottle) {
  EXPECT_EQ(ArraySpec({5, 1, 2, 3, 7, 8}, 2), "1-3,5,7-8%2");
  EXPECT_EQ(ArraySpec({4}, 0), "4");
  EXPECT_EQ(ArraySpec({2, 2, 1}, 0), "1-2");
  EXPECT_EQ(ArraySpec({1, 3, 5}, 0), "1,3,5");
}

TEST(Cluster, ParseJobIdReadsWhatSbatchParsablePrints) {
  EXPECT_EQ(ParseJobId("1234\n"), "1234");
  EXPECT_EQ(ParseJobId("77;cluster\n"), "77");
  EXPECT_EQ(ParseJobId("Submitted batch job 5\n"), "");
  EXPECT_EQ(ParseJobId(""), "");
  EXPECT_EQ(ParseJobId("12x\n"), "");
}

TEST(Cluster, ShellQuoteIsOneWordForBash) {
  for (const std::string s : {"plain", "it's", "a b  c", "$HOME `x` \"q\" \\ ;|&", ""}) {
    const CommandResult r = RunCommand({"bash", "-c", "printf %s " + ShellQuote(s)});
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_EQ(r.out, s);
  }
}

TEST(Cluster, RunCommandGivesExitCodeAndBothStreams) {
  const CommandResult r = RunCommand({"bash", "-c", "echo out; echo err >&2; exit 3"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, "out\n");
  EXPECT_EQ(r.err, "err\n");
  EXPECT_EQ(RunCommand({"no-such-program-rbpf"}).exit_code, 127);
  // More than a pipe holds on both streams at once does not block.
  const CommandResult big =
      RunCommand({"bash", "-c", "head -c 200000 /dev/zero; head -c 200000 /dev/zero >&2"});
  EXPECT_EQ(big.out.size(), 200000u);
  EXPECT_EQ(big.err.size(), 200000u);
  EXPECT_TRUE(OnPath("bash"));
  EXPECT_FALSE(OnPath("no-such-program-rbpf"));
}

SubmitRecord Record() {
  SubmitRecord r;
  r.name = "smoke";
  r.study = "/data/studies/smoke.yaml";
  r.tool = "/opt/rbpf/build/apps/rbpf-study";
  r.shards = 4;
  r.slurm.cpus = 3;
  r.slurm.time = "1-00:00:00";
  r.slurm.partition = "short";
  r.slurm.mem = "8G";
  r.slurm.account = "lab";
  r.slurm.qos = "normal";
  r.slurm.throttle = 2;
  r.slurm.report = false;
  r.submissions.push_back({"101", {1, 2, 3, 4}, "102", "2026-12-21T10:00:00Z"});
  r.submissions.push_back({"110", {2}, "", "2026-12-21T11:00:00Z"});
  return r;
}

TEST(Cluster, SubmitRecordRoundTripsAndABrokenOneIsAnInputError) {
  const fs::path dir = TempDir("record");
  EXPECT_FALSE(IsSubmitFolder(dir.string()));
  EXPECT_THROW(ReadSubmitRecord(dir.string()), mapper::InputError);
  const SubmitRecord r = Record();
  WriteSubmitRecord(dir.string(), r);
  EXPECT_TRUE(IsSubmitFolder(dir.string()));
  const SubmitRecord b = ReadSubmitRecord(dir.string());
  EXPECT_EQ(b.name, r.name);
  EXPECT_EQ(b.study, r.study);
  EXPECT_EQ(b.tool, r.tool);
  EXPECT_EQ(b.shards, 4);
  EXPECT_EQ(b.slurm.cpus, 3);
  EXPECT_EQ(b.slurm.time, r.slurm.time);
  EXPECT_EQ(b.slurm.partition, "short");
  EXPECT_EQ(b.slurm.mem, "8G");
  EXPECT_EQ(b.slurm.account, "lab");
  EXPECT_EQ(b.slurm.qos, "normal");
  EXPECT_EQ(b.slurm.throttle, 2);
  EXPECT_FALSE(b.slurm.report);
  ASSERT_EQ(b.submissions.size(), 2u);
  EXPECT_EQ(b.submissions[1].array_job, "110");
  EXPECT_EQ(b.submissions[1].shards, std::vector<int>{2});
  EXPECT_EQ(b.submissions[0].report_job, "102");

  const std::string text = ReadText(dir / kSubmitRecord);
  auto broken = [&](const std::string& from, const std::string& to, const std::string& what) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    WriteText(dir / kSubmitRecord, t);
    try {
      ReadSubmitRecord(dir.string());
      ADD_FAILURE() << "no error for " << what;
    } catch (const mapper::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("submit.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  broken("\"shards\": 4", "\"shard\": 4", "shards");
  broken("[2]", "[9]", "shard 9 of 4");
  broken("\"cpus\": 3", "\"cpus\": \"3\"", "cpus");
  broken("{", "[", "malformed JSON");
}

TEST(Cluster, ShardFoldersAreTheShardKFoldersByNumber) {
  const fs::path dir = TempDir("shard_folders");
  for (const char* d : {"shard1", "shard10", "shard2", "shard0", "shardx", "shard01", "other"})
    fs::create_directories(dir / d);
  WriteText(dir / "shard3", "a file");
  const std::vector<std::string> got = ShardFolders(dir.string());
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(fs::path(got[0]).filename(), "shard1");
  EXPECT_EQ(fs::path(got[1]).filename(), "shard2");
  EXPECT_EQ(fs::path(got[2]).filename(), "shard10");
  EXPECT_TRUE(ShardFolders((dir / "other").string()).empty());
}

TEST(Cluster, SbatchArgumentsCarryEveryOption) {
  const SubmitRecord r = Record();
  const std::vector<std::string> a = ArrayArgs(r, "/scratch/s", {1, 3, 4});
  const std::vector<std::string> want = {"--parsable",
                                         "--job-name=rbpf-study-smoke",
                                         "--array=1,3-4%2",
                                         "--cpus-per-task=3",
                                         "--output=/scratch/s/logs/shard%a.job%A.log",
                                         "--time=1-00:00:00",
                                         "--partition=short",
                                         "--account=lab",
                                         "--qos=normal",
                                         "--mem=8G"};
  EXPECT_EQ(a, want);
  const std::vector<std::string> rep = ReportArgs(r, "/scratch/s", "101");
  EXPECT_NE(std::find(rep.begin(), rep.end(), "--dependency=afterok:101"), rep.end());
  EXPECT_NE(std::find(rep.begin(), rep.end(), "--kill-on-invalid-dep=yes"), rep.end());
  // After a resumption while older tasks still run: and after those arrays ended at all.
  const std::vector<std::string> both = ReportArgs(r, "/scratch/s", "110", {"101", "105"});
  EXPECT_NE(std::find(both.begin(), both.end(), "--dependency=afterok:110,afterany:101:105"),
            both.end());
  // The report alone (every shard finished, the report job did not run): no dependency.
  const std::vector<std::string> alone = ReportArgs(r, "/scratch/s", "");
  EXPECT_TRUE(std::none_of(alone.begin(), alone.end(), [](const std::string& x) {
    return x.rfind("--dependency", 0) == 0 || x.rfind("--kill-on-invalid-dep", 0) == 0;
  }));
  SubmitRecord plain;
  plain.name = "p";
  plain.shards = 2;
  const std::vector<std::string> p = ArrayArgs(plain, "/s", {1, 2});
  EXPECT_EQ(p.size(), 6u);  // no partition, account, qos or mem when not given
}

// The job script run as Slurm would run task 2, against stand-ins for the tool.
TEST(Cluster, JobScriptChecksTheNodeThenRunsItsShard) {
  const fs::path dir = TempDir("job_script");
  SubmitRecord r = Record();
  r.shards = 3;
  r.study = (dir / "my study.yaml").string();  // a space: the script quotes its paths
  r.tool = (dir / "no-such-tool").string();
  WriteText(r.study, "name: x\n");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  WriteText(dir / "job.sh", JobScript(r, out.string()));
  auto task = [&](const std::string& id) {
    return RunCommand({"env", "SLURM_ARRAY_TASK_ID=" + id, "SLURM_CPUS_PER_TASK=3", "bash",
                       (dir / "job.sh").string()});
  };
  CommandResult res = task("2");
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_NE(res.err.find("no-such-tool: not found or not executable on this node"),
            std::string::npos)
      << res.err;

  // A tool that cannot start on the node (a missing library, say) is caught by --version.
  r.tool = (dir / "broken-tool").string();
  WriteText(r.tool, "#!/bin/sh\necho 'error while loading shared libraries' >&2\nexit 127\n");
  fs::permissions(r.tool, fs::perms::owner_all);
  WriteText(dir / "job.sh", JobScript(r, out.string()));
  res = task("2");
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_NE(res.err.find("cannot run on this node: error while loading shared libraries"),
            std::string::npos)
      << res.err;

  // A tool that runs: its arguments, and exit code 1 (failed runs) ends the task 0.
  r.tool = (dir / "fake-tool").string();
  WriteText(r.tool,
            "#!/bin/sh\n[ \"$1\" = --version ] && { echo 'rbpf-study 0'; exit 0; }\n"
            "printf '%s\\n' \"$@\" > \"$(dirname \"$0\")/args.txt\"\nexit ${FAKE_RC:-0}\n");
  fs::permissions(r.tool, fs::perms::owner_all);
  WriteText(dir / "job.sh", JobScript(r, out.string()));
  res = task("2");
  EXPECT_EQ(res.exit_code, 0) << res.err;
  EXPECT_EQ(ReadText(dir / "args.txt"), "run\n" + r.study + "\n--shard\n2/3\n--jobs\n3\n--out\n" +
                                            (out / "shard2").string() + "\n");
  for (const auto& [rc, want] :
       std::vector<std::pair<std::string, int>>{{"1", 0}, {"2", 2}, {"130", 130}}) {
    res = RunCommand(
        {"env", "SLURM_ARRAY_TASK_ID=1", "FAKE_RC=" + rc, "bash", (dir / "job.sh").string()});
    EXPECT_EQ(res.exit_code, want) << "runner exit " << rc;
  }
  // Not a writable study folder on this node.
  WriteText(dir / "job.sh", JobScript(r, (dir / "missing").string()));
  res = task("1");
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_NE(res.err.find("not a writable folder on this node"), std::string::npos) << res.err;
  // Not run as an array task.
  res = RunCommand({"env", "-u", "SLURM_ARRAY_TASK_ID", "bash", (dir / "job.sh").string()});
  EXPECT_NE(res.exit_code, 0);
}

// A run folder as the runner commits it.
void FinishedRun(const fs::path& runs, const Study& s, const StudyRun& run, double wall_s,
                 const std::string& fingerprint) {
  const fs::path d = runs / run.id;
  fs::create_directories(d);
  RunOutcome o;
  o.ok = true;
  o.wall_s = wall_s;
  std::string json = RunJson(s, run, o, "m", "v");
  if (fingerprint != RunFingerprint(run))
    json.replace(json.find(RunFingerprint(run)), RunFingerprint(run).size(), fingerprint);
  WriteText(d / "run.json", json);
  WriteText(d / "summary.json", "{}\n");
}

TEST(Cluster, ProgressCountsEachShardsRunsFromItsFolder) {
  const fs::path dir = TempDir("progress");
  const Study s = LoadStudy(StudyFile(
      dir, "name: p\nworlds: [tiny, unreachable]\nstrategies: [frontier, ig-map]\nseeds: [1]\n"));
  ASSERT_EQ(s.runs.size(), 4u);  // tiny.frontier, tiny.ig-map, unreachable.frontier, ...ig-map
  const std::vector<StudyRun> one = ShardOf(s.runs, 1, 2), two = ShardOf(s.runs, 2, 2);
  // Shard 1: one run done (10 s), one in progress. Shard 2: one failed, one done with other
  // parameters (a stale run: not done).
  FinishedRun(dir / "out/shard1/runs", s, one[0], 10.0, RunFingerprint(one[0]));
  fs::create_directories(dir / "out/shard1/runs" / (".tmp." + one[1].id + ".4242"));
  fs::create_directories(dir / "out/shard2/failed");
  WriteText(dir / "out/shard2/failed" / (two[0].id + ".log"), "boom\n");
  FinishedRun(dir / "out/shard2/runs", s, two[1], 99.0, "old parameters");

  const FolderProgress p = ReadProgress(s, 2, (dir / "out").string());
  ASSERT_EQ(p.shards.size(), 2u);
  EXPECT_EQ(p.shards[0].runs, 2u);
  EXPECT_EQ(p.shards[0].done, 1u);
  EXPECT_EQ(p.shards[0].running, 1u);
  EXPECT_EQ(p.shards[0].pending(), 0u);
  EXPECT_FALSE(p.shards[0].finished());
  EXPECT_EQ(p.shards[1].done, 0u);
  EXPECT_EQ(p.shards[1].failed, 1u);
  EXPECT_EQ(p.shards[1].pending(), 1u);
  // Three runs left; only one finished run (10 s) to estimate them by.
  EXPECT_DOUBLE_EQ(p.remaining_s, 30.0);
  // Nothing finished: no estimate.
  EXPECT_TRUE(std::isnan(ReadProgress(s, 2, (dir / "nothing").string()).remaining_s));
}

TEST(Cluster, TaskStatesOfUnknownJobsAreAbsent) {
  // Without Slurm here (or with jobs it never heard of) no task has a state.
  SubmitRecord r = Record();
  r.submissions = {{"999999999", {1, 2}, "999999998", ""}};
  std::string report = "stale";
  EXPECT_TRUE(TaskStates(r, &report).empty());
  EXPECT_EQ(report, "");
  EXPECT_TRUE(IsActive("PENDING"));
  EXPECT_TRUE(IsActive("COMPLETING"));
  EXPECT_FALSE(IsActive("CANCELLED"));
  EXPECT_FALSE(IsActive("TIMEOUT"));
  EXPECT_FALSE(IsActive(""));
}

}  // namespace
}  // namespace rbpf::study
