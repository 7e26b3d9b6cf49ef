// The simulator's side of the navigation seam (exploration/navigation.h): a velocity-level
// navigation for the simulated robot, in the manner of a ROS navigation stack's local planner
// and recoveries. The goal supervisor sends it goals; the loop steps it and drives the simulated
// robot with its commands.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "exploration/navigation.h"
#include "exploration/navigation_grid.h"
#include "exploration/turn.h"
#include "mapper/laser_scan.h"
#include "mapper/pose2.h"
#include "sim/follower.h"
#include "sim/robot.h"

namespace rbpf::loop {

using exploration::NavStatus;
using mapper::Pose2;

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

// What the simulated robot reports at a control step.
struct SimRobotState {
  double now_s = 0.0;
  Pose2 odom;             // odometry pose
  Pose2 estimate;         // estimated pose (map frame)
  sim::Twist velocity;    // the base's measured velocity
  bool collided = false;  // the last motion was stopped by an obstacle
};

// The simulator's navigation: the pure-pursuit follower on the estimated pose, checked against
// the planner's costmap (`costmap`, may be null: no map check) and the recent scans' hits, then
// a turn in place toward the goal's heading until it is within `heading_tolerance` (a frontier
// goal faces the unknown, which a laser with less than 360 degrees of view must look at). Its
// escapes are ContactRecovery's, on the latest scan.
class SimNavigation : public exploration::Navigation {
 public:
  SimNavigation(const sim::FollowerOptions& follower, const sim::RobotOptions& robot,
                double check_step_m, double progress_timeout_s,
                double heading_tolerance = exploration::kMinTurnTolerance_rad,
                const exploration::Costmap* costmap = nullptr);

  void SendGoal(const Pose2& goal, const std::vector<Eigen::Vector2d>& path) override;
  void Cancel() override;
  NavStatus status() const override { return status_; }
  // An escape needs a scan to plan on.
  bool StartEscape(double toward) override;
  bool escaping() const override { return recovery_.active(); }
  bool escape_succeeded() const override { return recovery_.succeeded(); }

  // One control step: the escape's command while one runs, else the goal's while it is active,
  // else none. A contact before the current goal was sent is not this goal's.
  sim::Twist Step(const SimRobotState& robot);
  // What the robot sensed after the step: its odometry pose, and the scan taken if any.
  void Sensed(const Pose2& odom, const mapper::LaserScan* scan);

 private:
  // The goal's command (the follower, then the turn at the goal), with the contact `collided`.
  sim::Twist GoalStep(const SimRobotState& robot, bool collided);
  // The costmap cell under (x, y), or -1 where there is no map to say (then anything goes).
  long CellAt(double x, double y) const;

  sim::PathFollower follower_;
  double max_turn_rate_, heading_tolerance_, radius_m_;
  const exploration::Costmap* costmap_;
  NavStatus status_ = NavStatus::kIdle;
  bool turning_ = false;
  double goal_heading_ = 0.0, turn_start_s_ = 0.0;
  bool contact_cleared_ = false;  // a goal was sent since the last Step
  // A goal sent and not stepped yet: its path, for the follower at the first step.
  bool start_pending_ = false;
  std::vector<Eigen::Vector2d> pending_path_;
  // Free for the follower near the start of a goal, on the way out of the spot it was sent from:
  // within exempt_m_ of goal_start_ (the estimate at the goal's first step).
  Eigen::Vector2d goal_start_{0.0, 0.0};
  double exempt_m_;
  std::function<bool(double, double)> free_, arc_free_;
  // What the recent scans saw, for the follower's arcs and the escapes.
  exploration::ScanObstacles obstacles_;
  Pose2 odom_T_map_, odom_;
  sim::ScanCheck scans_;
  ContactRecovery recovery_;
  std::optional<mapper::LaserScan> last_scan_;
  const mapper::LaserScan* fresh_scan_ = nullptr;  // the scan of the last step, if any
};

}  // namespace rbpf::loop
