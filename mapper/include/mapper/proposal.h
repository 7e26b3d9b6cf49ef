#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

#include "mapper/motion_model.h"
#include "mapper/occupancy_grid.h"
#include "mapper/options.h"
#include "mapper/scan_matcher.h"

namespace rbpf::mapper {

// A Gaussian fitted to weighted samples (Grisetti et al. 2007, eq. 16-18).
struct GaussianFit {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  // (x, y, θ)
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double log_eta = 0.0;  // log Σ_j τ_j
};

// μ = Σ τ_j x_j / η, Σ = Σ τ_j (x_j − μ)(x_j − μ)ᵀ / η, η = Σ τ_j, from log τ_j.
// `samples` are (x, y, θ) offsets small enough that θ needs no wrapping.
GaussianFit FitGaussian(const std::vector<Eigen::Vector3d>& samples,
                        const std::vector<double>& log_tau);

struct ProposalDraw {
  Pose2 pose;                   // the sampled pose x_t
  double log_weight_increment;  // log of the importance-weight factor
  bool fallback = false;        // true: the match was degenerate, the motion model was used
  GaussianFit fit;              // the fitted Gaussian, offsets relative to `mode` (not fallback)
  Pose2 mode;                   // scan-match mode
  Pose2 mean;  // the proposal's mean μ (eq. 17), mode ⊕ fit.mean; on fallback the drawn pose
};

// The improved proposal of Grisetti, Stachniss, Burgard, IEEE T-RO 2007, Sec. IV:
// find the scan-match mode x̂ by hill climbing from the prediction; evaluate K poses x_j around it
// (x̂ plus K−1 points of a Halton sequence filling the box ±(xyRange, xyRange, thetaRange));
// τ_j = p(z | m, x_j) · p(x_j | x_{t−1}, u) with p(z|·) = exp(log-likelihood / ogain) (ogain 1 by
// default, the paper's; GMapping tempers with 3); fit the Gaussian of eq. 16-18 to τ, draw x_t
// from it (ProposalDraw::mean keeps the Gaussian's mean, the estimate), and multiply the weight by
// η ≈ ∫ p(z|x) p(x|x_{t−1},u) dx ≈ (V/K) Σ τ_j (eq. 19-20; V the volume of the box).
// Degenerate matches (fewer than minBeams valid beams at the mode, score ≤ minimumScore, or a
// likelihood flat over all K samples, or a covariance that is not positive definite) fall back
// to sampling the motion model and weighting by the mean of p(z | m, x_k) over K draws of it, an
// estimate of the same integral. With proposal.outsideMass, η also gets the prior's mass outside
// the box when few beams hit (proposal.cpp).
class ImprovedProposal {
 public:
  ImprovedProposal(const MapperOptions& options, const ScanMatcher& matcher,
                   const MotionModel& motion);

  // `predicted` is where the mode search starts (prev ⊕ odom_increment, or a better guess such
  // as the laser-odometry prediction); the motion prior is always that of odom_increment.
  ProposalDraw Draw(const OccupancyGrid& map, const Pose2& prev, const Pose2& odom_increment,
                    const Pose2& predicted, const std::vector<Eigen::Vector2f>& points,
                    std::mt19937_64& rng) const;

  const std::vector<Eigen::Vector3d>& offsets() const { return offsets_; }

 private:
  // log of (1/K) Σ_k p(z | m, x_k)^(1/ogain) over K draws x_k of the motion prior, leaving out
  // (as zero) the draws inside the sampled box around *box_centre when one is given; *first
  // receives the first draw.
  double LogPriorMean(const OccupancyGrid& map, const Pose2& prev, const Pose2& u,
                      const std::vector<Eigen::Vector2f>& points, std::mt19937_64& rng,
                      const Pose2* box_centre, Pose2* first) const;
  ProposalDraw Fallback(const OccupancyGrid& map, const Pose2& prev, const Pose2& u,
                        const std::vector<Eigen::Vector2f>& points, std::mt19937_64& rng) const;

  MapperOptions options_;
  const ScanMatcher& matcher_;
  const MotionModel& motion_;
  std::vector<Eigen::Vector3d> offsets_;  // K offsets, the first is 0
  double log_volume_per_sample_;
};

}  // namespace rbpf::mapper
