// The exploration loop (exploration_run.cpp): the recorded log replays, bad options are input
// errors.
#include "loop/exploration_run.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "mapper/carmen_log.h"
#include "mapper/error.h"
#include "mapper/options.h"
#include "sim/sim_test_util.h"
#include "sim/world.h"

namespace rbpf::exploration {
namespace {

using loop::ExplorationResult;
using loop::ExplorationRun;

// --log records what the mapper was given: replaying log.clf in a fresh filter with the run's
// options and seed gives the run's filter again (the ranges are written to 1 mm, the poses to
// 1 um; on `tiny` that moves the final pose by less than a centimetre).
TEST(Explorer, TheRecordedLogReplaysToTheSameFilter) {
  const std::string worlds = std::string(RBPF_SOURCE_DIR) + "/worlds";
  const sim::World world = sim::LoadWorld(worlds + "/tiny/world.yaml", {});
  mapper::MapperOptions mo = LoadExplorationMapperOptions("", {"particles=10"});
  const ExplorerOptions eo = LoadExplorerOptions("", {"maxTime=120", "strategy=frontier"});
  ExplorationRun run(world, mo, eo, 3);
  run.RecordLog({"test"});
  const ExplorationResult r = run.Run();
  const std::string dir = sim::testing::TempDir("log");
  run.Write(dir, r);
  mo.seed = 3;
  mapper::RbpfSlam replay(mo);
  mapper::CarmenReader reader(dir + "/log.clf", {mo.beam_angles, std::nullopt, true});
  std::size_t scans = 0;
  while (auto scan = reader.Next()) {
    replay.AddScan(*scan);
    ++scans;
  }
  EXPECT_EQ(reader.malformed(), 0u);
  EXPECT_GT(scans, 50u);  // a whole exploration of tiny, not a few scans
  EXPECT_EQ(replay.stats().updates, run.slam().stats().updates);
  const Pose2 a = replay.best().pose, b = run.slam().best().pose;
  EXPECT_NEAR(a.x, b.x, 0.01);
  EXPECT_NEAR(a.y, b.y, 0.01);
  EXPECT_NEAR(a.theta, b.theta, 0.005);

  // trajectory.tum and truth.tum: one pose per update each, and aligned they give the run's ATE.
  auto read_tum = [](const std::string& path) {
    std::vector<Pose2> poses;
    std::FILE* f = std::fopen(path.c_str(), "r");
    EXPECT_NE(f, nullptr) << path;
    if (!f) return poses;
    char line[256];
    while (std::fgets(line, sizeof line, f)) {
      double t, x, y, z, qx, qy, qz, qw;
      if (line[0] == '#') continue;
      EXPECT_EQ(
          std::sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %lf", &t, &x, &y, &z, &qx, &qy, &qz, &qw),
          8)
          << line;
      EXPECT_NEAR(qz * qz + qw * qw, 1.0, 1e-6);
      poses.push_back({x, y, 2.0 * std::atan2(qz, qw)});
    }
    std::fclose(f);
    return poses;
  };
  const std::vector<Pose2> est = read_tum(dir + "/trajectory.tum");
  const std::vector<Pose2> truth = read_tum(dir + "/truth.tum");
  ASSERT_EQ(est.size(), truth.size());
  EXPECT_EQ(est.size(), run.slam().stats().updates);
  EXPECT_NEAR(sim::EvaluateTrajectory(truth, est).ate_rmse_m, r.ate_rmse_m, 1e-5);
}

TEST(Explorer, BadOptionsAreInputErrors) {
  EXPECT_THROW(LoadExplorerOptions("", {"strategy=magic"}), mapper::InputError);
  EXPECT_THROW(LoadExplorerOptions("", {"nosuch=1"}), mapper::InputError);
  EXPECT_THROW(LoadExplorerOptions("", {"maxDistance=-1"}), mapper::InputError);
}

// The struct defaults of ExplorerOptions are exploration/config/default.yaml's: a robot's program
// that fills the options itself gets what rbpf-explore loads. The settings table declares every
// key of the file, and only those.
TEST(Explorer, StructDefaultsAreTheYamlDefaults) {
  const mapper::SettingsTable<ExplorerOptions>& table = ExplorerSettings();
  const std::vector<std::string> differ =
      table.Differences(LoadExplorerOptions("", {}), ExplorerOptions{});
  EXPECT_TRUE(differ.empty()) << ::testing::PrintToString(differ);
  std::vector<std::string> declared = table.Keys(),
                           in_yaml = mapper::YamlLeafKeys(YAML::Load(DefaultExplorerYaml()));
  std::sort(declared.begin(), declared.end());
  std::sort(in_yaml.begin(), in_yaml.end());
  EXPECT_EQ(declared, in_yaml);
}

// A struct filled by a program is checked against the same ranges as the file's values.
TEST(Explorer, CheckNamesTheFirstSettingOutOfRange) {
  ExplorerOptions o;
  EXPECT_EQ(ExplorerSettings().Check(o), "");
  o.ig.beams = 0;
  EXPECT_EQ(ExplorerSettings().Check(o), "ig.beams: 0 is outside [1, 10000]");
  o = ExplorerOptions{};
  o.view_margin_rad = M_PI;  // 180 degrees: the bound
  EXPECT_EQ(ExplorerSettings().Check(o), "");
  o.strategy = "magic";
  EXPECT_NE(ExplorerSettings().Check(o).find("strategy: unknown strategy 'magic'"),
            std::string::npos);
  EXPECT_EQ(ExplorerSettings().Range("maxDistance"), "[1e-09, 1e+06]");
}

// A run whose stop flag is set ends `interrupted` at once, and its outputs can still be written.
TEST(Explorer, TheStopFlagEndsTheRunInterrupted) {
  const sim::World world =
      sim::LoadWorld(std::string(RBPF_SOURCE_DIR) + "/worlds/tiny/world.yaml", {});
  const mapper::MapperOptions mo = LoadExplorationMapperOptions("", {"particles=5"});
  const ExplorerOptions eo = LoadExplorerOptions("", {"strategy=frontier"});
  ExplorationRun run(world, mo, eo, 1);
  std::atomic<bool> stop{true};
  run.SetStopFlag(&stop);
  const ExplorationResult r = run.Run();
  EXPECT_EQ(r.termination, Termination::kInterrupted);
  EXPECT_STREQ(ToString(r.termination), "interrupted");
  EXPECT_DOUBLE_EQ(r.distance_m, 0.0);
  const std::string dir = sim::testing::TempDir("interrupted");
  run.Write(dir, r);
  std::ifstream summary(dir + "/summary.json");
  std::string text((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"termination\": \"interrupted\""), std::string::npos);
}

}  // namespace
}  // namespace rbpf::exploration
