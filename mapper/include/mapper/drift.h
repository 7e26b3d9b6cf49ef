#pragma once
// A calibrated covariance of the drift of the filter's pose estimate, kept beside the particle
// cloud. The cloud describes where the robot is relative to its own map; after every resampling
// it collapses to a few recent ancestors and forgets how far the map itself has drifted from the
// world (the bias the NEES of the cloud alone shows, docs/experiments/2026-12-25-nees-of-the-
// filter.md). The drift model adds that part back, as in the dead-reckoning error model of
// odometry (Thrun, Burgard, Fox, "Probabilistic Robotics", MIT Press 2005, Sec. 5.4: the
// covariance propagated through the linearized composition, P ← F P Fᵀ + Q) applied to the
// filter's own steps through unknown terrain:
//   P_t = F_t P_{t−1} F_tᵀ + Q_t + c · M_t,
//   F_t = [1 0 −Δy; 0 1 Δx; 0 0 1] (Δ the step of the mean in the world frame: a heading error
//         turns into a lateral error with the distance driven),
//   Q_t = diag(a² d, a² d, b² d + r² |Δθ|) (d the distance, Δθ the turn of the step),
//   M_t the weighted mean covariance of the update's scan matches (the improved proposal's fitted
//       Gaussians, the motion model's where a match fell back), c its calibrated scale.
// Where the robot re-enters terrain it mapped earlier (the mean within reentryRadius of a pose
// of its path more than reentryPath metres back), its scans match that older map, so its drift
// is that of the older pose: P is reset to the older pose's when that is smaller (trace of the
// x-y block), the loop-closure effect of Stachniss, Hähnel, Burgard, IROS 2004. The poses in
// between are then smoothed as a Brownian bridge pinned at both ends (the variance a random
// walk of length ℓ has at s when its end is known: P_key + (P_s − P_key)(1 − s/ℓ)), so that the
// trajectory entropy falls on a loop closure. The rates a, b, r and c are fitted against
// simulator truth, leave-one-out across worlds (scripts/fit-drift.sh, docs/mapper.md).

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "mapper/options.h"
#include "mapper/pose2.h"

namespace rbpf::mapper {

class DriftModel {
 public:
  explicit DriftModel(const DriftOptions& options) : options_(options) {}

  // One filter update: the estimate's mean pose and the update's scan-match covariance in the
  // world frame (zero for the first update).
  void Update(const Pose2& mean, const Eigen::Matrix3d& match_cov);

  // The drift covariance after the newest update (zero before any).
  const Eigen::Matrix3d& Covariance() const { return p_; }
  // The drift covariance of every update so far (index = update), smoothed at re-entries.
  const std::vector<Eigen::Matrix3d>& History() const { return history_; }
  std::size_t reentries() const { return reentries_; }
  double path_m() const { return path_m_; }

  // The error model behind these covariances, as a tree over the updates. The estimate at update
  // u is the true pose moved by a rigid error G_u = G_parent ∘ T(w_u), T(w) the rotation by w_θ
  // about the update's mean position followed by the shift w_xy, w_u ~ N(0, increment). The
  // parent is the previous update (increment Q_u + c·M_u, the propagation above), or at a
  // re-entry the key whose drift was taken (increment c·M_u: the re-entering match alone). Along
  // a chain without re-entry this gives exactly Covariance(); at a re-entry the covariance is
  // the key's, without that one match and the key's lever arm of at most reentryRadius.
  struct Node {
    std::size_t parent = 0;  // the root (update 0) is its own parent
    std::size_t depth = 0;
    Pose2 mean;
    Eigen::Matrix3d increment = Eigen::Matrix3d::Zero();
  };
  const std::vector<Node>& nodes() const { return nodes_; }

  // The covariance of the error of the relative pose x_u1⁻¹ ⊕ x_u2 of two updates' estimates,
  // in the frame of x_u2 (the frame of the relation error e = δ*⁻¹ ⊕ (x_u1⁻¹ ⊕ x_u2) of
  // Kümmerle et al., Autonomous Robots 27(4), 2009, eq. (1)): the errors the two estimates share
  // (the tree above their lowest common ancestor) move both rigidly and cancel; each increment w_i
  // on the tree path between them moves x_u2 relative to x_u1 by S(p_u2 − p_i) w_i in the world
  // frame, S(d) = [1 0 −d_y; 0 1 d_x; 0 0 1], so
  //   Σ_rel = R₂ᵀ (Σ_i S(p_u2 − p_i) W_i S(p_u2 − p_i)ᵀ) R₂,  R₂ = diag(rotation of θ_u2, 1).
  // Zero for u1 = u2. Both must be updates of this model.
  Eigen::Matrix3d RelativeCovariance(std::size_t u1, std::size_t u2) const;

 private:
  struct Key {
    Pose2 pose;
    double path_m;
    std::size_t update;  // index into history_
  };
  std::int64_t CellOf(double x, double y) const;
  // The key of smallest drift (trace of its x-y block) that counts as earlier terrain, or -1.
  long FindReentry(const Pose2& mean) const;

  DriftOptions options_;
  Eigen::Matrix3d p_ = Eigen::Matrix3d::Zero();
  std::vector<Eigen::Matrix3d> history_;
  std::vector<double> history_path_;  // path length at each update
  std::vector<Node> nodes_;           // index = update
  std::vector<Key> keys_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;  // key indices by cell
  double path_m_ = 0.0, last_key_path_m_ = 0.0;
  std::size_t smoothed_from_ = 0;  // updates before this are not re-smoothed
  std::size_t reentries_ = 0;
};

}  // namespace rbpf::mapper
