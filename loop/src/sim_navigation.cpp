#include "loop/sim_navigation.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rbpf::loop {

namespace {

sim::FollowerOptions WithTimeout(sim::FollowerOptions f, double timeout) {
  f.stuck_time_s = timeout;
  return f;
}

// Free for the follower at the start of a goal, on the way out of the tight spot it was sent
// from: the path's first kExemptStart_m, or its first leg (to where the wavefront started, up
// to 1 m away) and kExemptBeyondLeg_m more.
constexpr double kExemptStart_m = 0.6, kExemptBeyondLeg_m = 0.2;

}  // namespace

SimNavigation::SimNavigation(const sim::FollowerOptions& follower, const sim::RobotOptions& robot,
                             double check_step_m, double progress_timeout_s,
                             double heading_tolerance, const exploration::Costmap* costmap)
    : follower_(WithTimeout(follower, progress_timeout_s), robot, check_step_m),
      max_turn_rate_(robot.max_turn_rate),
      heading_tolerance_(std::max(exploration::kMinTurnTolerance_rad, heading_tolerance)),
      radius_m_(robot.radius_m),
      costmap_(costmap),
      exempt_m_(kExemptStart_m),
      recovery_(robot.radius_m, robot.max_turn_rate) {
  // Free for the follower: a passable cell of the current costmap (clear of walls by the radius,
  // half the safety margin and half a cell, as the paths are), or on the way out of the spot the
  // goal was sent from.
  free_ = [this](double x, double y) {
    if ((Eigen::Vector2d(x, y) - goal_start_).norm() < exempt_m_) return true;
    const long i = CellAt(x, y);
    return i < 0 || costmap_->level[static_cast<size_t>(i)] != 0;  // passable
  };
  // The arc a command would drive must not touch a mapped wall (clearance >= radius), on the way
  // out of a tight spot too.
  arc_free_ = [this](double x, double y) {
    const long i = CellAt(x, y);
    return i < 0 || costmap_->clearance_m[static_cast<size_t>(i)] >= radius_m_;
  };
  // A map point goes to the odometry frame through the current estimate (the estimate's error
  // cancels: the robot, the arc and the hits are all where odometry says relative to one
  // another).
  scans_.clearance = [this](double x, double y) {
    return obstacles_.Clearance(odom_T_map_ * Eigen::Vector2d(x, y));
  };
}

long SimNavigation::CellAt(double x, double y) const {
  if (!costmap_ || !costmap_->map || costmap_->map->width == 0) return -1;
  const Eigen::Vector2i c = costmap_->map->CellOf({x, y});
  return costmap_->map->Inside(c.x(), c.y()) ? static_cast<long>(costmap_->map->Index(c.x(), c.y()))
                                             : -1;
}

void SimNavigation::SendGoal(const Pose2& goal, const std::vector<Eigen::Vector2d>& path) {
  // The follower starts on the goal's first step, at that step's time (its progress timer
  // counts from then, not from the last step of the goal before).
  pending_path_ = path;
  status_ = NavStatus::kActive;
  turning_ = false;
  goal_heading_ = goal.theta;
  contact_cleared_ = true;
  start_pending_ = true;
  exempt_m_ = path.size() > 1
                  ? std::max(kExemptStart_m, (path[1] - path[0]).norm() + kExemptBeyondLeg_m)
                  : kExemptStart_m;
}

void SimNavigation::Cancel() {
  if (status_ == NavStatus::kActive) status_ = NavStatus::kPreemptedByUs;
  start_pending_ = false;
  follower_.Cancel();
}

bool SimNavigation::StartEscape(double toward) {
  if (!last_scan_) return false;
  recovery_.Start(*last_scan_, odom_, toward);
  return recovery_.active();
}

void SimNavigation::Sensed(const Pose2& odom, const mapper::LaserScan* scan) {
  odom_ = odom;
  fresh_scan_ = nullptr;
  if (!scan) return;
  last_scan_ = *scan;
  obstacles_.Add(*scan);
  fresh_scan_ = &*last_scan_;
}

sim::Twist SimNavigation::Step(const SimRobotState& robot) {
  // A contact before the current goal was sent is not this goal's failure.
  const bool collided = robot.collided && !contact_cleared_;
  contact_cleared_ = false;
  if (recovery_.active()) return recovery_.Step(robot.odom, fresh_scan_, collided);
  if (status_ != NavStatus::kActive) return {};
  if (start_pending_) {
    follower_.SetPath(std::move(pending_path_), robot.now_s);
    goal_start_ = robot.estimate.translation();
    start_pending_ = false;
  }
  odom_T_map_ = robot.odom * robot.estimate.inverse();
  scans_.velocity = robot.velocity;
  return GoalStep(robot, collided);
}

sim::Twist SimNavigation::GoalStep(const SimRobotState& robot, bool collided) {
  const Pose2& pose = robot.estimate;
  if (turning_) {
    const double err = mapper::NormalizeAngle(goal_heading_ - pose.theta);
    if (std::abs(err) < heading_tolerance_ || robot.now_s - turn_start_s_ > 10.0) {
      status_ = NavStatus::kSucceeded;
      return {};
    }
    const double rest = std::abs(err) - heading_tolerance_;  // the turn still to go
    return {0.0, std::copysign(std::min(max_turn_rate_, 2.0 * rest + 0.1), err)};
  }
  const sim::Twist cmd = follower_.Step(pose, robot.now_s, free_, collided, arc_free_, &scans_);
  switch (follower_.status()) {
    case sim::FollowStatus::kReached:
      turning_ = true;
      turn_start_s_ = robot.now_s;
      break;
    case sim::FollowStatus::kBlocked:
      status_ = collided                       ? NavStatus::kAbortedContact
                : follower_.blocked_by_scans() ? NavStatus::kAbortedTooClose
                                               : NavStatus::kAbortedUnreachable;
      break;
    case sim::FollowStatus::kStuck:
      status_ = NavStatus::kAbortedStuck;
      break;
    default:
      break;
  }
  return cmd;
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
  const std::vector<Eigen::Vector2d> points = exploration::RobotFrameHits(scan);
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
        const double clear =
            Clearance(exploration::RobotFrameHits(*scan), phi, radius_m_, rest + 0.1);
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

}  // namespace rbpf::loop
