#include "mapper/trajectory_tree.h"

#include <gtest/gtest.h>

namespace rbpf::mapper {
namespace {

TEST(TrajectoryTree, PathAndSharing) {
  auto root = std::make_shared<TrajectoryNode>(Pose2{0, 0, 0}, 0, nullptr);
  auto a = std::make_shared<TrajectoryNode>(Pose2{1, 0, 0}, 1, root);
  auto b1 = std::make_shared<TrajectoryNode>(Pose2{2, 0, 0}, 2, a);
  auto b2 = std::make_shared<TrajectoryNode>(Pose2{2, 1, 0}, 2, a);
  const auto p1 = PathTo(b1.get()), p2 = PathTo(b2.get());
  ASSERT_EQ(p1.size(), 3u);
  EXPECT_EQ(p1[0], root.get());
  EXPECT_EQ(p1[1], p2[1]);  // the common prefix is one node, shared
  EXPECT_DOUBLE_EQ(p2[2]->pose().y, 1.0);
}

TEST(TrajectoryTree, DeadBranchesAreFreed) {
  auto root = std::make_shared<TrajectoryNode>(Pose2{}, 0, nullptr);
  TrajectoryNodePtr survivor = std::make_shared<TrajectoryNode>(Pose2{}, 1, root);
  std::weak_ptr<const TrajectoryNode> dead_mid;
  {
    auto mid = std::make_shared<TrajectoryNode>(Pose2{}, 1, root);
    dead_mid = mid;
    TrajectoryNodePtr dead = std::make_shared<TrajectoryNode>(Pose2{}, 2, mid);
  }
  EXPECT_TRUE(dead_mid.expired());
  EXPECT_EQ(root.use_count(), 2);  // `root` and the survivor's parent link
}

TEST(TrajectoryTree, LongChainsAreFreedWithoutDeepRecursion) {
  TrajectoryNodePtr leaf = std::make_shared<TrajectoryNode>(Pose2{}, 0, nullptr);
  std::weak_ptr<const TrajectoryNode> first = leaf;
  for (int k = 1; k < 2000000; ++k) leaf = std::make_shared<TrajectoryNode>(Pose2{}, k, leaf);
  leaf.reset();
  EXPECT_TRUE(first.expired());
}

}  // namespace
}  // namespace rbpf::mapper
