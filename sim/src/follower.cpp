#include "sim/follower.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rbpf::sim {

const char* ToString(FollowStatus s) {
  switch (s) {
    case FollowStatus::kIdle:
      return "idle";
    case FollowStatus::kRunning:
      return "running";
    case FollowStatus::kReached:
      return "reached";
    case FollowStatus::kBlocked:
      return "blocked";
    case FollowStatus::kStuck:
      return "stuck";
  }
  return "?";
}

PathFollower::PathFollower(const FollowerOptions& options, const RobotOptions& robot,
                           double check_step_m)
    : options_(options), robot_(robot), check_step_m_(check_step_m) {}

void PathFollower::SetPath(std::vector<Eigen::Vector2d> path, double now_s) {
  path_ = std::move(path);
  cum_.assign(path_.size(), 0.0);
  for (size_t i = 1; i < path_.size(); ++i)
    cum_[i] = cum_[i - 1] + (path_[i] - path_[i - 1]).norm();
  s_proj_ = 0.0;
  best_progress_ = 0.0;
  progress_time_ = now_s;
  status_ = path_.empty() ? FollowStatus::kIdle : FollowStatus::kRunning;
  blocked_by_scans_ = false;
}

Eigen::Vector2d PathFollower::PointAt(double s) const {
  if (s <= 0.0) return path_.front();
  if (s >= cum_.back()) return path_.back();
  const size_t i =
      static_cast<size_t>(std::upper_bound(cum_.begin(), cum_.end(), s) - cum_.begin());
  const double seg = cum_[i] - cum_[i - 1];
  const double t = seg > 0.0 ? (s - cum_[i - 1]) / seg : 0.0;
  return path_[i - 1] + t * (path_[i] - path_[i - 1]);
}

namespace {
// 0, -1, +1, -2, +2, ...: the k-th offset of a search outward from a preferred value.
double Outward(int k) { return (k % 2 ? 1.0 : -1.0) * ((k + 1) / 2); }
}  // namespace

bool PathFollower::ArcKeepsClear(const Pose2& pose, double curvature, double length_m,
                                 const ScanCheck& scans, double need) const {
  Pose2 q = pose;
  for (double s = check_step_m_; s <= length_m + 1e-9; s += check_step_m_) {
    q = IntegrateArc(q, 1.0, curvature, check_step_m_);
    if (scans.clearance(q.x, q.y) < need) return false;
  }
  return true;
}

bool PathFollower::Admissible(const Pose2& pose, const Twist& cmd, const ScanCheck& scans,
                              double need) const {
  // Fox, Burgard, Thrun, "The dynamic window approach to collision avoidance", IEEE RAM 1997,
  // sec. 4.2: the command held for one control period from the base's velocity (within the
  // acceleration limits, as the robot does), then braking at full deceleration, keeps the
  // clearance.
  const double period = 0.2;
  const double max_v = std::max({std::abs(cmd.v), std::abs(scans.velocity.v), 1e-3});
  const double dt = std::min(0.05, check_step_m_ / max_v);
  Twist vel = scans.velocity;
  Pose2 q = pose;
  for (double t = dt; t < period + 10.0; t += dt) {
    const double v_target = t <= period ? cmd.v : 0.0;
    vel.v += std::clamp(v_target - vel.v, -robot_.max_accel * dt, robot_.max_accel * dt);
    vel.w += std::clamp(cmd.w - vel.w, -robot_.max_turn_accel * dt, robot_.max_turn_accel * dt);
    if (vel.v <= 0.0 && t > period) break;  // stopped; turning in place touches nothing
    q = IntegrateArc(q, vel.v, vel.w, dt);
    if (scans.clearance(q.x, q.y) < need) return false;
  }
  return true;
}

Twist PathFollower::Step(const Pose2& pose, double now_s,
                         const std::function<bool(double, double)>& free, bool collided,
                         const std::function<bool(double, double)>& arc_free_in,
                         const ScanCheck* scans) {
  const Twist cmd = PursuitStep(pose, now_s, free, collided, arc_free_in);
  if (status_ != FollowStatus::kRunning || !scans || !scans->clearance ||
      options_.scan_clearance_m <= 0.0 || cmd.v <= 0.0)
    return cmd;  // turning in place touches nothing
  // The arc the command drives, for arcCheck seconds at its speed (at least 0.5 m), must keep
  // clear of what the scans see; where it does not (the pose estimate or the map is off by a
  // few centimetres here), the clear arc of the nearest curvature is driven instead, at the
  // highest speed that is admissible (the dynamic window's choice, Fox et al. 1997, with the
  // pursuit command as the objective).
  const double length = std::max(0.5, cmd.v * options_.arc_check_s);
  // radius + scanClearance; from a pose already closer than that (a contact, a tight door), no
  // closer than now.
  const double need = std::min(robot_.radius_m + options_.scan_clearance_m,
                               scans->clearance(pose.x, pose.y) - 1e-3);
  const double kappa = cmd.w / cmd.v, max_kappa = 1.0 / 0.15;
  for (int k = 0; k <= 80; ++k) {
    const double c = kappa + Outward(k) * (max_kappa / 20.0);
    if (k > 0 && std::abs(c) > max_kappa) continue;
    if (!ArcKeepsClear(pose, c, length, *scans, need)) continue;
    for (const double v : {cmd.v, 0.5 * cmd.v, 0.25 * cmd.v, 0.05}) {
      Twist t{v, c * v};
      if (std::abs(t.w) > robot_.max_turn_rate)
        t = {robot_.max_turn_rate / std::abs(c), std::copysign(robot_.max_turn_rate, c)};
      if (t.v <= cmd.v + 1e-9 && Admissible(pose, t, *scans, need)) return t;
    }
  }
  // No clear arc from this heading: turn in place (a disc touches nothing doing so) toward the
  // heading nearest the path just ahead from which a straight drive is clear; with none, the
  // path is blocked.
  const Eigen::Vector2d near = PointAt(s_proj_ + 0.3) - Eigen::Vector2d(pose.x, pose.y);
  const double a = mapper::NormalizeAngle(std::atan2(near.y(), near.x()) - pose.theta);
  for (int k = 0; k <= 36; ++k) {
    const double phi = mapper::NormalizeAngle(a + Outward(k) * (M_PI / 18));
    if (std::abs(phi) < 0.05) continue;  // this heading: no clear arc
    if (!ArcKeepsClear({pose.x, pose.y, pose.theta + phi}, 0.0, length, *scans, need)) continue;
    return {0.0, std::copysign(std::min(robot_.max_turn_rate, 2.0 * std::abs(phi) + 0.1), phi)};
  }
  status_ = FollowStatus::kBlocked;
  blocked_by_scans_ = true;
  return {};
}

Twist PathFollower::PursuitStep(const Pose2& pose, double now_s,
                                const std::function<bool(double, double)>& free, bool collided,
                                const std::function<bool(double, double)>& arc_free_in) {
  if (status_ != FollowStatus::kRunning) return {};
  const Eigen::Vector2d p(pose.x, pose.y);
  const double total = cum_.back();

  // Projection onto the path within [s - 0.5 m, s + lookahead + 1 m].
  const double lo = s_proj_ - 0.5, hi = s_proj_ + options_.lookahead_m + 1.0;
  double best_d2 = std::numeric_limits<double>::infinity(), best_s = s_proj_;
  for (size_t i = 1; i < path_.size(); ++i) {
    if (cum_[i] < lo || cum_[i - 1] > hi) continue;
    const Eigen::Vector2d a = path_[i - 1], ab = path_[i] - path_[i - 1];
    const double len2 = ab.squaredNorm();
    double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const double s = cum_[i - 1] + t * std::sqrt(len2);
    if (s < lo || s > hi) continue;
    const double d2 = (a + t * ab - p).squaredNorm();
    // Ties (a path that comes back on itself) go to the later point: progress, not a loop.
    if (d2 < best_d2 - 1e-4 || (d2 <= best_d2 + 1e-4 && s > best_s))
      best_d2 = std::min(best_d2, d2), best_s = s;
  }
  s_proj_ = std::max(s_proj_, best_s);

  if ((path_.back() - p).norm() <= options_.goal_tolerance_m &&
      s_proj_ >= total - options_.lookahead_m - options_.goal_tolerance_m) {
    status_ = FollowStatus::kReached;
    return {};
  }
  if (collided) {
    status_ = FollowStatus::kBlocked;
    return {};
  }
  if (free && options_.blocked_lookahead_m > 0.0) {
    // From a robot radius ahead: where the robot stands now is known to hold it.
    const double end = std::min(total, s_proj_ + robot_.radius_m + options_.blocked_lookahead_m);
    for (double s = s_proj_ + robot_.radius_m; s <= end; s += check_step_m_) {
      const Eigen::Vector2d q = PointAt(s);
      if (!free(q.x(), q.y())) {
        status_ = FollowStatus::kBlocked;
        return {};
      }
    }
  }
  if (s_proj_ > best_progress_ + options_.stuck_progress_m) {
    best_progress_ = s_proj_;
    progress_time_ = now_s;
  } else if (now_s - progress_time_ > options_.stuck_time_s) {
    status_ = FollowStatus::kStuck;
    return {};
  }

  // Lookahead point; near the end aim at the end itself.
  const Eigen::Vector2d target = PointAt(s_proj_ + options_.lookahead_m);
  const Eigen::Vector2d d = target - p;
  const double ld = std::max(d.norm(), 1e-6);
  const double alpha = mapper::NormalizeAngle(std::atan2(d.y(), d.x()) - pose.theta);
  const double remaining = std::max(0.0, (path_.back() - p).norm());
  Twist cmd;
  if (std::abs(alpha) > options_.turn_in_place_rad) {
    cmd.w = std::copysign(std::min(robot_.max_turn_rate, 2.0 * std::abs(alpha)), alpha);
    return cmd;
  }
  // Slow down in turns and so as to stop at the end (v^2 = 2 a d).
  double v =
      robot_.max_speed * (1.0 - 0.5 * std::abs(alpha) / std::max(options_.turn_in_place_rad, 1e-3));
  v = std::min(v, std::sqrt(2.0 * 0.5 * robot_.max_accel * remaining) + 0.05);
  const double curvature = 2.0 * std::sin(alpha) / ld;
  double w = curvature * v;
  if (std::abs(w) > robot_.max_turn_rate) {
    v *= robot_.max_turn_rate / std::abs(w);
    w = std::copysign(robot_.max_turn_rate, w);
  }
  cmd.v = v;
  cmd.w = w;
  // The arc this command drives must stay free, else turn in place toward the path first. Not
  // checked where the robot stands in a spot the check calls blocked (it must get out).
  const std::function<bool(double, double)>& arc_free = arc_free_in ? arc_free_in : free;
  if (arc_free && options_.arc_check_s > 0.0 && arc_free(pose.x, pose.y)) {
    const double dt = check_step_m_ / std::max(v, 1e-3);
    Pose2 q = pose;
    for (double t = dt; t <= options_.arc_check_s + 1e-9; t += dt) {
      q = IntegrateArc(q, v, w, dt);
      if (!arc_free(q.x, q.y)) {
        // Face the path just ahead (the path itself is free), then creep along it.
        const Eigen::Vector2d near = PointAt(s_proj_ + 0.2) - p;
        const double a2 = mapper::NormalizeAngle(std::atan2(near.y(), near.x()) - pose.theta);
        if (std::abs(a2) > 0.15)
          cmd = {0.0, std::copysign(std::min(robot_.max_turn_rate, 2.0 * std::abs(a2) + 0.1), a2)};
        else
          cmd = {0.1, a2};
        break;
      }
    }
  }
  return cmd;
}

}  // namespace rbpf::sim
