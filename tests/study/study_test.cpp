#include "study/study.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <set>

#include "mapper/error.h"
#include "study/study_test_util.h"

namespace rbpf::study {
namespace {

using testing::StudyFile;
using testing::TempDir;

TEST(LoadStudy, MatrixInStudyOrderWithVariantsAndBudgets) {
  const auto dir = TempDir("load");
  const Study s = LoadStudy(StudyFile(dir, R"(
name: t
worlds: [tiny, {name: unreachable, maxDistance: 50, set: [laser.noise=0.02]}]
strategies:
  - frontier
  - {label: ig-a20, strategy: ig, set: [explore.ig.alpha=20, mapper.particles=5]}
seeds: [3, 5-6]
maxDistance: 100
set: [mapper.particles=10]
)"));
  EXPECT_EQ(s.name, "t");
  ASSERT_EQ(s.runs.size(), 2u * 2u * 3u);
  EXPECT_EQ(s.seeds, (std::vector<std::uint64_t>{3, 5, 6}));
  EXPECT_EQ(s.labels, (std::vector<std::string>{"frontier", "ig-a20"}));
  EXPECT_EQ(s.runs[0].id, "tiny.frontier.s3");
  EXPECT_EQ(s.runs[2].id, "tiny.frontier.s6");
  EXPECT_EQ(s.runs[3].id, "tiny.ig-a20.s3");
  const StudyRun& last = s.runs.back();
  EXPECT_EQ(last.id, "unreachable.ig-a20.s6");
  EXPECT_EQ(last.strategy, "ig");
  EXPECT_DOUBLE_EQ(last.max_distance_m, 50.0);
  EXPECT_DOUBLE_EQ(s.runs[0].max_distance_m, 100.0);
  EXPECT_DOUBLE_EQ(s.runs[0].max_time_s, 3600.0);
  // Study overrides first, then the world's, then the strategy's (the last one wins).
  EXPECT_EQ(last.sets, (std::vector<std::string>{"mapper.particles=10", "laser.noise=0.02",
                                                 "explore.ig.alpha=20", "mapper.particles=5"}));
  const std::vector<std::string> args = last.ExploreArgs("OUT");
  EXPECT_EQ(args.front(), "--world");
  EXPECT_EQ(args[2], "--strategy");
  EXPECT_EQ(args[3], "ig");
  EXPECT_EQ(args[5], "6");
  EXPECT_EQ(args.back(), "OUT");
}

void ExpectBad(const std::string& body, const std::string& message) {
  const auto dir = TempDir("bad");
  const std::string file = StudyFile(dir, body);
  try {
    LoadStudy(file);
    ADD_FAILURE() << "no error for: " << body;
  } catch (const mapper::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("study.yaml"), std::string::npos) << e.what();
  }
}

TEST(LoadStudy, BadFilesNameTheProblem) {
  const std::string ok_rest = "strategies: [frontier]\nseeds: [1]\n";
  ExpectBad("worlds: [atlantis]\n" + ok_rest, "unknown world 'atlantis'");
  ExpectBad("worlds: [tiny]\nstrategies: [magic]\nseeds: [1]\n", "unknown strategy 'magic'");
  ExpectBad("worlds: [tiny]\n" + ok_rest + "colour: red\n", "unknown key 'colour'");
  ExpectBad("worlds: [{name: tiny, colour: red}]\n" + ok_rest, "unknown key 'worlds.colour'");
  ExpectBad("worlds: [tiny]\nstrategies: [{label: x}]\nseeds: [1]\n", "needs a strategy");
  ExpectBad(ok_rest, "key 'worlds' is empty");
  ExpectBad("worlds: [tiny]\nstrategies: []\nseeds: [1]\n", "key 'strategies' is empty");
  ExpectBad("worlds: [tiny]\nstrategies: [frontier]\n", "key 'seeds' is empty");
  ExpectBad("worlds: [tiny]\nstrategies: [frontier]\nseeds: [x]\n", "seed 'x'");
  ExpectBad("worlds: [tiny]\nstrategies: [frontier]\nseeds: [1, 1]\n", "seed 1 twice");
  ExpectBad("worlds: [tiny]\nstrategies: [frontier, frontier]\nseeds: [1]\n",
            "strategy label 'frontier' twice");
  ExpectBad("worlds: [tiny]\n" + ok_rest + "set: [explore.ig.nosuch=1]\n",
            "unknown key 'explore.ig.nosuch'");
  ExpectBad("worlds: [tiny]\n" + ok_rest + "set: [mapper.particles=-3]\n", "particles");
  ExpectBad("worlds: [tiny]\n" + ok_rest + "set: [laser.colour=1]\n", "unknown key 'laser.colour'");
  ExpectBad("worlds: [tiny]\n" + ok_rest + "maxDistance: -1\n", "maxDistance");
  ExpectBad("worlds: [tiny\n", "malformed YAML");
}

TEST(Shard, ParseAndReject) {
  EXPECT_EQ(ParseShard("2/5"), (std::pair<int, int>{2, 5}));
  EXPECT_EQ(ParseShard("1/1"), (std::pair<int, int>{1, 1}));
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "/2", "1/", "-1/2"})
    EXPECT_THROW(ParseShard(bad), mapper::InputError) << bad;
}

TEST(Shard, UnionOfShardsIsTheStudyWithNoRunTwice) {
  const Study s = LoadStudy(std::string(RBPF_SOURCE_DIR) + "/studies/example.yaml");
  ASSERT_EQ(s.runs.size(), 7u * 4u * 10u);
  for (int n = 1; n <= 9; ++n) {
    std::multiset<std::string> ids;
    size_t smallest = s.runs.size(), largest = 0;
    for (int k = 1; k <= n; ++k) {
      const auto part = ShardOf(s.runs, k, n);
      smallest = std::min(smallest, part.size());
      largest = std::max(largest, part.size());
      for (const auto& r : part) ids.insert(r.id);
    }
    EXPECT_EQ(ids.size(), s.runs.size()) << n << " shards";
    for (const auto& r : s.runs) EXPECT_EQ(ids.count(r.id), 1u) << r.id << ", " << n << " shards";
    EXPECT_LE(largest - smallest, 1u) << n << " shards";
  }
}

}  // namespace
}  // namespace rbpf::study
