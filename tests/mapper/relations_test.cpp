#include "mapper/relations.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>

#include "mapper/error.h"

namespace rbpf::mapper {
namespace {

std::vector<TimedPose> RandomTrajectory(int n) {
  std::mt19937 rng(8);
  std::normal_distribution<double> d(0.0, 0.3);
  std::vector<TimedPose> t;
  Pose2 p;
  for (int k = 0; k < n; ++k) {
    p = p * Pose2{0.5 + d(rng), d(rng), d(rng)};
    t.push_back({100.0 + 0.1 * k, p});
  }
  return t;
}

std::vector<Relation> RelationsOf(const std::vector<TimedPose>& t) {
  std::vector<Relation> r;
  for (size_t i = 0; i + 7 < t.size(); i += 3)
    r.push_back({t[i].t, t[i + 7].t, Between(t[i].pose, t[i + 7].pose)});
  return r;
}

TEST(Relations, ZeroErrorForTheReferenceItself) {
  const auto t = RandomTrajectory(200);
  const RelationReport r = EvaluateRelations(RelationsOf(t), t);
  EXPECT_EQ(r.missing, 0u);
  EXPECT_EQ(r.used, r.relations);
  EXPECT_LT(r.translation_m.max, 1e-9);
  EXPECT_LT(r.rotation_deg.max, 1e-7);
}

TEST(Relations, InvariantToAGlobalRigidTransform) {
  const auto t = RandomTrajectory(200);
  auto noisy = t;
  std::mt19937 rng(1);
  std::normal_distribution<double> d(0.0, 0.02);
  for (auto& p : noisy) p.pose = p.pose * Pose2{d(rng), d(rng), d(rng)};
  auto moved = noisy;
  const Pose2 g{12.0, -7.0, 2.1};
  for (auto& p : moved) p.pose = g * p.pose;
  const auto rel = RelationsOf(t);
  const RelationReport a = EvaluateRelations(rel, noisy), b = EvaluateRelations(rel, moved);
  EXPECT_GT(a.translation_m.mean, 0.005);
  EXPECT_NEAR(a.translation_m.mean, b.translation_m.mean, 1e-9);
  EXPECT_NEAR(a.rotation_deg.mean, b.rotation_deg.mean, 1e-7);
}

TEST(Relations, KnownErrorAndMissingTimestampsAreCounted) {
  std::vector<TimedPose> t = {{1.0, {0, 0, 0}}, {2.0, {1.1, 0, 0}}};
  std::vector<Relation> rel = {{1.0, 2.0, {1.0, 0, 0}}, {1.0, 3.0, {1.0, 0, 0}}};
  const RelationReport r = EvaluateRelations(rel, t);
  EXPECT_EQ(r.used, 1u);
  EXPECT_EQ(r.missing, 1u);
  EXPECT_NEAR(r.translation_m.mean, 0.1, 1e-12);
}

TEST(Relations, BadLinesNameFileAndLine) {
  const std::string path = ::testing::TempDir() + "/bad.relations";
  std::ofstream(path) << "# comment\n1 2 0 0 0 0 0 0\n1 2 x 0 0 0 0 0\n";
  try {
    ReadRelations(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.relations:3"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "1 2 0 0 0 0 0\n";
  EXPECT_THROW(ReadRelations(path), InputError);
  EXPECT_THROW(ReadRelations(path + ".none"), InputError);
}

}  // namespace
}  // namespace rbpf::mapper
