#include "exploration/navigation.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rbpf::exploration {

const char* ToString(NavStatus s) {
  switch (s) {
    case NavStatus::kIdle:
      return "idle";
    case NavStatus::kActive:
      return "active";
    case NavStatus::kSucceeded:
      return "succeeded";
    case NavStatus::kAbortedUnreachable:
      return "aborted-unreachable";
    case NavStatus::kAbortedStuck:
      return "aborted-stuck";
    case NavStatus::kPreemptedByUs:
      return "preempted-by-us";
  }
  return "?";
}

namespace {
sim::FollowerOptions WithTimeout(sim::FollowerOptions f, double timeout) {
  f.stuck_time_s = timeout;
  return f;
}
}  // namespace

double TurnInPlaceTarget(double heading, double goal_heading, double tolerance) {
  const double err = mapper::NormalizeAngle(goal_heading - heading);
  if (std::abs(err) <= tolerance) return heading;
  return mapper::NormalizeAngle(goal_heading - std::copysign(tolerance, err));
}

SimNavigation::SimNavigation(const sim::FollowerOptions& follower, const sim::RobotOptions& robot,
                             double check_step_m, double progress_timeout_s,
                             double heading_tolerance)
    : follower_(WithTimeout(follower, progress_timeout_s), robot, check_step_m),
      max_turn_rate_(robot.max_turn_rate),
      heading_tolerance_(std::max(kMinTurnTolerance_rad, heading_tolerance)) {}

void SimNavigation::SendGoal(const Pose2& goal, const std::vector<Eigen::Vector2d>& path) {
  follower_.SetPath(path, now_s_);
  status_ = NavStatus::kActive;
  turning_ = false;
  goal_heading_ = goal.theta;
}

void SimNavigation::Cancel() {
  if (status_ == NavStatus::kActive) status_ = NavStatus::kPreemptedByUs;
  follower_.Cancel();
}

sim::Twist SimNavigation::Step(const Pose2& pose, double now_s,
                               const std::function<bool(double, double)>& free, bool collided,
                               const std::function<bool(double, double)>& arc_free,
                               const sim::ScanCheck* scans) {
  now_s_ = now_s;
  if (status_ != NavStatus::kActive) return {};
  if (turning_) {
    const double err = mapper::NormalizeAngle(goal_heading_ - pose.theta);
    if (std::abs(err) < heading_tolerance_ || now_s - turn_start_s_ > 10.0) {
      status_ = NavStatus::kSucceeded;
      return {};
    }
    const double rest = std::abs(err) - heading_tolerance_;  // the turn still to go
    return {0.0, std::copysign(std::min(max_turn_rate_, 2.0 * rest + 0.1), err)};
  }
  const sim::Twist cmd = follower_.Step(pose, now_s, free, collided, arc_free, scans);
  switch (follower_.status()) {
    case sim::FollowStatus::kReached:
      turning_ = true;
      turn_start_s_ = now_s;
      break;
    case sim::FollowStatus::kBlocked:
      status_ = NavStatus::kAbortedUnreachable;
      break;
    case sim::FollowStatus::kStuck:
      status_ = NavStatus::kAbortedStuck;
      break;
    default:
      break;
  }
  return cmd;
}

ScanObstacles::ScanObstacles(int scans, double range_m) : scans_(scans), range_m_(range_m) {}

namespace {
// The scan's hits (readings short of "no return") in the robot frame.
std::vector<Eigen::Vector2d> RobotFrameHits(const mapper::LaserScan& scan) {
  std::vector<Eigen::Vector2d> hits;
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double a = scan.angles_rad[i], r = scan.ranges_m[i];
    if (!(r > 0.0) || (scan.max_range_m > 0.0 && r >= scan.max_range_m)) continue;
    hits.push_back(scan.robot_T_laser * Eigen::Vector2d(r * std::cos(a), r * std::sin(a)));
  }
  return hits;
}
}  // namespace

void ScanObstacles::Add(const mapper::LaserScan& scan) {
  std::vector<Eigen::Vector2d> hits;
  for (const Eigen::Vector2d& in_robot : RobotFrameHits(scan))
    if (in_robot.norm() <= range_m_) hits.push_back(scan.odom * in_robot);
  if (static_cast<int>(kept_.size()) >= scans_) kept_.erase(kept_.begin());
  kept_.push_back(std::move(hits));
}

double ScanObstacles::Clearance(const Eigen::Vector2d& p) const {
  double d2 = std::numeric_limits<double>::infinity();
  for (const auto& hits : kept_)
    for (const Eigen::Vector2d& h : hits) d2 = std::min(d2, (h - p).squaredNorm());
  return std::sqrt(d2);
}

std::vector<Eigen::Vector2d> ScanObstacles::Points() const {
  std::vector<Eigen::Vector2d> all;
  for (const auto& hits : kept_) all.insert(all.end(), hits.begin(), hits.end());
  return all;
}

void OdometryTrail::Add(const Eigen::Vector2d& p) {
  if (!points_.empty() && (p - points_.back()).norm() < 0.1) return;
  if (points_.size() >= 500) points_.erase(points_.begin(), points_.begin() + 100);
  points_.push_back(p);
}

double OdometryTrail::HeadingBack(const Eigen::Vector2d& from, double distance_m) const {
  for (auto it = points_.rbegin(); it != points_.rend(); ++it)
    if ((*it - from).norm() >= distance_m)
      return std::atan2(it->y() - from.y(), it->x() - from.x());
  return std::numeric_limits<double>::quiet_NaN();
}

namespace {
// An escape's drive stops this far short of what its scan leaves clear [m].
constexpr double kStopShort = 0.05;
// An escape looks elsewhere (turns, or plans again on a new scan) at most this many times.
constexpr int kMaxLooks = 4;
}  // namespace

ContactRecovery::ContactRecovery(double radius_m, double max_turn_rate, double drive_m)
    : radius_m_(radius_m), max_turn_rate_(max_turn_rate), drive_m_(drive_m) {}

double ContactRecovery::Clearance(const std::vector<Eigen::Vector2d>& points, double phi,
                                  double radius, double max_m) {
  const Eigen::Vector2d u(std::cos(phi), std::sin(phi));
  const double r = radius + 0.03;
  double d = max_m;
  for (const Eigen::Vector2d& p : points) {
    const double along = p.dot(u);
    if (along <= 0.0) continue;  // behind the direction of travel: the disc moves away from it
    const double lateral = std::abs(u.x() * p.y() - u.y() * p.x());
    if (lateral >= r) continue;
    // The disc centre at distance t along u touches p when |p - t u| = r.
    const double t = along - std::sqrt(r * r - lateral * lateral);
    d = std::min(d, std::max(0.0, t));
  }
  return d;
}

void ContactRecovery::Start(const mapper::LaserScan& scan, const Pose2& odom, double toward) {
  looks_ = 0;
  succeeded_ = false;
  toward_ = toward;
  Plan(scan, odom);
}

void ContactRecovery::Plan(const mapper::LaserScan& scan, const Pose2& odom) {
  const std::vector<Eigen::Vector2d> points = RobotFrameHits(scan);
  double lo = 0.0, hi = 0.0;
  for (const float a : scan.angles_rad) lo = std::min(lo, double{a}), hi = std::max(hi, double{a});
  // Directions well inside the field of view, so that the swept corridor is seen.
  const double margin = 0.25;
  // The preferred heading out of view: turn until it is in view first.
  const bool prefer = std::isfinite(toward_);
  const double pref_phi = prefer ? mapper::NormalizeAngle(toward_ - odom.theta) : 0.0;
  if (prefer && (pref_phi < lo + margin || pref_phi > hi - margin) && looks_ < kMaxLooks) {
    ++looks_;
    phase_ = Phase::kLooking;
    target_heading_ = toward_;
    return;
  }
  double best_phi = 0.0, best = -1.0;
  for (double phi = lo + margin; phi <= hi - margin + 1e-9; phi += 0.0873) {  // 5 degrees
    const double c = Clearance(points, phi, radius_m_, drive_m_ + 0.1);
    // Prefer less turning, or the preferred heading.
    const double value = std::min(c, drive_m_) - 0.05 * std::abs(phi - pref_phi);
    if (value > best) best = value, best_phi = phi;
  }
  const double clear = best >= 0.0 ? Clearance(points, best_phi, radius_m_, drive_m_ + 0.1) : 0.0;
  if (clear >= 0.15) {
    phase_ = Phase::kTurning;
    target_heading_ = mapper::NormalizeAngle(odom.theta + best_phi);
    drive_len_ = std::min(drive_m_, clear - kStopShort);
  } else if (looks_ < kMaxLooks) {
    ++looks_;
    phase_ = Phase::kLooking;
    target_heading_ = mapper::NormalizeAngle(odom.theta + 0.5 * M_PI);
  } else {
    phase_ = Phase::kIdle;  // nothing clear in any direction: give up
  }
}

sim::Twist ContactRecovery::Step(const Pose2& odom, const mapper::LaserScan* scan, bool collided) {
  switch (phase_) {
    case Phase::kIdle:
      return {};
    case Phase::kTurning:
    case Phase::kLooking: {
      const double err = mapper::NormalizeAngle(target_heading_ - odom.theta);
      if (std::abs(err) > 0.05)
        return {0.0, std::copysign(std::min(max_turn_rate_, 2.0 * std::abs(err) + 0.1), err)};
      if (phase_ == Phase::kTurning) {
        phase_ = Phase::kDriving;
        drive_start_ = odom;
        return {};
      }
      // Looked elsewhere: plan again from a scan taken at the new heading.
      if (scan) Plan(*scan, odom);
      return {};
    }
    case Phase::kDriving: {
      const double done = (odom.translation() - drive_start_.translation()).norm();
      // The drive was planned on a scan taken before the turn, which did not see all of the
      // half-plane the disc now sweeps (a wall beside the new heading, out of the old field of
      // view): every scan taken on the way shortens it to what that scan leaves clear.
      if (scan && !collided && done < drive_len_) {
        const double rest = drive_len_ - done;
        const double phi = mapper::NormalizeAngle(target_heading_ - scan->odom.theta);
        const double clear = Clearance(RobotFrameHits(*scan), phi, radius_m_, rest + 0.1);
        drive_len_ = std::min(drive_len_, done + std::max(0.0, clear - kStopShort));
        // Blocked before it got anywhere: plan again on this scan, which sees ahead.
        if (drive_len_ - done < 0.05 && done < 0.1 && looks_ < kMaxLooks) {
          ++looks_;
          Plan(*scan, odom);
          return {};
        }
      }
      if (collided || done >= drive_len_) {
        phase_ = Phase::kIdle;
        succeeded_ = !collided;
        return {};
      }
      const double heading_err = mapper::NormalizeAngle(target_heading_ - odom.theta);
      return {0.15, 1.0 * heading_err};
    }
  }
  return {};
}

}  // namespace rbpf::exploration
