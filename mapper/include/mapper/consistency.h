#pragma once
// The filter's pose uncertainty as a Gaussian, and its consistency against ground truth: the
// normalized estimation error squared (NEES) of Bar-Shalom, Li and Kirubarajan, "Estimation with
// Applications to Tracking and Navigation", Wiley 2001, Sec. 5.4.2, eq. (5.4.2-1):
//   ε = eᵀ P⁻¹ e,  e = x̂ − x (heading wrapped),
// which for a consistent estimator is χ²-distributed with n = dim(e) degrees of freedom (mean n;
// the truth falls inside the 95 % region ε ≤ χ²_n(0.95) in 95 % of the updates).

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "mapper/drift.h"
#include "mapper/json.h"
#include "mapper/pose2.h"
#include "mapper/relations.h"

namespace rbpf::mapper {

// χ² quantiles at 0.95: 3 degrees of freedom (x, y, θ) and 2 (x, y).
inline constexpr double kChiSquare3Dof95 = 7.814727903251178;
inline constexpr double kChiSquare2Dof95 = 5.991464547107979;

// The floor added to the diagonal of a pose cloud's covariance, so that a cloud collapsed onto
// one pose (all particles descended from one ancestor after resampling) has a finite entropy
// and NEES: (sigma_xy², sigma_xy², sigma_theta²).
struct CovarianceFloor {
  double sigma_xy_m = 0.01;
  double sigma_theta_rad = 0.005;
  Eigen::Vector3d Variances() const {
    return {sigma_xy_m * sigma_xy_m, sigma_xy_m * sigma_xy_m, sigma_theta_rad * sigma_theta_rad};
  }
};

// A pose estimate with its uncertainty: mean (x, y, θ) and the 3×3 covariance of (x, y, θ).
struct PoseGaussian {
  Pose2 mean;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
};

// Weighted Gaussian fit over (x, y, θ) of a pose cloud (weights summing to 1): θ with circular
// statistics, its mean atan2(Σ w sin θ, Σ w cos θ) and its deviations wrapped to (−π, π]; the
// floor's variances added to the diagonal.
PoseGaussian FitPoseGaussian(const std::vector<Pose2>& poses, const std::vector<double>& weights,
                             const CovarianceFloor& floor);

// `g` expressed in the parent frame of T: mean T ⊕ mean, covariance J P Jᵀ with J the rotation
// of T in (x, y) and 1 for θ (exact: the map from pose to T ⊕ pose is affine in (x, y, θ)).
PoseGaussian Transformed(const Pose2& T, const PoseGaussian& g);

// One estimate against the truth.
struct NeesSample {
  double time_s = 0.0;
  Eigen::Vector3d error = Eigen::Vector3d::Zero();  // estimate − truth, θ wrapped
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();  // sqrt of the covariance's diagonal
  double nees = 0.0;                                // 3 DOF
  double nees_xy = 0.0;                             // x, y alone (the covariance's xy block)
  // The particle cloud's own figures when the estimate is the cloud plus the drift covariance
  // (mapper/drift.h); equal to sigma and nees otherwise.
  Eigen::Vector3d cloud_sigma = Eigen::Vector3d::Zero();
  double cloud_nees = 0.0;
};
NeesSample Compare(const PoseGaussian& estimate, const Pose2& truth, double time_s = 0.0);

// Summary over updates (NaN for the figures of an empty track).
struct ConsistencyReport {
  std::size_t updates = 0;
  double nees_mean = 0.0, nees_median = 0.0, nees_p95 = 0.0;
  double truth_in_95 = 0.0;  // fraction of updates with nees <= kChiSquare3Dof95
  double nees_xy_median = 0.0;
  double truth_in_95_xy = 0.0;                              // ... nees_xy <= kChiSquare2Dof95
  double cloud_nees_median = 0.0, cloud_truth_in_95 = 0.0;  // the cloud alone's
};

// The estimates of a run against its truth, compared in the world frame: the estimate is
// aligned by the first true pose (T = truth₀ ⊕ mean₀⁻¹, as the first-pose ATE aligns), so the
// first update only defines the frame and is not scored.
class ConsistencyTrack {
 public:
  void Add(double time_s, const PoseGaussian& estimate, const Pose2& truth);
  // The same, with the particle cloud's own Gaussian (same mean) scored beside the estimate.
  void Add(double time_s, const PoseGaussian& estimate, const PoseGaussian& cloud,
           const Pose2& truth);
  const std::vector<NeesSample>& samples() const { return samples_; }
  ConsistencyReport Report() const;
  // consistency.csv: time_s,err_x,err_y,err_theta,sigma_x,sigma_y,sigma_theta,nees,nees_xy,
  // cloud_sigma_x,cloud_sigma_y,cloud_sigma_theta,cloud_nees (world frame, metres and radians),
  // one row per scored update.
  std::string Csv() const;

 private:
  bool aligned_ = false;
  Pose2 world_T_estimate_;
  std::vector<NeesSample> samples_;
};

// The report's keys as summary.json and stats.json carry them: nees_mean, nees_median,
// nees_p95, truth_in_95, nees_xy_median, truth_in_95_xy, cloud_nees_median, cloud_truth_in_95
// (each after `prefix`; the cloud's only when `cloud`).
void AddConsistencyKeys(const ConsistencyReport& r, Json* json, const std::string& prefix = "",
                        bool cloud = true);

// One line for a tool's output: "NEES (3 DOF, consistent: 3) median …; truth in the 95 % region
// … % of N updates (x-y: …; cloud alone: median …, … %)".
std::string ConsistencyLine(const ConsistencyReport& r);

// On a real log there is no true pose, but there are reference relations (Kümmerle et al.,
// Autonomous Robots 27(4), 2009): the true relative pose δ* between the robot's poses at two
// timestamps. Their error e = δ*⁻¹ ⊕ (x(t1)⁻¹ ⊕ x(t2)) is scored against the drift model's
// covariance of that relative pose (DriftModel::RelativeCovariance): ε = eᵀ Σ_rel⁻¹ e, χ²₃ for a
// consistent model. A scan the filter did not process takes the update before it (the
// trajectory chains raw odometry there; that short stretch adds no modelled uncertainty).
struct RelationConsistency {
  std::size_t relations = 0;    // in the file
  std::size_t same_update = 0;  // both ends on one update (no drift between them): not scored
  std::size_t missing = 0;      // an end not in the trajectory
  // Over the scored relations (figures.updates of them; the cloud's figures are the same).
  ConsistencyReport figures;
};
// `trajectory` has one pose per scan, `updates[i]` the filter update its scan belongs to (the
// update that processed it, or the last one before it).
RelationConsistency ScoreRelations(const std::vector<Relation>& relations,
                                   const std::vector<TimedPose>& trajectory,
                                   const std::vector<std::size_t>& updates, const DriftModel& drift,
                                   double tolerance_s = 1e-6);

// The keys stats.json carries: relation_nees_scored, relation_nees_same_update,
// relation_nees_mean, relation_nees_median, relation_nees_p95, relation_truth_in_95,
// relation_nees_xy_median, relation_truth_in_95_xy.
void AddRelationConsistencyKeys(const RelationConsistency& r, Json* json);

// nees.png from consistency.csv: the error in x, y and θ over time with the ±2σ band the
// estimate claims (and the cloud's alone), and the NEES against χ²₃'s 95 % bound. Needs gnuplot;
// returns "" on success, else why not.
std::string PlotNees(const std::string& csv, const std::string& png, const std::string& title);

}  // namespace rbpf::mapper
