// Improved proposal: Grisetti, Stachniss, Burgard, "Improved Techniques for Grid Mapping with
// Rao-Blackwellized Particle Filters", IEEE T-RO 23(1), 2007, Sec. IV, eq. (9)-(20).
#include "mapper/proposal.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

namespace rbpf::mapper {
namespace {

// `mode` moved by the (x, y, θ) offset v of the proposal's samples and fit (no rotation: the
// offsets are in the map frame, as the box is).
Pose2 OffsetFrom(const Pose2& mode, const Eigen::Vector3d& v) {
  return {mode.x + v.x(), mode.y + v.y(), NormalizeAngle(mode.theta + v.z())};
}

double LogAddExp(double a, double b) {
  if (a < b) std::swap(a, b);
  if (b == -std::numeric_limits<double>::infinity()) return a;
  return a + std::log1p(std::exp(b - a));
}

double RadicalInverse(int index, int base) {
  double f = 1.0, r = 0.0;
  while (index > 0) {
    f /= base;
    r += f * (index % base);
    index /= base;
  }
  return r;
}

}  // namespace

GaussianFit FitGaussian(const std::vector<Eigen::Vector3d>& samples,
                        const std::vector<double>& log_tau) {
  GaussianFit fit;
  const double m = *std::max_element(log_tau.begin(), log_tau.end());
  double eta = 0.0;
  for (size_t j = 0; j < samples.size(); ++j) {
    const double w = std::exp(log_tau[j] - m);
    eta += w;
    fit.mean += w * samples[j];
  }
  fit.mean /= eta;
  for (size_t j = 0; j < samples.size(); ++j) {
    const Eigen::Vector3d d = samples[j] - fit.mean;
    fit.cov += std::exp(log_tau[j] - m) * d * d.transpose();
  }
  fit.cov /= eta;
  fit.log_eta = m + std::log(eta);
  return fit;
}

ImprovedProposal::ImprovedProposal(const MapperOptions& options, const ScanMatcher& matcher,
                                   const MotionModel& motion)
    : options_(options), matcher_(matcher), motion_(motion) {
  const ProposalOptions& p = options.proposal;
  offsets_.emplace_back(Eigen::Vector3d::Zero());
  for (int k = 1; k < p.samples; ++k)
    offsets_.emplace_back((2.0 * RadicalInverse(k, 2) - 1.0) * p.xy_range_m,
                          (2.0 * RadicalInverse(k, 3) - 1.0) * p.xy_range_m,
                          (2.0 * RadicalInverse(k, 5) - 1.0) * p.theta_range_rad);
  const double volume = 4.0 * p.xy_range_m * p.xy_range_m * 2.0 * p.theta_range_rad;
  log_volume_per_sample_ = std::log(volume / p.samples);
}

double ImprovedProposal::LogPriorMean(const OccupancyGrid& map, const Pose2& prev, const Pose2& u,
                                      const std::vector<Eigen::Vector2f>& points,
                                      std::mt19937_64& rng, const Pose2* box_centre,
                                      Pose2* first) const {
  const int m = options_.proposal.samples;
  double log_sum = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < m; ++k) {
    const Pose2 x = motion_.Sample(prev, u, rng);
    if (k == 0 && first) *first = x;
    if (box_centre && std::abs(x.x - box_centre->x) <= options_.proposal.xy_range_m &&
        std::abs(x.y - box_centre->y) <= options_.proposal.xy_range_m &&
        std::abs(NormalizeAngle(x.theta - box_centre->theta)) <= options_.proposal.theta_range_rad)
      continue;  // inside the box: counted by the K samples
    const double l = matcher_.LogLikelihood(map, x, points) / options_.ogain;
    log_sum = LogAddExp(log_sum, l);
  }
  return log_sum - std::log(static_cast<double>(m));
}

ProposalDraw ImprovedProposal::Fallback(const OccupancyGrid& map, const Pose2& prev, const Pose2& u,
                                        const std::vector<Eigen::Vector2f>& points,
                                        std::mt19937_64& rng) const {
  ProposalDraw d;
  d.fallback = true;
  d.log_weight_increment = LogPriorMean(map, prev, u, points, rng, nullptr, &d.pose);
  d.mode = d.mean = d.pose;
  return d;
}

ProposalDraw ImprovedProposal::Draw(const OccupancyGrid& map, const Pose2& prev,
                                    const Pose2& odom_increment, const Pose2& predicted,
                                    const std::vector<Eigen::Vector2f>& points,
                                    std::mt19937_64& rng) const {
  // The scan-match mode, by hill climbing from the prediction: GMapping's optimize() on the scan
  // score (modePrior 0, the default), or the log of the tempered target τ with the motion prior
  // weighted by modePrior. The latter holds the odometry where the scan is degenerate (a corridor
  // seen lengthwise) and cuts the simulated routes' ATE 1.3-6.5x; on the real logs, whose odometry
  // is biased, it loses FR079's loops (docs/mapper.md), hence off by default.
  const MotionModel::Density prior(motion_, prev, odom_increment);
  MatchScore at_mode;
  Pose2 mode;
  if (options_.proposal.mode_prior > 0.0) {
    mode = matcher_.Climb(predicted, [&](const Pose2& x) {
      return matcher_.LogLikelihood(map, x, points) / options_.ogain +
             options_.proposal.mode_prior * prior(x);
    });
    at_mode = matcher_.Evaluate(map, mode, points);
  } else {
    mode = matcher_.Optimize(map, predicted, points, &at_mode);
  }
  if (at_mode.valid_beams < options_.proposal.min_beams || at_mode.score <= options_.minimum_score)
    return Fallback(map, prev, odom_increment, points, rng);

  // τ_j with the observation likelihood tempered by 1/ogain (default 1: the paper's τ; GMapping
  // uses 3). The fit and the weight η take the same τ. Measured on the shared
  // logs: untempered fit with tempered weights loses FR079's first loop on 3 of 4
  // seeds; tempered fit with untempered weights loses Intel's loops on 2 of 4; both tempered
  // (ogain 3) lose FR079's on 2 of 8; both untempered close it on every seed.
  std::vector<double> log_tau(offsets_.size());
  double lmin = std::numeric_limits<double>::infinity(), lmax = -lmin;
  for (size_t j = 0; j < offsets_.size(); ++j) {
    const Eigen::Vector3d& o = offsets_[j];
    const Pose2 xj = OffsetFrom(mode, o);
    const double l = matcher_.LogLikelihood(map, xj, points);
    lmin = std::min(lmin, l);
    lmax = std::max(lmax, l);
    log_tau[j] = l / options_.ogain + prior(xj);
  }
  if (lmax - lmin < 1e-9) return Fallback(map, prev, odom_increment, points, rng);

  ProposalDraw d;
  d.mode = mode;
  d.fit = FitGaussian(offsets_, log_tau);
  const Eigen::LLT<Eigen::Matrix3d> llt(d.fit.cov);
  if (llt.info() != Eigen::Success || !d.fit.cov.allFinite())
    return Fallback(map, prev, odom_increment, points, rng);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d z;
  for (int k = 0; k < 3; ++k) z[k] = n(rng);  // sequenced: argument order is unspecified
  const Eigen::Vector3d x = d.fit.mean + llt.matrixL() * z;
  d.pose = OffsetFrom(mode, x);
  d.mean = OffsetFrom(mode, d.fit.mean);
  d.log_weight_increment = d.fit.log_eta + log_volume_per_sample_;
  // (V/K) Σ τ_j integrates τ over the box only. The likelihood never falls below its floor
  // (every beam at kMinBeamLogLikelihood), so the prior's mass outside the box adds at least
  // floor · (1 − P(box)) to η. With many beams the floor is negligible; with few (an open hall
  // where the laser sees a few poles) it dominates, and a particle that matched would weigh far
  // less than one that fell back (whose weight estimates the whole integral): resampling then
  // keeps the particles that match worst. With proposal.outsideMass, whenever the floor is within
  // e^outsideMassMargin of the box's integral, the outside part is estimated from K draws of the
  // motion prior (those inside the box left out) and added.
  const double log_floor =
      static_cast<double>(points.size()) * ScanMatcher::kMinBeamLogLikelihood / options_.ogain;
  if (options_.proposal.outside_mass &&
      log_floor > d.log_weight_increment - options_.proposal.outside_mass_margin)
    d.log_weight_increment =
        LogAddExp(d.log_weight_increment,
                  LogPriorMean(map, prev, odom_increment, points, rng, &mode, nullptr));
  return d;
}

}  // namespace rbpf::mapper
