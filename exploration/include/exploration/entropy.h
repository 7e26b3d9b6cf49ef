#pragma once

#include <Eigen/Core>
#include <vector>

#include "mapper/consistency.h"
#include "mapper/occupancy_grid.h"
#include "mapper/rbpf.h"
#include "mapper/trajectory_tree.h"

namespace rbpf::exploration {

// Binary entropy -p log2 p - (1 - p) log2 (1 - p), in bits (0 at p = 0 or 1).
double BinaryEntropyBits(double p);

// Binary entropy of one cell, in bits, from its quantized log-odds.
double CellEntropyBits(std::int8_t log_odds);

// Map entropy H(m) = -sum_c [p log2 p + (1 - p) log2 (1 - p)] over the cells of `region`
// (Stachniss et al., RSS 2005, eq. 5), in bits; never-observed cells count 1 bit each. The
// clamping of the log-odds (occupancy.min/max, 0.12 and 0.97 by default) keeps a certain cell at
// 0.53 and 0.19 bits rather than 0: a fully mapped area keeps a floor of entropy.
double MapEntropyBits(const mapper::OccupancyGrid& grid, const mapper::CellBox& region);

// Sum_i w_i H(m_i) over several grids (weights summing to 1). Tiles shared between grids are
// evaluated once.
double WeightedMapEntropyBits(const std::vector<const mapper::OccupancyGrid*>& grids,
                              const std::vector<double>& weights, const mapper::CellBox& region);

// Map entropy per square metre of `region` (bits / m^2).
double MapEntropyBitsPerM2(double bits, const mapper::CellBox& region, double resolution_m);

// The floor added to the diagonal of a pose cloud's covariance, so that a cloud collapsed onto
// one pose has a finite entropy (the same floor as the filter's NEES, mapper/consistency.h).
using PoseEntropyFloor = mapper::CovarianceFloor;

// The covariance of mapper::FitPoseGaussian (circular statistics for theta, the floor added).
Eigen::Matrix3d PoseCovariance(const std::vector<mapper::Pose2>& poses,
                               const std::vector<double>& weights, const PoseEntropyFloor& floor);
// A pose cloud with the sine and cosine of each heading computed once, for fits under many
// weightings (the same values as PoseCovariance of its poses).
struct PoseCloud {
  explicit PoseCloud(std::vector<mapper::Pose2> cloud);
  std::vector<mapper::Pose2> poses;
  std::vector<double> sin, cos;
};
Eigen::Matrix3d PoseCovariance(const PoseCloud& cloud, const std::vector<double>& weights,
                               const PoseEntropyFloor& floor);

// Differential entropy of a 3-D Gaussian, 0.5 log2((2 pi e)^3 det cov), in bits (negative for a
// cloud tighter than about 0.24 m / rad per axis).
double GaussianEntropyBits(const Eigen::Matrix3d& cov);

// Trajectory entropy of the filter (Stachniss, Grisetti, Burgard, RSS 2005, Sec. IV, eq. 8: the
// entropy of the path posterior approximated by the average over the path of the entropy of the
// pose posterior at each step): for every filter step t, the Gaussian fit of the particles' poses
// at step t (each particle's path through the shared trajectory tree, weighted by the particle's
// current weight), averaged over the steps. From the poses, not the weights: GMapping's published
// "entropy" is that of the weights, which is not pose uncertainty. `leaves`: each particle's
// newest node. `drift` (when given): the filter's drift covariance of each step
// (mapper::DriftModel::History), added to that step's cloud covariance, so that the entropy
// rises through unknown terrain and falls when a loop closes even where resampling has
// collapsed the cloud. Cost: one walk of each particle's path, O(particles x steps).
double TrajectoryEntropyBits(const std::vector<const mapper::TrajectoryNode*>& leaves,
                             const std::vector<double>& weights, const PoseEntropyFloor& floor,
                             const std::vector<Eigen::Matrix3d>* drift = nullptr);

// The same quantity in the form that is re-evaluated under other weights (the trajectory term of
// the information-gain planner): the particles' poses at evenly spaced filter steps, at most
// `max_steps` of them, [step][particle] ...
std::vector<std::vector<mapper::Pose2>> PoseCloudsAtSteps(
    const std::vector<const mapper::TrajectoryNode*>& leaves, int max_steps);
// ... and the mean over those steps of the entropy of the weighted Gaussian fit.
double MeanPoseEntropyBits(const std::vector<std::vector<mapper::Pose2>>& clouds,
                           const std::vector<double>& weights, const PoseEntropyFloor& floor);
double MeanPoseEntropyBits(const std::vector<PoseCloud>& clouds, const std::vector<double>& weights,
                           const PoseEntropyFloor& floor);

// What exploration sees of the filter: per particle its map, normalized weight, newest pose and
// newest trajectory node (its whole path through the shared tree).
struct ParticleView {
  const mapper::OccupancyGrid* map = nullptr;
  double weight = 0.0;
  mapper::Pose2 pose;
  const mapper::TrajectoryNode* node = nullptr;
};
std::vector<ParticleView> ViewOf(const mapper::RbpfSlam& slam);

// The filter's uncertainty as in Stachniss et al. RSS 2005, eq. 9: trajectory entropy plus the
// weighted map entropies, H(x_{1:t}) + sum_i w_i H(m_i), all in bits.
struct FilterUncertainty {
  double map_bits = 0.0, trajectory_bits = 0.0, joint_bits = 0.0;
};
// `drift` as for TrajectoryEntropyBits.
FilterUncertainty UncertaintyOf(const std::vector<ParticleView>& particles,
                                const mapper::CellBox& region, const PoseEntropyFloor& floor,
                                const std::vector<Eigen::Matrix3d>* drift = nullptr);

}  // namespace rbpf::exploration
