// The project's poses and scans as ROS 1 messages and back: the one conversion that the bag
// reader and writer (bag.cpp) and the ROS nodes (ros_node/) share. This header includes ROS
// message headers: include it only where ROS is wanted.
#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/LaserScan.h>

#include <string>

#include "mapper/laser_scan.h"
#include "mapper/pose2.h"

namespace rbpf::ros_io {

double Yaw(const geometry_msgs::Quaternion& q);
geometry_msgs::Quaternion QuaternionOf(double yaw);
mapper::Pose2 PoseOf(const geometry_msgs::Pose& p);
mapper::Pose2 PoseOf(const geometry_msgs::Transform& t);
geometry_msgs::Pose PoseMsg(const mapper::Pose2& p);
geometry_msgs::Transform TransformMsg(const mapper::Pose2& p);
// The transform parent -> child at `stamp`: `p` is the child's pose in the parent's frame.
geometry_msgs::TransformStamped TransformStampedOf(const ros::Time& stamp,
                                                   const std::string& parent,
                                                   const std::string& child,
                                                   const mapper::Pose2& p);
// Odometry: the pose of `base_frame` in `odom_frame` at `stamp` (no covariance, no twist).
nav_msgs::Odometry OdometryMsgOf(const ros::Time& stamp, const std::string& odom_frame,
                                 const std::string& base_frame, const mapper::Pose2& pose);
// A time as the project's logs write it ("%.6f" seconds).
std::string StampText(double t_s);

// A LaserScan message as the mapper's scan (stamp, beams at angle_min + i * angle_increment, the
// readings) with its odometry pose and the laser's mounting: NaN or below range_min -> 0 (no
// reading), +inf or beyond range_max -> range_max (no return).
mapper::LaserScan ScanOf(const sensor_msgs::LaserScan& msg, const mapper::Pose2& odom,
                         const mapper::Pose2& robot_T_laser);
// The mapper's scan as a LaserScan message in `frame`: angle_min and angle_increment from its
// (uniform) beam angles, which come back within a float ulp or so (a float increment cannot
// hold a step such as pi/180 exactly), range_min 0, range_max `range_max_m`.
sensor_msgs::LaserScan LaserScanMsgOf(const mapper::LaserScan& scan, double range_max_m,
                                      const std::string& frame);

}  // namespace rbpf::ros_io
