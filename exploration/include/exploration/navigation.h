// The navigation seam of the decision library: what the goal supervisor asks of a robot's
// navigation (send a goal, cancel it, how it ended, and optionally an escape), with types of its
// own. The simulator's implementation is loop/sim_navigation.h; a robot's stack (move_base behind
// actionlib, nav2) implements the same interface. Also the sensing helpers the supervisor keeps:
// the recent scans' obstacles and the robot's own track.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "exploration/turn.h"
#include "mapper/laser_scan.h"
#include "mapper/pose2.h"

namespace rbpf::exploration {

using mapper::Pose2;

// What became of a goal. "Preempted by us" is kept apart from "aborted: unreachable": a goal we
// replaced with a better one did not fail and must not be set aside (conflating the two is how
// explore_lite over-blacklists). A contact (the base was stopped by an obstacle on the way) and
// "too close" (no motion keeps clear of what the scans see) are aborts the supervisor treats
// apart: the first on the way to a goal does not set the goal aside, the pose estimate being
// off near walls.
enum class NavStatus {
  kIdle,
  kActive,
  kSucceeded,
  kAbortedUnreachable,
  kAbortedContact,
  kAbortedTooClose,
  kAbortedStuck,
  kPreemptedByUs
};
// "idle", "active", "succeeded", "aborted-unreachable", "contact", "too-close",
// "aborted-stuck", "preempted-by-us" (decisions.jsonl's previous_goal_ended)
const char* ToString(NavStatus s);

// The navigation interface the goal supervisor drives. Goals and paths are in the map frame (the
// planner's); a stack that plans its own paths may ignore `path`.
//
// Escapes are optional: a recovery behaviour that moves the robot clear of where it stands (after
// a contact, after a goal that ended without progress, or where no plan starts), in the manner of
// nav2's back-up and spin recoveries. A stack without one (or that runs its own recoveries, as
// move_base does) keeps the defaults, and the supervisor goes on without escaping.
class Navigation {
 public:
  virtual ~Navigation() = default;
  // Pursue `goal` along `path` (its first point where the robot is); replaces any goal pursued.
  virtual void SendGoal(const Pose2& goal, const std::vector<Eigen::Vector2d>& path) = 0;
  virtual void Cancel() = 0;  // an active goal's status becomes kPreemptedByUs
  virtual NavStatus status() const = 0;

  // Starts an escape; `toward`: a preferred heading in the odometry frame (the way back along the
  // robot's track), NaN for none. False when there is none to run now (nothing started).
  virtual bool StartEscape(double toward) {
    (void)toward;
    return false;
  }
  virtual bool escaping() const { return false; }
  // Whether the last escape ended with the robot clear of what it touched.
  virtual bool escape_succeeded() const { return false; }
};

// The heading a robot at `heading` turns to in place at a goal facing `goal_heading`: none when
// the goal's heading is within `tolerance` of its own, else the nearer heading at `tolerance`
// from the goal's (the unknown it faces is then inside the laser's view by the margin that
// `tolerance` leaves; see ExplorerOptions::view_margin_rad).
double TurnInPlaceTarget(double heading, double goal_heading, double tolerance);

// The scan's hits (readings short of "no return") in the robot frame, through robot_T_laser.
std::vector<Eigen::Vector2d> RobotFrameHits(const mapper::LaserScan& scan);

// The obstacle layer of a robot's local costmap (as in ROS navigation and nav2): the endpoints
// of the last few scans, kept in the odometry frame, which holds them where they are relative to
// the robot over a few seconds whatever the error of the pose estimate in the map. The planner's
// costmap and the simulator's follower keep clear of them (a laser with less than 360 degrees of
// view sees beside and behind the robot through the older scans).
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

}  // namespace rbpf::exploration
