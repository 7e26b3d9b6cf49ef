// Where a mapper's scans come from: a CARMEN log (carmen_log.h), a ROS bag (ros_io/bag.h), ...
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "mapper/laser_scan.h"

namespace rbpf::mapper {

// A stream of laser scans, each with the odometry pose of the robot when it was taken. Input that
// cannot be used (a malformed line, a scan without odometry) is skipped and counted, or in a
// source's strict mode thrown as InputError.
class ScanSource {
 public:
  virtual ~ScanSource() = default;
  // The next scan; nullopt at the end.
  virtual std::optional<LaserScan> Next() = 0;
  virtual std::size_t scans_read() const = 0;
  // Fraction of the input consumed so far, for progress display.
  virtual double Fraction() = 0;
  virtual std::size_t malformed() const = 0;
  // "where: reason" of the first input skipped, empty if none.
  virtual const std::string& first_malformed() const = 0;
};

// The odometry check every scan source applies: a scan whose odometry moved more than
// `max_step_m` from the previous scan's (a glitch, a reset, a corrupt record) is malformed, and
// the odometry after it is re-based to continue from before the jump, so that the jump counts as
// no motion: a reset costs one scan, a single wild one two (it and the one jumping back).
class OdometryJumps {
 public:
  explicit OdometryJumps(double max_step_m) : max_step_m_(max_step_m) {}
  // Re-bases scan->odom; at a jump throws std::invalid_argument with the reason.
  void Check(LaserScan* scan);

 private:
  double max_step_m_;
  std::optional<Pose2> previous_raw_;  // odometry of the previous scan, as read
  Pose2 rebase_;                       // applied to the odometry after a jump
  bool rebased_ = false;
};

}  // namespace rbpf::mapper
