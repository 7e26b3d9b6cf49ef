#include "mapper/options.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>

#include "mapper/error.h"
#include "mapper/settings.h"

namespace rbpf::mapper {
namespace {

std::string Message(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  // One file per test: ctest runs the tests of this file in parallel processes.
  const std::string path = ::testing::TempDir() + "/" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() +
                           "_cfg.yaml";
  std::ofstream(path) << yaml;
  try {
    LoadMapperOptions(path, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Options, DefaultsLoadAndValidate) {
  const MapperOptions o = LoadMapperOptions("", {});
  EXPECT_EQ(o.particles, 30);
  EXPECT_DOUBLE_EQ(o.delta_m, 0.05);
  EXPECT_DOUBLE_EQ(o.resample_threshold, 0.5);
  EXPECT_EQ(o.proposal.samples, 27);
  EXPECT_FALSE(o.laser_offset_m.has_value());
  EXPECT_EQ(o.odometry_correction.iterations, o.iterations);  // both GMapping's 5
}

TEST(Options, FileAndSetOverride) {
  const std::string path = ::testing::TempDir() + "/ok.yaml";
  std::ofstream(path) << "particles: 12\nproposal:\n  samples: 40\nlaserOffset: -0.04\n";
  const MapperOptions o = LoadMapperOptions(path, {"maxRange=49.9", "proposal.xyRange=0.05"});
  EXPECT_EQ(o.particles, 12);
  EXPECT_EQ(o.proposal.samples, 40);
  EXPECT_DOUBLE_EQ(o.max_range_m, 49.9);
  EXPECT_DOUBLE_EQ(o.proposal.xy_range_m, 0.05);
  EXPECT_DOUBLE_EQ(*o.laser_offset_m, -0.04);
}

TEST(Options, UnknownKeysAreErrorsWithTheirPath) {
  EXPECT_NE(Message("particlez: 3\n").find("cfg.yaml:1: unknown key 'particlez'"),
            std::string::npos);
  EXPECT_NE(Message("proposal:\n  sample: 3\n").find(":2: unknown key 'proposal.sample'"),
            std::string::npos);
  EXPECT_NE(Message("", {"nope=1"}).find("unknown key 'nope'"), std::string::npos);
}

TEST(Options, TypeAndRangeErrors) {
  EXPECT_NE(Message("particles: many\n").find("key 'particles' must be an integer"),
            std::string::npos);
  EXPECT_NE(Message("delta: -1\n").find("'delta'"), std::string::npos);
  EXPECT_NE(Message("proposal: 3\n").find("must be a mapping"), std::string::npos);
  EXPECT_NE(Message("beamAngles: sideways\n").find("beamAngles"), std::string::npos);
  EXPECT_NE(Message("trajectoryEstimate: best\n").find("'trajectoryEstimate' must be 'mean' or"),
            std::string::npos);
  EXPECT_NE(Message("particles: [1, 2\n").find("malformed YAML"), std::string::npos);
  EXPECT_NE(Message("", {"maxUrange=100"}).find("maxUrange"), std::string::npos);
  EXPECT_NE(Message("", {"odometryCorrection.iterations=-1"})
                .find("'odometryCorrection.iterations' must be in [0, 30]"),
            std::string::npos);
  EXPECT_NE(Message("", {"odometryCalibration.window=0"})
                .find("'odometryCalibration.window' must be in (0, 1e6] m"),
            std::string::npos);
  EXPECT_NE(Message("odometryCalibration: {enabled: maybe}\n").find("odometryCalibration.enabled"),
            std::string::npos);
  EXPECT_NE(
      Message("", {"drift.reentryRadius=0"}).find("'drift.reentryRadius' must be in (0, 100] m"),
      std::string::npos);
  EXPECT_NE(Message("", {"drift.xy=-0.1"}).find("'drift.xy' must be in [0, 10]"),
            std::string::npos);
  EXPECT_NE(Message("drift: {rate: 1}\n").find("unknown key 'drift.rate'"), std::string::npos);
  EXPECT_NE(Message("", {"particles"}).find("expected KEY=VALUE"), std::string::npos);
  EXPECT_EQ(Message("# only a comment\n"), "");
}

TEST(Options, EveryNumberHasABoundedRange) {
  // Values of the right type that would crash, hang or exhaust memory (the reliability review).
  for (const char* kv :
       {"srt=1e10", "srr=1e7", "lstep=1e300", "astep=10", "proposal.xyRange=1e300",
        "proposal.thetaRange=7", "octomapHeight=1e300", "maxRange=1e9", "maxUrange=500",
        "sigma=1e9", "ogain=1e9", "particles=100001", "maxOdometryStep=0"}) {
    const std::string key = std::string(kv).substr(0, std::string(kv).find('='));
    EXPECT_NE(Message("", {kv}).find("'" + key + "' must be in"), std::string::npos) << kv;
  }
}

TEST(Options, IntegersAreNeverWrapped) {
  EXPECT_NE(Message("", {"particles=4294967297"}).find("key 'particles' must be in"),
            std::string::npos);
  EXPECT_NE(Message("", {"threads=99999999999999999999"}).find("key 'threads' must be"),
            std::string::npos);
  EXPECT_EQ(LoadMapperOptions("", {"seed=4294967296"}).seed, 4294967296ull);
  EXPECT_EQ(LoadMapperOptions("", {"seed=9223372036854775807"}).seed, 9223372036854775807ull);
  EXPECT_NE(Message("", {"seed=9223372036854775808"}).find("key 'seed' must be"),
            std::string::npos);
  EXPECT_NE(Message("", {"seed=-1"}).find("key 'seed' must be"), std::string::npos);
}

TEST(Options, EmptyAndDuplicateKeysAreErrors) {
  EXPECT_NE(Message("\"\": 3\n").find(":1: invalid key ''"), std::string::npos);
  EXPECT_NE(Message("particles: 3\nparticles: 5\n").find(":2: key 'particles' is given twice"),
            std::string::npos);
  EXPECT_NE(Message("proposal:\n  samples: 9\n  samples: 11\n")
                .find(":3: key 'proposal.samples' is given twice"),
            std::string::npos);
}

TEST(Options, MissingConfigFile) {
  EXPECT_THROW(LoadMapperOptions("/nonexistent/config.yaml", {}), InputError);
}

// MapperOptions declares its defaults in mapper/config/default.yaml; the few fields that carry an
// in-struct default too must agree with it.
TEST(Options, TheStructsOwnDefaultsAreTheYamlDefaults) {
  const MapperOptions y = LoadMapperOptions("", {});
  const MapperOptions s{};
  EXPECT_DOUBLE_EQ(y.range_margin_m, s.range_margin_m);
  EXPECT_DOUBLE_EQ(y.odometry_correction.surface_gap, s.odometry_correction.surface_gap);
  EXPECT_EQ(y.odometry_correction.iterations, s.odometry_correction.iterations);
  EXPECT_DOUBLE_EQ(y.max_odometry_step_m, s.max_odometry_step_m);
  EXPECT_EQ(y.trajectory_estimate, s.trajectory_estimate);
}

// The settings table declares every key of mapper/config/default.yaml, and only those: a key
// the file gains is loaded, or this fails.
TEST(Options, TheTableDeclaresEveryKeyOfTheDefaults) {
  std::vector<std::string> declared = MapperSettings().Keys(),
                           in_yaml = YamlLeafKeys(YAML::Load(DefaultMapperConfigYaml()));
  std::sort(declared.begin(), declared.end());
  std::sort(in_yaml.begin(), in_yaml.end());
  EXPECT_EQ(declared, in_yaml);
  // Loading the defaults twice gives the same options, key by key.
  EXPECT_TRUE(
      MapperSettings().Differences(LoadMapperOptions("", {}), LoadMapperOptions("", {})).empty());
  EXPECT_EQ(MapperSettings().Differences(LoadMapperOptions("", {"particles=7"}),
                                         LoadMapperOptions("", {})),
            std::vector<std::string>{"particles"});
}

}  // namespace
}  // namespace rbpf::mapper
