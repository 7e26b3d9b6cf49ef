#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <vector>

#include "exploration/turn.h"
#include "mapper/laser_scan.h"
#include "mapper/pose2.h"
#include "sim/follower.h"

namespace rbpf::exploration {

using mapper::Pose2;

// What became of a goal. "Preempted by us" is kept apart from "aborted: unreachable": a goal we
// replaced with a better one did not fail and must not be set aside (conflating the two is how
// explore_lite over-blacklists).
enum class NavStatus {
  kIdle,
  kActive,
  kSucceeded,
  kAbortedUnreachable,
  kAbortedStuck,
  kPreemptedByUs
};
const char* ToString(NavStatus s);

// The small navigation interface the exploration loop drives; a ROS or other stack implements
// it to plug in (send goal, cancel, status).
class Navigation {
 public:
  virtual ~Navigation() = default;
  virtual void SendGoal(const Pose2& goal, const std::vector<Eigen::Vector2d>& path) = 0;
  virtual void Cancel() = 0;  // status becomes kPreemptedByUs
  virtual NavStatus status() const = 0;
};

// The heading a robot at `heading` turns to in place at a goal facing `goal_heading`: none when
// the goal's heading is within `tolerance` of its own, else the nearer heading at `tolerance`
// from the goal's (the unknown it faces is then inside the laser's view by the margin that
// `tolerance` leaves; see ExplorerOptions::view_margin_rad).
double TurnInPlaceTarget(double heading, double goal_heading, double tolerance);

// The simulator's implementation: the pure-pursuit follower on the estimated pose, then a turn in
// place toward the goal's heading until it is within `heading_tolerance` (a frontier goal faces
// the unknown, which a laser with less than 360 degrees of view must look at).
class SimNavigation : public Navigation {
 public:
  SimNavigation(const sim::FollowerOptions& follower, const sim::RobotOptions& robot,
                double check_step_m, double progress_timeout_s,
                double heading_tolerance = kMinTurnTolerance_rad);

  void SendGoal(const Pose2& goal, const std::vector<Eigen::Vector2d>& path) override;
  void Cancel() override;
  NavStatus status() const override { return status_; }
  // The goal was aborted because no arc kept clear of what the scans saw.
  bool too_close() const {
    return status_ == NavStatus::kAbortedUnreachable && follower_.blocked_by_scans();
  }

  // One control step at simulated time `now_s`: `pose` is the estimated pose (map frame),
  // `free(x, y)` whether the robot fits there on the current map, `collided` whether the last
  // motion was stopped by an obstacle, `arc_free` the check of the arc a command would drive
  // (empty: `free`). Returns the velocity command.
  // `scans` what the recent scans saw (see sim::PathFollower::Step).
  sim::Twist Step(const Pose2& pose, double now_s, const std::function<bool(double, double)>& free,
                  bool collided, const std::function<bool(double, double)>& arc_free = nullptr,
                  const sim::ScanCheck* scans = nullptr);

 private:
  sim::PathFollower follower_;
  double max_turn_rate_, heading_tolerance_;
  NavStatus status_ = NavStatus::kIdle;
  bool turning_ = false;
  double goal_heading_ = 0.0, turn_start_s_ = 0.0;
  double now_s_ = 0.0;
};

// The obstacle layer of a robot's local costmap (as in ROS navigation and nav2): the endpoints
// of the last few scans, kept in the odometry frame, which holds them where they are relative to
// the robot over a few seconds whatever the error of the pose estimate in the map. The follower
// keeps its arcs clear of them (a laser with less than 360 degrees of view sees beside and
// behind the robot through the older scans).
class ScanObstacles {
 public:
  // Keeps the hits of the last `scans` scans within `range_m` of the robot.
  explicit ScanObstacles(int scans = 5, double range_m = 2.0);
  void Add(const mapper::LaserScan& scan);  // at scan.odom, through scan.robot_T_laser
  // Distance from a point (odometry frame) to the nearest kept hit; infinity without any.
  double Clearance(const Eigen::Vector2d& p_odom) const;
  // Every kept hit (odometry frame), oldest scan first.
  std::vector<Eigen::Vector2d> Points() const;

 private:
  int scans_;
  double range_m_;
  std::vector<std::vector<Eigen::Vector2d>> kept_;  // oldest first
};

// The robot's own track in the odometry frame (a point every 0.1 m, the last 50 m): the way
// back out of a pocket it drove into is one it has driven.
class OdometryTrail {
 public:
  void Add(const Eigen::Vector2d& p);
  // The heading from `from` to the newest track point at least `distance_m` away from it, NaN
  // if there is none.
  double HeadingBack(const Eigen::Vector2d& from, double distance_m) const;
  size_t size() const { return points_.size(); }

 private:
  std::vector<Eigen::Vector2d> points_;  // oldest first
};

// The escape from a contact, planned on the latest scan rather than on the map: after a bump
// the estimated pose is off by at least the gap that was not there, so the map cannot be
// trusted this close to a wall, while the scan shows the obstacles where they truly are (as
// nav2's "back up" and "spin" recoveries use the sensors, not the costmap). A disc robot turns in
// place without touching anything, so the escape turns to face the beam direction that the scan
// shows clear for the longest straight drive, then drives that far (at most `drive_m`, slowly).
// With no clear direction in view it turns a quarter turn to look elsewhere, up to four times.
// Given a preferred heading (the way back along the robot's own track, out of a pocket it drove
// into), it first turns until that heading is in view, then prefers the clear direction closest
// to it.
class ContactRecovery {
 public:
  ContactRecovery(double radius_m, double max_turn_rate, double drive_m = 0.3);

  // Starts an escape from the latest scan (robot frame) at odometry pose `odom`; `toward`: a
  // preferred heading in the odometry frame, or NaN for none.
  void Start(const mapper::LaserScan& scan, const Pose2& odom,
             double toward = std::numeric_limits<double>::quiet_NaN());
  bool active() const { return phase_ != Phase::kIdle; }
  // True when the last escape ended with the robot clear of the contact.
  bool succeeded() const { return succeeded_; }
  // One control step on the odometry pose; `scan` is a scan taken since the last step (or
  // null), `collided` whether the last motion was stopped by an obstacle.
  sim::Twist Step(const Pose2& odom, const mapper::LaserScan* scan, bool collided);

  // The straight drive [m] along robot-frame heading `phi` that the scan's endpoints leave free
  // for a disc of `radius` (+ a margin), capped at `max_m`. Exposed for tests.
  static double Clearance(const std::vector<Eigen::Vector2d>& points, double phi, double radius,
                          double max_m);

 private:
  enum class Phase { kIdle, kTurning, kDriving, kLooking };
  void Plan(const mapper::LaserScan& scan, const Pose2& odom);

  double radius_m_, max_turn_rate_, drive_m_;
  Phase phase_ = Phase::kIdle;
  bool succeeded_ = false;
  int looks_ = 0;
  double target_heading_ = 0.0, drive_len_ = 0.0;
  double toward_ = std::numeric_limits<double>::quiet_NaN();
  Pose2 drive_start_;
};

}  // namespace rbpf::exploration
