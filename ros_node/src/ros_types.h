// Conversions between ROS 1 messages and the project's types, for the nodes of ros_node/ (the
// poses and scans are ros_io/messages.h's, which the bags use too).
#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/LaserScan.h>

#include <string>

#include "exploration/suggest.h"
#include "mapper/laser_scan.h"
#include "mapper/occupancy_grid.h"
#include "mapper/pose2.h"
#include "ros_io/messages.h"

namespace rbpf::ros_node {

using mapper::Pose2;

using ros_io::LaserScanMsgOf;
using ros_io::OdometryMsgOf;
using ros_io::PoseMsg;
using ros_io::PoseOf;
using ros_io::QuaternionOf;
using ros_io::ScanOf;
using ros_io::TransformMsg;
using ros_io::TransformStampedOf;

// A ROS occupancy grid as the decision library's MapMessage (the same layout).
exploration::MapMessage MapMessageOf(const nav_msgs::OccupancyGrid& m);
// The observed part of a mapper grid as a ROS occupancy grid (trinary: 100 occupied, 0 free, -1
// unknown), in the grid's own frame.
nav_msgs::OccupancyGrid OccupancyGridOf(const mapper::OccupancyGrid& grid);

}  // namespace rbpf::ros_node
