#include "sim/carmen_writer.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "mapper/carmen_log.h"

namespace rbpf::sim {

namespace {
constexpr const char* kHost = "rbpf-sim";

void Append(std::string& out, const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  out += buf;
}
void AppendPose(std::string& out, const Pose2& p) {
  Append(out, " %.6f", p.x);
  Append(out, " %.6f", p.y);
  Append(out, " %.6f", p.theta);
}
void AppendStamp(std::string& out, const std::string& stamp) {
  out += ' ';
  out += stamp;
  out += ' ';
  out += kHost;
  out += ' ';
  out += stamp;
  out += '\n';
}
std::string Stamp(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", t);
  return buf;
}
}  // namespace

CarmenLogWriter::CarmenLogWriter(const LaserOptions& laser, const std::vector<std::string>& header)
    : laser_(laser) {
  const std::vector<float> angles = laser.Angles();
  const std::vector<float> carmen =
      mapper::DefaultBeamAngles(angles.size(), mapper::BeamAngles::kCarmen);
  flaser_ = carmen.size() == angles.size();
  for (size_t i = 0; flaser_ && i < angles.size(); ++i)
    flaser_ = std::abs(carmen[i] - angles[i]) < 1e-5f;
  if (flaser_) {
    logged_angles_ = carmen;
  } else {
    // As the reader computes them from the printed start angle and resolution.
    std::string start, step;
    Append(start, "%.9f", laser.StartAngle());
    Append(step, "%.9f", laser.Step());
    const double a0 = std::strtod(start.c_str(), nullptr), d = std::strtod(step.c_str(), nullptr);
    for (size_t i = 0; i < angles.size(); ++i)
      logged_angles_.push_back(static_cast<float>(a0 + static_cast<double>(i) * d));
  }
  text_ =
      "# CARMEN Logfile\n"
      "# file format is one message per line\n"
      "# message_name [message contents] ipc_timestamp ipc_hostname logger_timestamp\n"
      "# message formats defined: PARAM ODOM FLASER ROBOTLASER1 TRUEPOS\n"
      "# ODOM x y theta tv rv accel\n"
      "# FLASER num_readings [range_readings] x y theta odom_x odom_y odom_theta\n"
      "# ROBOTLASER1 laser_type start_angle field_of_view angular_resolution maximum_range "
      "accuracy remission_mode num_readings [range_readings] num_remissions laser_pose_x "
      "laser_pose_y laser_pose_theta robot_pose_x robot_pose_y robot_pose_theta laser_tv "
      "laser_rv forward_safety_dist side_safety_dist turn_axis\n"
      "# TRUEPOS true_x true_y true_theta odom_x odom_y odom_theta\n";
  for (const auto& h : header) text_ += "# " + h + "\n";
  text_ += "PARAM robot_frontlaser_offset";
  Append(text_, " %.6f", laser.offset_x_m);
  AppendStamp(text_, Stamp(0.0));
  text_ += "PARAM robot_front_laser_max";
  Append(text_, " %.6f", laser.max_range_m);
  AppendStamp(text_, Stamp(0.0));
}

void CarmenLogWriter::Odometry(const OdometrySample& o) {
  text_ += "ODOM";
  AppendPose(text_, o.odom);
  Append(text_, " %.6f", o.velocity.v);
  Append(text_, " %.6f", o.velocity.w);
  text_ += " 0.000000";
  AppendStamp(text_, Stamp(o.t));
}

void CarmenLogWriter::Scan(const SimScan& s) {
  const mapper::LaserScan& scan = s.scan;
  const Pose2 laser_pose = scan.odom * scan.robot_T_laser;
  if (flaser_) {
    text_ += "FLASER ";
    text_ += std::to_string(scan.ranges_m.size());
    for (float r : scan.ranges_m) Append(text_, " %.3f", r);
    AppendPose(text_, laser_pose);
    AppendPose(text_, scan.odom);
  } else {
    text_ += "ROBOTLASER1 0";
    Append(text_, " %.9f", laser_.StartAngle());
    Append(text_, " %.6f", laser_.fov_rad);
    Append(text_, " %.9f", laser_.Step());
    Append(text_, " %.6f", laser_.max_range_m);
    Append(text_, " %.6f", laser_.noise_m);
    text_ += " 0 ";
    text_ += std::to_string(scan.ranges_m.size());
    for (float r : scan.ranges_m) Append(text_, " %.3f", r);
    text_ += " 0";
    AppendPose(text_, laser_pose);
    AppendPose(text_, scan.odom);
    text_ += " 0.000000 0.000000 0.000000 0.000000 0.000000";
  }
  AppendStamp(text_, scan.timestamp_text);
  text_ += "TRUEPOS";
  AppendPose(text_, s.truth);
  AppendPose(text_, scan.odom);
  AppendStamp(text_, scan.timestamp_text);

  truth_ += scan.timestamp_text;
  AppendPose(truth_, s.truth);
  truth_ += '\n';
}

}  // namespace rbpf::sim
