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
  double max_range_m = 0.0;       // the sensor's maximum range when the log states it, else 0
  double timestamp_s = 0.0;       // ipc_timestamp
  std::string timestamp_text;     // ipc_timestamp exactly as written in the log
  std::size_t line = 0;           // line number in the log (1-based), 0 if not from a file
};

// The cosine and sine of each beam angle of `scan` (std::cos/std::sin of the angle as a double).
// Consecutive scans of one laser share their angles, so each thread keeps the last angles it was
// asked for and their directions: the reference stays valid until this thread's next call.
struct BeamDirections {
  std::vector<float> angles_rad;
  std::vector<double> cos, sin;
};
const BeamDirections& DirectionsOf(const LaserScan& scan);

// Readings at or beyond this are "no return": the configured maxRange, lowered to the sensor's
// own maximum range when the log states it (ROBOTLASER1, PARAM robot_front_laser_max).
inline double NoReturnRange(const LaserScan& scan, double max_range_m) {
  return scan.max_range_m > 0.0 && scan.max_range_m < max_range_m ? scan.max_range_m : max_range_m;
}

}  // namespace rbpf::mapper
