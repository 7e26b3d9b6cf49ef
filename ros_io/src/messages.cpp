#include "ros_io/messages.h"

#include <cmath>
#include <cstdio>

namespace rbpf::ros_io {

using mapper::Pose2;

double Yaw(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

geometry_msgs::Quaternion QuaternionOf(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

Pose2 PoseOf(const geometry_msgs::Pose& p) {
  return {p.position.x, p.position.y, Yaw(p.orientation)};
}

Pose2 PoseOf(const geometry_msgs::Transform& t) {
  return {t.translation.x, t.translation.y, Yaw(t.rotation)};
}

geometry_msgs::Pose PoseMsg(const Pose2& p) {
  geometry_msgs::Pose m;
  m.position.x = p.x;
  m.position.y = p.y;
  m.orientation = QuaternionOf(p.theta);
  return m;
}

geometry_msgs::Transform TransformMsg(const Pose2& p) {
  geometry_msgs::Transform t;
  t.translation.x = p.x;
  t.translation.y = p.y;
  t.rotation = QuaternionOf(p.theta);
  return t;
}

geometry_msgs::TransformStamped TransformStampedOf(const ros::Time& stamp,
                                                   const std::string& parent,
                                                   const std::string& child, const Pose2& p) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform = TransformMsg(p);
  return t;
}

nav_msgs::Odometry OdometryMsgOf(const ros::Time& stamp, const std::string& odom_frame,
                                 const std::string& base_frame, const Pose2& pose) {
  nav_msgs::Odometry o;
  o.header.stamp = stamp;
  o.header.frame_id = odom_frame;
  o.child_frame_id = base_frame;
  o.pose.pose = PoseMsg(pose);
  return o;
}

std::string StampText(double t_s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6f", t_s);
  return b;
}

mapper::LaserScan ScanOf(const sensor_msgs::LaserScan& msg, const Pose2& odom,
                         const Pose2& robot_T_laser) {
  mapper::LaserScan s;
  s.timestamp_s = msg.header.stamp.toSec();
  s.timestamp_text = StampText(s.timestamp_s);
  s.odom = odom;
  s.robot_T_laser = robot_T_laser;
  s.max_range_m = msg.range_max;
  const size_t n = msg.ranges.size();
  s.angles_rad.resize(n);
  s.ranges_m.resize(n);
  for (size_t i = 0; i < n; ++i) {
    s.angles_rad[i] =
        static_cast<float>(double{msg.angle_min} + static_cast<double>(i) * msg.angle_increment);
    const float r = msg.ranges[i];
    s.ranges_m[i] = std::isnan(r) || r < msg.range_min ? 0.0f
                    : r > msg.range_max                ? msg.range_max
                                                       : r;
  }
  return s;
}

sensor_msgs::LaserScan LaserScanMsgOf(const mapper::LaserScan& scan, double range_max_m,
                                      const std::string& frame) {
  sensor_msgs::LaserScan s;
  s.header.stamp = ros::Time().fromSec(std::max(0.0, scan.timestamp_s));
  s.header.frame_id = frame;
  const std::size_t n = scan.angles_rad.size();
  s.angle_min = n ? scan.angles_rad.front() : 0.0f;
  s.angle_max = n ? scan.angles_rad.back() : 0.0f;
  s.angle_increment =
      n > 1 ? static_cast<float>((double{scan.angles_rad.back()} - scan.angles_rad.front()) /
                                 static_cast<double>(n - 1))
            : 0.0f;
  s.range_min = 0.0f;
  s.range_max = static_cast<float>(range_max_m);
  s.ranges = scan.ranges_m;
  return s;
}

}  // namespace rbpf::ros_io
