#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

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

// The simulator's implementation: the pure-pursuit follower on the estimated pose, then a turn in
// place to the goal's heading (a frontier goal faces the unknown, which a laser with less than
// 360 degrees of view must look at).
class SimNavigation : public Navigation {
 public:
  SimNavigation(const sim::FollowerOptions& follower, const sim::RobotOptions& robot,
                double check_step_m, double progress_timeout_s);

  void SendGoal(const Pose2& goal, const std::vector<Eigen::Vector2d>& path) override;
  void Cancel() override;
  NavStatus status() const override { return status_; }

  // One control step at simulated time `now_s`: `pose` is the estimated pose (map frame),
  // `free(x, y)` whether the robot fits there on the current map, `collided` whether the last
  // motion was stopped by an obstacle. Returns the velocity command.
  sim::Twist Step(const Pose2& pose, double now_s, const std::function<bool(double, double)>& free,
                  bool collided);

 private:
  sim::PathFollower follower_;
  double max_turn_rate_;
  NavStatus status_ = NavStatus::kIdle;
  bool turning_ = false;
  double goal_heading_ = 0.0, turn_start_s_ = 0.0;
  double now_s_ = 0.0;
};

}  // namespace rbpf::exploration
