// The drift covariance of the filter's pose estimate (mapper/drift.h): dead-reckoning error
// propagation (Thrun, Burgard, Fox 2005, Sec. 5.4) with resets on re-entry into mapped terrain.
#include "mapper/drift.h"

#include <algorithm>
#include <cmath>

namespace rbpf::mapper {

namespace {
// The linearized effect of a heading error on a pose `d` further on: [1 0 −d_y; 0 1 d_x; 0 0 1]
// (F of the propagation, S of the relative covariance).
Eigen::Matrix3d LeverArm(double dx, double dy) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m(0, 2) = -dy;
  m(1, 2) = dx;
  return m;
}
}  // namespace

// Keys are hashed into square cells as wide as the re-entry radius (positive, by
// MapperOptions::Validate), so a search looks at the 3 × 3 cells around the mean.
std::int64_t DriftModel::CellOf(double x, double y) const {
  const double size = options_.reentry_radius_m;
  const auto cx = static_cast<std::int64_t>(std::floor(x / size));
  const auto cy = static_cast<std::int64_t>(std::floor(y / size));
  return cx * 2654435761LL + cy;
}

long DriftModel::FindReentry(const Pose2& mean) const {
  const double size = options_.reentry_radius_m;
  const double r2 = size * size;
  long best = -1;
  double best_trace = 0.0;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy) {
      const auto it = cells_.find(CellOf(mean.x + dx * size, mean.y + dy * size));
      if (it == cells_.end()) continue;
      for (const std::size_t k : it->second) {
        const Key& key = keys_[k];
        if (path_m_ - key.path_m < options_.reentry_path_m) continue;
        const double ex = key.pose.x - mean.x, ey = key.pose.y - mean.y;
        if (ex * ex + ey * ey > r2) continue;
        const double trace = history_[key.update].topLeftCorner<2, 2>().trace();
        if (best < 0 || trace < best_trace) {
          best = static_cast<long>(k);
          best_trace = trace;
        }
      }
    }
  return best;
}

void DriftModel::Update(const Pose2& mean, const Eigen::Matrix3d& match_cov) {
  const bool started = !nodes_.empty();
  Node node;
  node.mean = mean;
  if (started) {
    const Pose2& last = nodes_.back().mean;
    const double dx = mean.x - last.x, dy = mean.y - last.y;
    const double d = std::hypot(dx, dy);
    const double turn = std::abs(NormalizeAngle(mean.theta - last.theta));
    const Eigen::Matrix3d F = LeverArm(dx, dy);
    const double a2 = options_.xy_per_sqrt_m * options_.xy_per_sqrt_m;
    const double b2 = options_.theta_per_sqrt_m * options_.theta_per_sqrt_m;
    const double r2 = options_.theta_per_sqrt_rad * options_.theta_per_sqrt_rad;
    const Eigen::Vector3d q(a2 * d, a2 * d, b2 * d + r2 * turn);
    p_ = F * p_ * F.transpose();
    p_.diagonal() += q;
    p_ += options_.match_scale * match_cov;
    path_m_ += d;
    node.parent = nodes_.size() - 1;
    node.depth = nodes_.back().depth + 1;
    node.increment = options_.match_scale * match_cov;
    node.increment.diagonal() += q;
  }
  history_.push_back(p_);
  history_path_.push_back(path_m_);

  const long k = started ? FindReentry(mean) : -1;
  if (k >= 0) {
    const Key& key = keys_[static_cast<std::size_t>(k)];
    const Eigen::Matrix3d pinned = history_[key.update];
    if (pinned.topLeftCorner<2, 2>().trace() < p_.topLeftCorner<2, 2>().trace()) {
      // Brownian bridge between the key (s = 0) and now (s = ℓ), over the updates not yet
      // smoothed since the key: P_s ← P_key + (P_s − P_key)(1 − s/ℓ) where P_s exceeds P_key.
      const double length = path_m_ - key.path_m;
      const std::size_t now = history_.size() - 1;
      for (std::size_t u = std::max(key.update, smoothed_from_); u < now; ++u) {
        const double s = history_path_[u] - key.path_m;
        const double keep = length > 0.0 ? std::clamp(1.0 - s / length, 0.0, 1.0) : 0.0;
        if (history_[u].topLeftCorner<2, 2>().trace() > pinned.topLeftCorner<2, 2>().trace())
          history_[u] = pinned + keep * (history_[u] - pinned);
      }
      p_ = pinned;
      history_.back() = p_;
      node.parent = key.update;
      node.depth = nodes_[key.update].depth + 1;
      node.increment = options_.match_scale * match_cov;
      smoothed_from_ = now;
      ++reentries_;
    }
  }
  nodes_.push_back(node);
  if (!started || path_m_ - last_key_path_m_ >= options_.key_spacing_m) {
    keys_.push_back({mean, path_m_, history_.size() - 1});
    cells_[CellOf(mean.x, mean.y)].push_back(keys_.size() - 1);
    last_key_path_m_ = path_m_;
  }
}

Eigen::Matrix3d DriftModel::RelativeCovariance(std::size_t u1, std::size_t u2) const {
  const Pose2& end = nodes_.at(u2).mean;
  Eigen::Matrix3d world = Eigen::Matrix3d::Zero();
  const auto add = [&](std::size_t i) {
    const Node& n = nodes_[i];
    const Eigen::Matrix3d S = LeverArm(end.x - n.mean.x, end.y - n.mean.y);
    world += S * n.increment * S.transpose();
  };
  // Climb both ends to their lowest common ancestor; the increments passed on the way are those
  // of the nodes strictly below it.
  std::size_t a = nodes_.at(u1).depth >= nodes_[u2].depth ? u1 : u2;
  std::size_t b = a == u1 ? u2 : u1;
  while (nodes_[a].depth > nodes_[b].depth) {
    add(a);
    a = nodes_[a].parent;
  }
  while (a != b) {
    add(a);
    add(b);
    a = nodes_[a].parent;
    b = nodes_[b].parent;
  }
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const double c = std::cos(end.theta), s = std::sin(end.theta);
  R.topLeftCorner<2, 2>() << c, -s, s, c;
  return R.transpose() * world * R;
}

}  // namespace rbpf::mapper
