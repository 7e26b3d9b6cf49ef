// The strict layered configuration (yaml_config.cpp): defaults, then a file or text, then
// --set overrides; every error names where the value came from.
#include "mapper/yaml_config.h"

#include <gtest/gtest.h>

#include <fstream>

#include "mapper/error.h"

namespace rbpf::mapper {
namespace {

const char* kDefaults =
    "rate: 2.5\n"
    "count: 3\n"
    "name: alpha\n"
    "on: false\n"
    "seed: 1\n"
    "inner:\n"
    "  depth: 4\n"
    "  gain: 0.5\n"
    "points: []\n";

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StrictConfig, LayersOverrideInOrder) {
  StrictConfig c(kDefaults, "defaults.yaml");
  EXPECT_DOUBLE_EQ(c.GetDouble("rate"), 2.5);
  c.MergeText("rate: 3.5\ninner:\n  depth: 6\n", "user.yaml");
  c.Set("inner.depth=7");
  c.Set("name=beta");
  c.Set("on=true");
  c.Set("points=[1, 2, 3]");
  EXPECT_DOUBLE_EQ(c.GetDouble("rate"), 3.5);
  EXPECT_EQ(c.GetInt("inner.depth"), 7);
  EXPECT_DOUBLE_EQ(c.GetDouble("inner.gain"), 0.5);  // untouched keys keep their defaults
  EXPECT_EQ(c.GetString("name"), "beta");
  EXPECT_TRUE(c.GetBool("on"));
  EXPECT_EQ(c.GetNode("points").size(), 3u);
}

TEST(StrictConfig, ErrorsNameTheSourceLineAndKey) {
  StrictConfig c(kDefaults, "defaults.yaml");
  EXPECT_EQ(ErrorOf([&] { c.MergeText("rate: 1\nrat: 2\n", "user.yaml"); }),
            "user.yaml:2: unknown key 'rat' (did you mean 'rate'?)");
  EXPECT_EQ(ErrorOf([&] { c.MergeText("inner:\n  dept: 1\n", "user.yaml"); }),
            "user.yaml:2: unknown key 'inner.dept' (did you mean 'inner.depth'?)");
  EXPECT_EQ(ErrorOf([&] { c.MergeText("rate: 1\nrate: 2\n", "user.yaml"); }),
            "user.yaml:2: key 'rate' is given twice");
  EXPECT_NE(ErrorOf([&] { c.MergeText("inner: 3\n", "user.yaml"); }).find("must be a mapping"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { c.MergeText("rate: [\n", "user.yaml"); }).find("malformed YAML"),
            std::string::npos);
  EXPECT_EQ(ErrorOf([&] { c.Set("zzzzzz=1"); }), "--set zzzzzz=1: unknown key 'zzzzzz'");
  EXPECT_EQ(ErrorOf([&] { c.Set("rate"); }), "--set rate: expected KEY=VALUE");
  EXPECT_NE(ErrorOf([&] { c.Set("inner=1"); }).find("is a mapping, not a value"),
            std::string::npos);
}

TEST(StrictConfig, SetErrorsNameTheKeyAsTheUserWroteItAndSuggestTheNearest) {
  StrictConfig c(kDefaults, "defaults.yaml");
  c.SetPrefix("explore.");
  EXPECT_EQ(ErrorOf([&] { c.Set("inner.dept=3"); }),
            "--set explore.inner.dept=3: unknown key 'explore.inner.dept' (did you mean "
            "'explore.inner.depth'?)");
  EXPECT_EQ(ErrorOf([&] { c.Set("count=many"); }),
            "--set explore.count=many: key 'explore.count' must be an integer, got 'many'");
  c.Set("rate=9");
  EXPECT_EQ(ErrorOf([&] { c.GetDouble("rate", 0.0, 5.0); }),
            "--set explore.rate=9: key 'explore.rate' must be in [0, 5], got 9");
}

TEST(StrictConfig, RangesAndIntegersAreCheckedWhereTheValueWasSet) {
  StrictConfig c(kDefaults, "defaults.yaml");
  c.Set("rate=7");
  EXPECT_EQ(ErrorOf([&] { c.GetDouble("rate", 0.0, 5.0); }),
            "--set rate=7: key 'rate' must be in [0, 5], got 7");
  c.MergeText("count: 4294967297\n", "user.yaml");
  EXPECT_NE(ErrorOf([&] { c.GetInt("count"); }).find("user.yaml:1: key 'count' must be in"),
            std::string::npos);  // never wrapped to 1
  c.Set("seed=9223372036854775807");
  EXPECT_EQ(c.GetSeed("seed"), 9223372036854775807ull);
  EXPECT_NE(ErrorOf([&] { c.Set("seed=9223372036854775808"); }).find("must be an integer"),
            std::string::npos);
  c.Set("seed=-1");
  EXPECT_NE(ErrorOf([&] { c.GetSeed("seed"); }).find("must be an integer in [0, "),
            std::string::npos);
}

TEST(StrictConfig, MissingAndFolderFilesAreErrors) {
  StrictConfig c(kDefaults, "defaults.yaml");
  EXPECT_NE(ErrorOf([&] { c.MergeFile("/nonexistent/cfg.yaml"); }).find("/nonexistent/cfg.yaml"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { c.MergeFile(::testing::TempDir()); }).find("is a directory"),
            std::string::npos);
  const std::string path = ::testing::TempDir() + "/strict_config_ok.yaml";
  std::ofstream(path) << "count: 9\n";
  c.MergeFile(path);
  EXPECT_EQ(c.GetInt("count", 0, 10), 9);
  EXPECT_EQ(c.Where("count"), path + ":1: key 'count'");
}

}  // namespace
}  // namespace rbpf::mapper
