#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "mapper/pose2.h"

namespace rbpf::mapper {

// One laser scan with the odometry pose of the robot when it was taken.
struct LaserScan {
  std::vector<float> ranges_m;    // one per beam
  std::vector<float> angles_rad;  // beam directions in the laser frame, counter-clockwise
  Pose2 robot_T_laser;            // laser mounting in the robot frame
  Pose2 odom;                     // odometry pose of the robot (odometry frame)
  double timestamp_s = 0.0;       // ipc_timestamp
  std::string timestamp_text;     // ipc_timestamp exactly as written in the log
  std::size_t line = 0;           // line number in the log (1-based), 0 if not from a file
};

}  // namespace rbpf::mapper
