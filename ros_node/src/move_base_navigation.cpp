#include "move_base_navigation.h"

#include <nav_msgs/Path.h>

#include <cmath>

#include "ros_types.h"

namespace rbpf::ros_node {

using exploration::NavStatus;

MoveBaseNavigation::MoveBaseNavigation(ros::NodeHandle& nh, const std::string& action,
                                       const std::string& map_frame, double progress_timeout_s)
    : client_(action, /*spin_thread=*/false),
      plan_pub_(nh.advertise<nav_msgs::Path>("plan", 1, /*latch=*/true)),
      map_frame_(map_frame),
      progress_timeout_s_(progress_timeout_s) {}

void MoveBaseNavigation::SendGoal(const mapper::Pose2& goal,
                                  const std::vector<Eigen::Vector2d>& path) {
  const ros::Time now = ros::Time::now();
  goal_map_ = map_T_grid_ * goal;
  nav_msgs::Path plan;
  plan.header.stamp = now;
  plan.header.frame_id = map_frame_;
  for (const Eigen::Vector2d& p : path) {
    geometry_msgs::PoseStamped ps;
    ps.header = plan.header;
    ps.pose = PoseMsg(map_T_grid_ * mapper::Pose2{p.x(), p.y(), 0.0});
    plan.poses.push_back(ps);
  }
  plan_pub_.publish(plan);
  move_base_msgs::MoveBaseGoal g;
  g.target_pose.header = plan.header;
  g.target_pose.pose = PoseMsg(goal_map_);
  client_.sendGoal(g);
  status_ = NavStatus::kActive;
  best_distance_ = std::numeric_limits<double>::infinity();
  progress_time_ = now;
}

void MoveBaseNavigation::Cancel() {
  if (status_ != NavStatus::kActive) return;
  client_.cancelGoal();
  status_ = NavStatus::kPreemptedByUs;
}

bool MoveBaseNavigation::StartEscape(double /*toward*/) {
  for (auto it = track_.rbegin(); it != track_.rend(); ++it) {
    if ((*it - robot_).norm() < 1.0) continue;
    const double heading = std::atan2(it->y() - robot_.y(), it->x() - robot_.x());
    move_base_msgs::MoveBaseGoal g;
    g.target_pose.header.stamp = ros::Time::now();
    g.target_pose.header.frame_id = map_frame_;
    g.target_pose.pose = PoseMsg({it->x(), it->y(), heading});
    client_.sendGoal(g);
    escaping_ = true;
    escape_ok_ = false;
    ROS_INFO("rbpf_explore: no plan starts here; back to (%.2f, %.2f) along the track", it->x(),
             it->y());
    return true;
  }
  return false;
}

void MoveBaseNavigation::Tick(const mapper::Pose2& robot, const ros::Time& now) {
  robot_ = robot.translation();
  if (track_.empty() || (track_.back() - robot_).norm() >= 0.1) track_.push_back(robot_);
  if (track_.size() > 1000) track_.erase(track_.begin(), track_.begin() + 200);
  using State = actionlib::SimpleClientGoalState;
  if (escaping_) {
    const State e = client_.getState();
    if (e.isDone()) {
      escaping_ = false;
      escape_ok_ = e == State::SUCCEEDED;
    }
    return;
  }
  if (status_ != NavStatus::kActive) return;
  const State s = client_.getState();
  if (s == State::SUCCEEDED) {
    status_ = NavStatus::kSucceeded;
  } else if (s == State::ABORTED || s == State::REJECTED || s == State::LOST) {
    status_ = NavStatus::kAbortedUnreachable;
  } else if (s == State::PREEMPTED || s == State::RECALLED) {
    status_ = NavStatus::kAbortedUnreachable;  // preempted by someone else: not by us
  }
  if (status_ != NavStatus::kActive) return;
  const double d = (robot.translation() - goal_map_.translation()).norm();
  if (d < best_distance_ - 0.1) {
    best_distance_ = d;
    progress_time_ = now;
  } else if ((now - progress_time_).toSec() > progress_timeout_s_) {
    client_.cancelGoal();
    status_ = NavStatus::kAbortedStuck;
  }
}

}  // namespace rbpf::ros_node
