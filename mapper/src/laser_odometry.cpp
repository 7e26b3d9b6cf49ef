// Laser-corrected odometry: Hähnel, Burgard, Fox, Thrun, IROS 2003, Sec. III (scan matching of
// each scan against the recent local map, used as the odometry of the particle filter).
#include "mapper/laser_odometry.h"

#include <cmath>

#include "mapper/rbpf.h"

namespace rbpf::mapper {

LaserOdometry::LaserOdometry(const MapperOptions& options)
    : options_(options),
      matcher_([&options] {
        MapperOptions o = options;  // the particles' climbing, with this search's own depth
        o.iterations = options.odometry_correction.iterations;
        return o;
      }()),
      prior_(options.srr, options.srt, options.str, options.stt,
             options.odometry_correction.min_sigma_xy_m,
             options.odometry_correction.min_sigma_theta_rad),
      active_(GridParamsFrom(options)),
      next_(GridParamsFrom(options)) {}

void LaserOdometry::Insert(const LaserScan& scan) {
  const PointTransform laser(pose_ * scan.robot_T_laser);
  std::vector<Eigen::Vector2d> ends;
  const double no_return = NoReturnRange(scan, options_.max_range_m);
  // With surfaceGap > 0, also the surface between neighbouring beams whose endpoints are closer
  // than surfaceGap times the range. Far beams along a wall seen at a grazing angle end metres
  // apart, and the map's hits thin out with distance from where the robot was; matched against
  // that gradient, a scan is drawn back toward the densely mapped area (a lag along corridors).
  const double dense = options_.odometry_correction.surface_gap;
  bool have_prev = false;
  Eigen::Vector2d prev(0.0, 0.0);
  double prev_r = 0.0;
  const BeamDirections& dir = DirectionsOf(scan);
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (r <= 0.0 || r >= no_return || r > options_.max_usable_range_m) {
      have_prev = false;
      continue;
    }
    const Eigen::Vector2d e = laser(Eigen::Vector2d(r * dir.cos[i], r * dir.sin[i]));
    if (have_prev && dense > 0.0) {
      const double gap = (e - prev).norm();
      if (gap > options_.delta_m && gap < dense * std::min(r, prev_r)) {
        const int n = static_cast<int>(gap / options_.delta_m);
        for (int k = 1; k < n; ++k)
          ends.push_back(prev + (e - prev) * (static_cast<double>(k) / n));
      }
    }
    ends.push_back(e);
    prev = e;
    prev_r = r;
    have_prev = true;
  }
  active_.IntegrateHits(ends);
  next_.IntegrateHits(ends);
  if (++scans_in_next_ >= options_.odometry_correction.window) {
    active_ = std::move(next_);
    next_ = OccupancyGrid(GridParamsFrom(options_));
    scans_in_next_ = 0;
  }
}

Pose2 LaserOdometry::Track(const LaserScan& scan) {
  if (!started_) {
    started_ = true;
    pose_ = last_odom_ = scan.odom;
    Insert(scan);
    return pose_;
  }
  const Pose2 odom_step = Between(last_odom_, scan.odom);
  last_odom_ = scan.odom;
  if (odom_step.translation().norm() <= 1e-6 && std::abs(odom_step.theta) <= 1e-6) return pose_;
  const Pose2 before = pose_;
  pose_ = pose_ * odom_step;
  // Every beamStride-th usable beam (independent of lskip, which thins the particles' matching).
  std::vector<Eigen::Vector2f> points = matcher_.MatchPoints(scan, /*skip=*/0);
  const size_t stride = static_cast<size_t>(options_.odometry_correction.beam_stride);
  size_t kept = 0;
  for (size_t k = 0; k < points.size(); k += stride) points[kept++] = points[k];
  points.resize(kept);
  if (matcher_.Evaluate(active_, pose_, points).valid_beams >= options_.proposal.min_beams) {
    const MotionModel::Density prior(prior_, before, odom_step);
    pose_ = matcher_.Climb(pose_, [&](const Pose2& x) {
      return matcher_.LogLikelihood(active_, x, points) + prior(x);
    });
  }
  Insert(scan);
  return pose_;
}

}  // namespace rbpf::mapper
