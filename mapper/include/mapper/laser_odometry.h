#pragma once

#include <vector>

#include "mapper/laser_scan.h"
#include "mapper/motion_model.h"
#include "mapper/occupancy_grid.h"
#include "mapper/options.h"
#include "mapper/scan_matcher.h"

namespace rbpf::mapper {

// Laser-corrected odometry (Hähnel, Burgard, Fox, Thrun, "An efficient FastSLAM algorithm for
// generating maps of large-scale cyclic environments from raw laser range measurements",
// IROS 2003): every scan is matched against a local map of the most recent scans, in a frame of
// its own, by maximizing log p(z | local map, x) + log p(x | previous pose, odometry step);
// the filter takes the increments of these poses instead of raw odometry. The local map is
// kept current (two alternating hit grids, each spanning `window` scans, as Cartographer's
// submaps), so a scan is never pulled back toward the part of the world mapped earlier.
class LaserOdometry {
 public:
  LaserOdometry(const MapperOptions& options, const ScanMatcher& matcher, const MotionModel& prior);

  // Tracks one scan given the raw odometry step since the previous scan; returns its pose in
  // the laser-odometry frame. The first scan starts the frame at `first_pose`.
  Pose2 Track(const LaserScan& scan, const Pose2& odom_step, const Pose2& first_pose);

  const Pose2& pose() const { return pose_; }

 private:
  void Insert(const LaserScan& scan);

  MapperOptions options_;
  const ScanMatcher& matcher_;
  const MotionModel& prior_;
  OccupancyGrid active_, next_;
  int scans_in_next_ = 0;
  bool started_ = false;
  Pose2 pose_;
};

}  // namespace rbpf::mapper
