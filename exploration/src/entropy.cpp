#include "exploration/entropy.h"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace rbpf::exploration {

namespace {

const std::array<double, 256>& EntropyLut() {
  static const std::array<double, 256> lut = [] {
    std::array<double, 256> t{};
    for (int v = -128; v <= 127; ++v) {
      t[static_cast<size_t>(v + 128)] =
          BinaryEntropyBits(1.0 / (1.0 + std::exp(-v / mapper::kLogOddsScale)));
    }
    return t;
  }();
  return lut;
}

// Sum over the block's cells inside `region` of (1 - h): the information the block holds.
double BlockInformation(const mapper::CellBlock& block, const mapper::CellBox& region) {
  const auto& lut = EntropyLut();
  double info = 0.0;
  for (int j = 0; j < mapper::kBlockSize; ++j) {
    const int y = block.y0() + j;
    if (y < region.min.y() || y > region.max.y()) continue;
    for (int i = 0; i < mapper::kBlockSize; ++i) {
      const int x = block.x0() + i;
      if (x < region.min.x() || x > region.max.x()) continue;
      info += 1.0 - lut[static_cast<size_t>(block.Local(i, j).log_odds + 128)];
    }
  }
  return info;
}

double RegionCells(const mapper::CellBox& region) {
  if (region.empty()) return 0.0;
  return static_cast<double>(region.max.x() - region.min.x() + 1) *
         static_cast<double>(region.max.y() - region.min.y() + 1);
}

}  // namespace

double BinaryEntropyBits(double p) {
  return p > 0.0 && p < 1.0 ? -(p * std::log2(p) + (1.0 - p) * std::log2(1.0 - p)) : 0.0;
}

double CellEntropyBits(std::int8_t log_odds) {
  return EntropyLut()[static_cast<size_t>(log_odds + 128)];
}

double MapEntropyBits(const mapper::OccupancyGrid& grid, const mapper::CellBox& region) {
  return WeightedMapEntropyBits({&grid}, {1.0}, region);
}

double WeightedMapEntropyBits(const std::vector<const mapper::OccupancyGrid*>& grids,
                              const std::vector<double>& weights, const mapper::CellBox& region) {
  // Blocks that particles share are summed once.
  std::unordered_map<const void*, double> cache;
  const double cells = RegionCells(region);
  double sum = 0.0;
  for (size_t k = 0; k < grids.size(); ++k) {
    double info = 0.0;
    grids[k]->ForEachBlock([&](const mapper::CellBlock& b) {
      if (b.x0() + mapper::kBlockSize <= region.min.x() || b.x0() > region.max.x() ||
          b.y0() + mapper::kBlockSize <= region.min.y() || b.y0() > region.max.y())
        return;
      auto it = cache.find(b.id());
      if (it == cache.end()) it = cache.emplace(b.id(), BlockInformation(b, region)).first;
      info += it->second;
    });
    sum += weights[k] * (cells - info);
  }
  return sum;
}

double MapEntropyBitsPerM2(double bits, const mapper::CellBox& region, double resolution_m) {
  const double area = RegionCells(region) * resolution_m * resolution_m;
  return area > 0.0 ? bits / area : 0.0;
}

PoseCloud::PoseCloud(std::vector<mapper::Pose2> cloud) : poses(std::move(cloud)) {
  for (const mapper::Pose2& p : poses) {
    sin.push_back(std::sin(p.theta));
    cos.push_back(std::cos(p.theta));
  }
}

Eigen::Matrix3d PoseCovariance(const std::vector<mapper::Pose2>& poses,
                               const std::vector<double>& weights, const PoseEntropyFloor& floor) {
  return mapper::FitPoseGaussian(poses, weights, floor).cov;
}

Eigen::Matrix3d PoseCovariance(const PoseCloud& cloud, const std::vector<double>& weights,
                               const PoseEntropyFloor& floor) {
  const std::vector<mapper::Pose2>& poses = cloud.poses;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double s = 0.0, c = 0.0;
  for (size_t i = 0; i < poses.size(); ++i) {
    mean.x() += weights[i] * poses[i].x;
    mean.y() += weights[i] * poses[i].y;
    s += weights[i] * cloud.sin[i];
    c += weights[i] * cloud.cos[i];
  }
  mean.z() = std::atan2(s, c);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector3d d(poses[i].x - mean.x(), poses[i].y - mean.y(),
                            mapper::NormalizeAngle(poses[i].theta - mean.z()));
    cov += weights[i] * d * d.transpose();
  }
  cov.diagonal() += floor.Variances();
  return cov;
}

double GaussianEntropyBits(const Eigen::Matrix3d& cov) {
  const double two_pi_e = 2.0 * M_PI * std::exp(1.0);
  return 0.5 * (3.0 * std::log2(two_pi_e) + std::log2(cov.determinant()));
}

double TrajectoryEntropyBits(const std::vector<const mapper::TrajectoryNode*>& leaves,
                             const std::vector<double>& weights, const PoseEntropyFloor& floor,
                             const std::vector<Eigen::Matrix3d>* drift) {
  int steps = 0;
  for (const auto* leaf : leaves)
    if (leaf) steps = std::max(steps, leaf->step() + 1);
  if (steps == 0) return 0.0;
  // First pass: weighted means per step (theta through sin/cos). Second: covariances.
  std::vector<double> sw(static_cast<size_t>(steps), 0.0), sx(sw), sy(sw), ss(sw), sc(sw);
  for (size_t i = 0; i < leaves.size(); ++i)
    for (const mapper::TrajectoryNode* n = leaves[i]; n; n = n->parent().get()) {
      const size_t t = static_cast<size_t>(n->step());
      const double w = weights[i];
      sw[t] += w;
      sx[t] += w * n->pose().x;
      sy[t] += w * n->pose().y;
      ss[t] += w * std::sin(n->pose().theta);
      sc[t] += w * std::cos(n->pose().theta);
    }
  std::vector<Eigen::Matrix3d> cov(static_cast<size_t>(steps), Eigen::Matrix3d::Zero());
  for (size_t i = 0; i < leaves.size(); ++i)
    for (const mapper::TrajectoryNode* n = leaves[i]; n; n = n->parent().get()) {
      const size_t t = static_cast<size_t>(n->step());
      if (sw[t] <= 0.0) continue;
      const Eigen::Vector3d d(n->pose().x - sx[t] / sw[t], n->pose().y - sy[t] / sw[t],
                              mapper::NormalizeAngle(n->pose().theta - std::atan2(ss[t], sc[t])));
      cov[t] += (weights[i] / sw[t]) * d * d.transpose();
    }
  const Eigen::Vector3d f = floor.Variances();
  double sum = 0.0;
  int counted = 0;
  for (size_t t = 0; t < cov.size(); ++t) {
    if (sw[t] <= 0.0) continue;
    cov[t].diagonal() += f;
    if (drift && t < drift->size()) cov[t] += (*drift)[t];
    sum += GaussianEntropyBits(cov[t]);
    ++counted;
  }
  return counted ? sum / counted : 0.0;
}

std::vector<std::vector<mapper::Pose2>> PoseCloudsAtSteps(
    const std::vector<const mapper::TrajectoryNode*>& leaves, int max_steps) {
  std::vector<std::vector<const mapper::TrajectoryNode*>> paths;
  size_t steps = 0;
  for (const auto* leaf : leaves) {
    paths.push_back(mapper::PathTo(leaf));
    steps = std::max(steps, paths.back().size());
  }
  std::vector<std::vector<mapper::Pose2>> out;
  if (steps == 0) return out;
  const size_t stride =
      (steps + static_cast<size_t>(max_steps) - 1) / static_cast<size_t>(max_steps);
  for (size_t t = 0; t < steps; t += std::max<size_t>(1, stride)) {
    std::vector<mapper::Pose2> at;
    for (const auto& path : paths)
      if (t < path.size()) at.push_back(path[t]->pose());
    if (at.size() == leaves.size()) out.push_back(std::move(at));
  }
  return out;
}

double MeanPoseEntropyBits(const std::vector<std::vector<mapper::Pose2>>& clouds,
                           const std::vector<double>& weights, const PoseEntropyFloor& floor) {
  return MeanPoseEntropyBits(std::vector<PoseCloud>(clouds.begin(), clouds.end()), weights, floor);
}

double MeanPoseEntropyBits(const std::vector<PoseCloud>& clouds, const std::vector<double>& weights,
                           const PoseEntropyFloor& floor) {
  if (clouds.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& at : clouds) sum += GaussianEntropyBits(PoseCovariance(at, weights, floor));
  return sum / static_cast<double>(clouds.size());
}

std::vector<ParticleView> ViewOf(const mapper::RbpfSlam& slam) {
  std::vector<ParticleView> v;
  double max_lw = -std::numeric_limits<double>::infinity();
  for (const auto& p : slam.particles()) max_lw = std::max(max_lw, p.log_weight);
  double sum = 0.0;
  for (const auto& p : slam.particles()) {
    v.push_back({&p.map, std::exp(p.log_weight - max_lw), p.pose, p.node.get()});
    sum += v.back().weight;
  }
  for (auto& p : v) p.weight /= sum;
  return v;
}

FilterUncertainty UncertaintyOf(const std::vector<ParticleView>& particles,
                                const mapper::CellBox& region, const PoseEntropyFloor& floor,
                                const std::vector<Eigen::Matrix3d>* drift) {
  std::vector<const mapper::OccupancyGrid*> grids;
  std::vector<const mapper::TrajectoryNode*> leaves;
  std::vector<double> w;
  for (const auto& p : particles) {
    grids.push_back(p.map);
    leaves.push_back(p.node);
    w.push_back(p.weight);
  }
  FilterUncertainty u;
  u.map_bits = WeightedMapEntropyBits(grids, w, region);
  u.trajectory_bits = TrajectoryEntropyBits(leaves, w, floor, drift);
  u.joint_bits = u.map_bits + u.trajectory_bits;
  return u;
}

}  // namespace rbpf::exploration
