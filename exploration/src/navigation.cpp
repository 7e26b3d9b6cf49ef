#include "exploration/navigation.h"

#include <algorithm>
#include <cmath>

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

SimNavigation::SimNavigation(const sim::FollowerOptions& follower, const sim::RobotOptions& robot,
                             double check_step_m, double progress_timeout_s)
    : follower_(WithTimeout(follower, progress_timeout_s), robot, check_step_m),
      max_turn_rate_(robot.max_turn_rate) {}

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
                               const std::function<bool(double, double)>& free, bool collided) {
  now_s_ = now_s;
  if (status_ != NavStatus::kActive) return {};
  if (turning_) {
    const double err = mapper::NormalizeAngle(goal_heading_ - pose.theta);
    if (std::abs(err) < 0.15 || now_s - turn_start_s_ > 10.0) {
      status_ = NavStatus::kSucceeded;
      return {};
    }
    return {0.0, std::copysign(std::min(max_turn_rate_, 2.0 * std::abs(err) + 0.1), err)};
  }
  const sim::Twist cmd = follower_.Step(pose, now_s, free, collided);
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

}  // namespace rbpf::exploration
