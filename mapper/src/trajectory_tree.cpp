#include "mapper/trajectory_tree.h"

#include <algorithm>

namespace rbpf::mapper {

TrajectoryNode::~TrajectoryNode() {
  std::shared_ptr<const TrajectoryNode> p = std::move(parent_);
  while (p && p.use_count() == 1) {
    std::shared_ptr<const TrajectoryNode> next = std::move(p->parent_);
    p.reset();
    p = std::move(next);
  }
}

std::vector<const TrajectoryNode*> PathTo(const TrajectoryNode* leaf) {
  std::vector<const TrajectoryNode*> path;
  for (const TrajectoryNode* n = leaf; n; n = n->parent().get()) path.push_back(n);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace rbpf::mapper
