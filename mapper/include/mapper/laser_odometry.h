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
  explicit LaserOdometry(const MapperOptions& options);

  // Tracks the next scan of the stream (scans in order, every one of them); returns its pose in
  // the laser-odometry frame, which starts at the first scan's odometry pose. Scans taken
  // without odometry motion are not matched again. Independent of the particle filter, so it
  // may run in another thread, ahead of it.
  Pose2 Track(const LaserScan& scan);

  const Pose2& pose() const { return pose_; }

 private:
  void Insert(const LaserScan& scan);

  MapperOptions options_;
  ScanMatcher matcher_;
  MotionModel prior_;  // the motion model with the odometryCorrection floors
  Pose2 last_odom_;
  OccupancyGrid active_, next_;
  int scans_in_next_ = 0;
  bool started_ = false;
  Pose2 pose_;
};

}  // namespace rbpf::mapper
