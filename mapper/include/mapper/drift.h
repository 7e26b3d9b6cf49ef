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
  std::vector<Key> keys_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;  // key indices by cell
  bool started_ = false;
  Pose2 last_;
  double path_m_ = 0.0, last_key_path_m_ = 0.0;
  std::size_t smoothed_from_ = 0;  // updates before this are not re-smoothed
  std::size_t reentries_ = 0;
};

}  // namespace rbpf::mapper
