#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "mapper/consistency.h"
#include "mapper/drift.h"
#include "mapper/laser_odometry.h"
#include "mapper/laser_scan.h"
#include "mapper/motion_model.h"
#include "mapper/occupancy_grid.h"
#include "mapper/odometry_calibration.h"
#include "mapper/options.h"
#include "mapper/proposal.h"
#include "mapper/scan_matcher.h"
#include "mapper/trajectory_tree.h"
#include "mapper/worker_pool.h"

namespace rbpf::mapper {

// One hypothesis of the filter: a trajectory (through the shared tree) and its map.
struct Particle {
  OccupancyGrid map;
  Pose2 pose;               // newest pose (== node->pose())
  Pose2 estimate;           // newest proposal mean (== node->estimate())
  double log_weight = 0.0;  // accumulated since the last resampling
  TrajectoryNodePtr node;   // newest node of this particle's path
};

struct FilterStats {
  std::size_t updates = 0;    // processed scans (the first one included)
  std::size_t proposals = 0;  // particle proposals drawn
  std::size_t fallbacks = 0;  // of which fell back to the motion model
  std::size_t resamples = 0;
  double last_neff = 0.0;
  long peak_live_tiles = 0;  // most tiles alive at the end of any update
  // odometryCalibration's estimates after the last update (0 when it is off).
  double heading_drift_rad_per_m = 0.0;
  double odometry_scale_error = 0.0;
};

// Rao-Blackwellized particle filter for grid SLAM (Grisetti, Stachniss, Burgard, IEEE T-RO 2007,
// Table I): per processed scan, each particle draws its pose from the improved proposal, its
// weight is multiplied by η, and it integrates the scan into its own map at that pose (all in
// one pass over the particles); when N_eff < resampleThreshold·N the particles are resampled
// (low variance), and the copies of a particle share its map's tiles and trajectory node.
// (GMapping integrates after resampling; each copy's map is the same either way.)
// With odometryCorrection, every offered scan is first tracked by LaserOdometry (Hähnel et al.,
// IROS 2003); each particle's scan-match search then starts from the laser-odometry prediction
// (so wheel slip between processed scans stays within the matcher's basin), while the motion
// prior of the proposal and of the weights remains the raw-odometry model. With
// odometryCalibration, every odometry increment first has the estimated systematic heading drift
// and scale removed (OdometryCalibration), and each update's weighted mean proposal step refines
// the estimate. Particles are processed
// in parallel; every particle of every update draws from its own RNG stream derived from (seed,
// update, particle index), so output is independent of thread count.
class RbpfSlam {
 public:
  explicit RbpfSlam(const MapperOptions& options);

  // Offers a scan. It is processed when it is the first, or when the odometry travelled
  // linearUpdate / turned angularUpdate (summed over all scans offered) or temporalUpdate
  // passed since the last processed scan. Returns whether it was processed.
  bool AddScan(const LaserScan& scan);
  // The same, with the scan's laser-odometry pose computed elsewhere (by a LaserOdometry with the
  // same options fed every scan in order, e.g. in a reader thread). Ignored when
  // odometryCorrection is disabled.
  bool AddScan(const LaserScan& scan, const Pose2& laser_odometry_pose);

  const std::vector<Particle>& particles() const { return particles_; }
  std::size_t BestParticleIndex() const;
  const Particle& best() const { return particles_[BestParticleIndex()]; }
  // The particles' current normalized weights.
  std::vector<double> Weights() const;
  // The filter's pose uncertainty: the weighted Gaussian fit of the particles' newest poses
  // (FitPoseGaussian; the floor keeps a collapsed cloud finite), plus the drift covariance when
  // drift.enabled (mapper/drift.h).
  PoseGaussian PoseEstimate(const CovarianceFloor& floor = {}) const;
  // The cloud's own Gaussian, without the drift covariance.
  PoseGaussian CloudEstimate(const CovarianceFloor& floor = {}) const;
  // The drift model (its history is empty when drift.enabled is off).
  const DriftModel& drift() const { return drift_; }
  const FilterStats& stats() const { return stats_; }
  const MapperOptions& options() const { return options_; }
  // Distinct tiles over all particles' maps (sharing makes this far less than the sum).
  std::size_t DistinctTiles() const;

 private:
  void Integrate(Particle& p, const LaserScan& scan) const;
  // The motion model's covariance of increment u from prev, in the world frame.
  Eigen::Matrix3d MotionCovariance(const Pose2& prev, const Pose2& u) const;
  // Feeds the drift model one update: the weighted mean pose and scan-match covariance.
  void UpdateDrift(const std::vector<double>& w, const std::vector<Eigen::Matrix3d>& match_cov);
  // Feeds odometryCalibration one update: the raw increment, each particle's proposal step from
  // its previous pose, which of them fell back, and the normalized weights.
  void Calibrate(const Pose2& u_raw, const std::vector<Pose2>& steps,
                 const std::vector<char>& fell_back, const std::vector<double>& w);

  MapperOptions options_;
  std::unique_ptr<WorkerPool> pool_;  // the loops over particles
  ScanMatcher matcher_;
  MotionModel motion_;
  MotionModel start_spread_;  // the motion model narrowed by proposal.startSpread
  ImprovedProposal proposal_;
  std::unique_ptr<LaserOdometry> laser_odometry_;
  OdometryCalibration calibration_;
  DriftModel drift_;
  std::vector<Particle> particles_;
  FilterStats stats_;
  bool started_ = false;
  Pose2 last_processed_odom_, last_offered_odom_;
  // Laser-odometry pose (its own frame) of the last processed scan.
  Pose2 laser_odometry_at_update_;
  double last_processed_time_ = 0.0;
  double linear_since_ = 0.0, angular_since_ = 0.0;
  // Beam endpoints of the current scan in the laser frame and whether each is a hit.
  std::vector<Eigen::Vector2d> local_ends_;
  std::vector<bool> local_hit_;
};

// The RNG stream of (seed, update, particle): SplitMix64-derived seeds for std::mt19937_64.
std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t update, std::uint64_t index);

GridParams GridParamsFrom(const MapperOptions& options);

}  // namespace rbpf::mapper
