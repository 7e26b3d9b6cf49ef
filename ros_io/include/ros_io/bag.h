// ROS 1 bag files in and out (rosbag_storage, Debian 12's librosbag-dev), for rbpf-slam --bag and
// rbpf-sim --bag. No ROS header is included here: the adapter is bag.cpp.
//
// In: sensor_msgs/LaserScan on a scan topic, and the odometry either as nav_msgs/Odometry on an
// odometry topic or as the transform odom_frame -> base_frame on /tf (tf2_msgs/TFMessage), as
// GMapping takes it. The laser's mounting is the transform base_frame -> the scan's frame_id on
// /tf_static or /tf (identity when the scan is in base_frame). Each scan gets the odometry pose
// at its header stamp, interpolated between the two odometry messages around it (linear in x
// and y, the heading along the shorter arc), as tf's lookupTransform does.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "mapper/laser_scan.h"
#include "mapper/scan_source.h"

namespace rbpf::ros_io {

struct BagTopics {
  std::string scan = "/scan";
  std::string odom = "/odom";  // nav_msgs/Odometry; "tf": odom_frame -> base_frame on /tf
  std::string odom_frame = "odom", base_frame = "base_link";
  std::string laser_frame = "laser";  // the writer's scan frame_id
};

struct BagReaderOptions {
  BagTopics topics;
  bool strict = false;  // the first unusable scan is an InputError, not skipped
  // A scan whose odometry messages around it are further apart than this has no odometry [s].
  double max_odometry_gap_s = 0.5;
  // A scan whose odometry moved more than this from the previous scan's is malformed, and the
  // odometry after it is re-based (mapper::OdometryJumps; the mapper's maxOdometryStep) [m].
  double max_odometry_step_m = 5.0;
};

// Reads the scans of a bag in stamp order. Throws InputError when the file cannot be opened or
// is not a bag, when the scan topic or the odometry is missing or of another type, and when the
// laser's mounting is not in the bag. A scan without odometry around its stamp (before the first
// odometry message, after the last, or in a gap), with an odometry jump, or with a malformed
// field (NaN angles, no beams) is skipped and counted. The bag is read in a child process, so
// that a corrupt bag on which rosbag_storage itself crashes is an InputError too: construct the
// reader before starting threads. Readings that are NaN or below range_min become 0 (no
// reading); +inf and readings above range_max become range_max (no return).
class BagReader : public mapper::ScanSource {
 public:
  BagReader(const std::string& path, const BagReaderOptions& options);
  ~BagReader() override;

  std::optional<mapper::LaserScan> Next() override;
  std::size_t scans_read() const override;
  double Fraction() override;
  std::size_t malformed() const override;
  const std::string& first_malformed() const override;
  std::size_t odom_read() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes scans as a bag: each scan on the scan topic (frame laser_frame; ranges, angle_min and
// angle_increment from its angles, range_max), its odometry pose at the same stamp on the
// odometry topic (nav_msgs/Odometry, odom_frame -> base_frame) and on /tf, and the laser's
// mounting (scan.robot_T_laser) once on /tf_static. Close() (or the destructor) finishes the
// file.
class BagWriter {
 public:
  BagWriter(const std::string& path, const BagTopics& topics = {});
  ~BagWriter();
  void Write(const mapper::LaserScan& scan, double range_max_m);
  void Close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The odometry pose at `t` between poses a (at ta) and b (at tb), ta <= t <= tb: linear in x and
// y, the heading along the shorter arc. Exposed for tests.
mapper::Pose2 Interpolate(const mapper::Pose2& a, double ta, const mapper::Pose2& b, double tb,
                          double t);

}  // namespace rbpf::ros_io
