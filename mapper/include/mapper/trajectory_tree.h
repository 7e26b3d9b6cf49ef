#pragma once

#include <memory>
#include <vector>

#include "mapper/pose2.h"

namespace rbpf::mapper {

// A node of the trajectory tree shared by all particles (GMapping's TNode, with shared
// ownership): each particle holds its newest node; a node lives as long as some particle's path
// runs through it, so branches of dead particles are freed when the last holder lets go.
// pose() is the particle's pose, the one its map was built from (drawn from the proposal);
// estimate() the mean of the proposal it was drawn from (ProposalDraw::mean), the same pose
// without the draw's noise, which is what a trajectory estimate reports (rbpf-slam's
// trajectory.txt, option trajectoryEstimate).
class TrajectoryNode {
 public:
  TrajectoryNode(const Pose2& pose, int step, std::shared_ptr<const TrajectoryNode> parent)
      : TrajectoryNode(pose, pose, step, std::move(parent)) {}
  TrajectoryNode(const Pose2& pose, const Pose2& estimate, int step,
                 std::shared_ptr<const TrajectoryNode> parent)
      : pose_(pose), estimate_(estimate), step_(step), parent_(std::move(parent)) {}
  // Frees long chains iteratively (no recursion depth proportional to the path length).
  ~TrajectoryNode();
  TrajectoryNode(const TrajectoryNode&) = delete;
  TrajectoryNode& operator=(const TrajectoryNode&) = delete;

  const Pose2& pose() const { return pose_; }
  const Pose2& estimate() const { return estimate_; }
  int step() const { return step_; }  // index of the filter update that made this node
  const std::shared_ptr<const TrajectoryNode>& parent() const { return parent_; }

 private:
  Pose2 pose_;
  Pose2 estimate_;
  int step_;
  mutable std::shared_ptr<const TrajectoryNode> parent_;  // mutable only for the destructor
};

using TrajectoryNodePtr = std::shared_ptr<const TrajectoryNode>;

// The path ending at `leaf`, oldest node first.
std::vector<const TrajectoryNode*> PathTo(const TrajectoryNode* leaf);

}  // namespace rbpf::mapper
