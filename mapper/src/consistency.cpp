// NEES of a pose estimate against ground truth: Bar-Shalom, Li, Kirubarajan, "Estimation with
// Applications to Tracking and Navigation", Wiley 2001, Sec. 5.4.2, eq. (5.4.2-1).
#include "mapper/consistency.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <limits>

#include "mapper/gnuplot.h"
#include "stats/statistics.h"

namespace rbpf::mapper {

extern const char* const kNeesPlotGp;  // generated from plots/nees.gp

PoseGaussian FitPoseGaussian(const std::vector<Pose2>& poses, const std::vector<double>& weights,
                             const CovarianceFloor& floor) {
  PoseGaussian g;
  double s = 0.0, c = 0.0;
  for (size_t i = 0; i < poses.size(); ++i) {
    g.mean.x += weights[i] * poses[i].x;
    g.mean.y += weights[i] * poses[i].y;
    s += weights[i] * std::sin(poses[i].theta);
    c += weights[i] * std::cos(poses[i].theta);
  }
  g.mean.theta = std::atan2(s, c);
  for (size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector3d d(poses[i].x - g.mean.x, poses[i].y - g.mean.y,
                            NormalizeAngle(poses[i].theta - g.mean.theta));
    g.cov += weights[i] * d * d.transpose();
  }
  g.cov.diagonal() += floor.Variances();
  return g;
}

PoseGaussian Transformed(const Pose2& T, const PoseGaussian& g) {
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  const double c = std::cos(T.theta), s = std::sin(T.theta);
  J.topLeftCorner<2, 2>() << c, -s, s, c;
  return {T * g.mean, J * g.cov * J.transpose()};
}

NeesSample Compare(const PoseGaussian& estimate, const Pose2& truth, double time_s) {
  NeesSample n;
  n.time_s = time_s;
  n.error = {estimate.mean.x - truth.x, estimate.mean.y - truth.y,
             NormalizeAngle(estimate.mean.theta - truth.theta)};
  n.sigma = estimate.cov.diagonal().cwiseMax(0.0).cwiseSqrt();
  // Solved through the Cholesky factor, not an explicit inverse; a covariance that is not
  // positive definite (impossible with a floor) gives +inf.
  const Eigen::LLT<Eigen::Matrix3d> llt(estimate.cov);
  const Eigen::LLT<Eigen::Matrix2d> llt_xy(estimate.cov.topLeftCorner<2, 2>());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  n.nees = llt.info() == Eigen::Success ? n.error.dot(llt.solve(n.error)) : kInf;
  const Eigen::Vector2d exy = n.error.head<2>();
  n.nees_xy = llt_xy.info() == Eigen::Success ? exy.dot(llt_xy.solve(exy)) : kInf;
  return n;
}

void ConsistencyTrack::Add(double time_s, const PoseGaussian& estimate, const Pose2& truth) {
  Add(time_s, estimate, estimate, truth);
}

void ConsistencyTrack::Add(double time_s, const PoseGaussian& estimate, const PoseGaussian& cloud,
                           const Pose2& truth) {
  if (!aligned_) {
    world_T_estimate_ = truth * estimate.mean.inverse();
    aligned_ = true;
    return;
  }
  NeesSample n = Compare(Transformed(world_T_estimate_, estimate), truth, time_s);
  const NeesSample c = Compare(Transformed(world_T_estimate_, cloud), truth, time_s);
  n.cloud_sigma = c.sigma;
  n.cloud_nees = c.nees;
  samples_.push_back(n);
}

namespace {

ConsistencyReport ReportOf(const std::vector<NeesSample>& samples) {
  ConsistencyReport r;
  r.updates = samples.size();
  std::vector<double> nees, nees_xy, cloud;
  double sum = 0.0, in = 0.0, in_xy = 0.0, in_cloud = 0.0;
  for (const NeesSample& s : samples) {
    nees.push_back(s.nees);
    nees_xy.push_back(s.nees_xy);
    cloud.push_back(s.cloud_nees);
    sum += s.nees;
    in += s.nees <= kChiSquare3Dof95;
    in_xy += s.nees_xy <= kChiSquare2Dof95;
    in_cloud += s.cloud_nees <= kChiSquare3Dof95;
  }
  const double n = static_cast<double>(samples.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.nees_mean = n > 0 ? sum / n : nan;
  r.nees_median = stats::Quantile(nees, 0.5);
  r.nees_p95 = stats::Quantile(nees, 0.95);
  r.truth_in_95 = n > 0 ? in / n : nan;
  r.nees_xy_median = stats::Quantile(nees_xy, 0.5);
  r.truth_in_95_xy = n > 0 ? in_xy / n : nan;
  r.cloud_nees_median = stats::Quantile(cloud, 0.5);
  r.cloud_truth_in_95 = n > 0 ? in_cloud / n : nan;
  return r;
}

}  // namespace

ConsistencyReport ConsistencyTrack::Report() const { return ReportOf(samples_); }

std::string ConsistencyTrack::Csv() const {
  std::string text =
      "time_s,err_x,err_y,err_theta,sigma_x,sigma_y,sigma_theta,nees,nees_xy,cloud_sigma_x,"
      "cloud_sigma_y,cloud_sigma_theta,cloud_nees\n";
  char line[384];
  for (const NeesSample& s : samples_) {
    std::snprintf(
        line, sizeof line, "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6g,%.6g,%.6f,%.6f,%.6f,%.6g\n",
        s.time_s, s.error.x(), s.error.y(), s.error.z(), s.sigma.x(), s.sigma.y(), s.sigma.z(),
        s.nees, s.nees_xy, s.cloud_sigma.x(), s.cloud_sigma.y(), s.cloud_sigma.z(), s.cloud_nees);
    text += line;
  }
  return text;
}

void AddConsistencyKeys(const ConsistencyReport& r, Json* json, const std::string& prefix,
                        bool cloud) {
  Json& j = *json;
  j[prefix + "nees_mean"] = r.nees_mean;
  j[prefix + "nees_median"] = r.nees_median;
  j[prefix + "nees_p95"] = r.nees_p95;
  j[prefix + "truth_in_95"] = r.truth_in_95;
  j[prefix + "nees_xy_median"] = r.nees_xy_median;
  j[prefix + "truth_in_95_xy"] = r.truth_in_95_xy;
  if (!cloud) return;
  j[prefix + "cloud_nees_median"] = r.cloud_nees_median;
  j[prefix + "cloud_truth_in_95"] = r.cloud_truth_in_95;
}

RelationConsistency ScoreRelations(const std::vector<Relation>& relations,
                                   const std::vector<TimedPose>& trajectory,
                                   const std::vector<std::size_t>& updates, const DriftModel& drift,
                                   double tolerance_s) {
  const TrajectoryIndex index(trajectory);
  RelationConsistency r;
  r.relations = relations.size();
  std::vector<NeesSample> samples;
  for (const Relation& rel : relations) {
    const long a = index.IndexOf(rel.t1, tolerance_s), b = index.IndexOf(rel.t2, tolerance_s);
    if (a < 0 || b < 0) {
      ++r.missing;
      continue;
    }
    const std::size_t ua = updates.at(static_cast<std::size_t>(a));
    const std::size_t ub = updates.at(static_cast<std::size_t>(b));
    const Eigen::Matrix3d cov =
        ua == ub ? Eigen::Matrix3d::Zero() : drift.RelativeCovariance(ua, ub);
    if (!(cov.determinant() > 0.0)) {
      ++r.same_update;
      continue;
    }
    const Pose2 e = rel.delta.inverse() * Between(trajectory[static_cast<std::size_t>(a)].pose,
                                                  trajectory[static_cast<std::size_t>(b)].pose);
    const Eigen::Vector3d v(e.x, e.y, NormalizeAngle(e.theta));
    NeesSample n;
    n.time_s = rel.t2;
    n.error = v;
    n.sigma = cov.diagonal().cwiseSqrt();
    n.nees = v.dot(cov.ldlt().solve(v));
    const Eigen::Vector2d vxy = v.head<2>();
    n.nees_xy = vxy.dot(cov.topLeftCorner<2, 2>().ldlt().solve(vxy));
    n.cloud_sigma = n.sigma;
    n.cloud_nees = n.nees;
    samples.push_back(n);
  }
  r.figures = ReportOf(samples);
  return r;
}

void AddRelationConsistencyKeys(const RelationConsistency& r, Json* json) {
  (*json)["relation_nees_scored"] = r.figures.updates;
  (*json)["relation_nees_same_update"] = r.same_update;
  AddConsistencyKeys(r.figures, json, "relation_", /*cloud=*/false);
}

std::string ConsistencyLine(const ConsistencyReport& r) {
  char text[320];
  std::snprintf(text, sizeof text,
                "NEES (3 DOF, consistent: 3) median %.3g, mean %.3g, p95 %.3g; truth in the 95 %% "
                "region %.1f %% of %zu updates (x-y: median %.3g, %.1f %%; the particle cloud "
                "alone: median %.3g, %.1f %%)",
                r.nees_median, r.nees_mean, r.nees_p95, 100.0 * r.truth_in_95, r.updates,
                r.nees_xy_median, 100.0 * r.truth_in_95_xy, r.cloud_nees_median,
                100.0 * r.cloud_truth_in_95);
  return text;
}

std::string PlotNees(const std::string& csv, const std::string& png, const std::string& title) {
  if (!HaveGnuplot()) return "gnuplot is not installed";
  const std::string tmp = png + ".tmp";
  return RunGnuplot("out = " + GnuplotString(tmp) + "\ndata = " + GnuplotString(csv) +
                        "\ntitle = " + GnuplotString(title) + "\n" + kNeesPlotGp,
                    tmp, png, /*show_messages=*/false);
}

}  // namespace rbpf::mapper
