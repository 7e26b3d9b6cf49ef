// exploration::Navigation over move_base's action (move_base_msgs/MoveBaseAction, actionlib), as
// explore_lite sends its goals. The goal and the planner's path go out in the map frame (the
// path on ~plan for a stack that wants it); actionlib's states come back as NavStatus. A goal
// that brings the robot no closer by 0.1 m within progress_timeout is cancelled and ends
// kAbortedStuck (explore_lite's progress_timeout). Its escape is a goal back the way the robot
// came: the newest point of its own track at least 1 m away (a place it has been, so one
// move_base can reach), for a robot standing where no plan of ours starts.
#pragma once

#include <actionlib/client/simple_action_client.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>

#include <memory>
#include <string>
#include <vector>

#include "exploration/navigation.h"

namespace rbpf::ros_node {

class MoveBaseNavigation : public exploration::Navigation {
 public:
  // `map_T_grid`: the planner's grid frame in the map frame (goals come in the grid frame).
  MoveBaseNavigation(ros::NodeHandle& nh, const std::string& action, const std::string& map_frame,
                     double progress_timeout_s);

  void SetGridFrame(const mapper::Pose2& map_T_grid) { map_T_grid_ = map_T_grid; }
  void SendGoal(const mapper::Pose2& goal, const std::vector<Eigen::Vector2d>& path) override;
  void Cancel() override;
  exploration::NavStatus status() const override { return status_; }
  bool StartEscape(double toward) override;
  bool escaping() const override { return escaping_; }
  bool escape_succeeded() const override { return escape_ok_; }

  // Polls the action and the progress; `robot` in the map frame.
  void Tick(const mapper::Pose2& robot, const ros::Time& now);
  bool WaitForServer(double seconds) { return client_.waitForServer(ros::Duration(seconds)); }

 private:
  actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction> client_;
  ros::Publisher plan_pub_;
  std::string map_frame_;
  double progress_timeout_s_;
  mapper::Pose2 map_T_grid_;
  exploration::NavStatus status_ = exploration::NavStatus::kIdle;
  mapper::Pose2 goal_map_;
  double best_distance_ = 0.0;
  ros::Time progress_time_;
  std::vector<Eigen::Vector2d> track_;  // the robot's positions (map frame), 0.1 m apart
  Eigen::Vector2d robot_{0.0, 0.0};
  bool escaping_ = false, escape_ok_ = false;
};

}  // namespace rbpf::ros_node
