#include "exploration/navigation.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rbpf::exploration {

const char* ToString(NavStatus s) {
  switch (s) {
    case NavStatus::kIdle:
      return "idle";
    case NavStatus::kActive:
      return "active";
    case NavStatus::kSucceeded:
      return "succeeded";
    case NavStatus::kAbortedUnreachable:
      return "aborted-unreachable";
    case NavStatus::kAbortedContact:
      return "contact";
    case NavStatus::kAbortedTooClose:
      return "too-close";
    case NavStatus::kAbortedStuck:
      return "aborted-stuck";
    case NavStatus::kPreemptedByUs:
      return "preempted-by-us";
  }
  return "?";
}

double TurnInPlaceTarget(double heading, double goal_heading, double tolerance) {
  const double err = mapper::NormalizeAngle(goal_heading - heading);
  if (std::abs(err) <= tolerance) return heading;
  return mapper::NormalizeAngle(goal_heading - std::copysign(tolerance, err));
}

ScanObstacles::ScanObstacles(int scans, double range_m) : scans_(scans), range_m_(range_m) {}

std::vector<Eigen::Vector2d> RobotFrameHits(const mapper::LaserScan& scan) {
  std::vector<Eigen::Vector2d> hits;
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double a = scan.angles_rad[i], r = scan.ranges_m[i];
    if (!(r > 0.0) || (scan.max_range_m > 0.0 && r >= scan.max_range_m)) continue;
    hits.push_back(scan.robot_T_laser * Eigen::Vector2d(r * std::cos(a), r * std::sin(a)));
  }
  return hits;
}

void ScanObstacles::Add(const mapper::LaserScan& scan) {
  std::vector<Eigen::Vector2d> hits;
  for (const Eigen::Vector2d& in_robot : RobotFrameHits(scan))
    if (in_robot.norm() <= range_m_) hits.push_back(scan.odom * in_robot);
  if (static_cast<int>(kept_.size()) >= scans_) kept_.erase(kept_.begin());
  kept_.push_back(std::move(hits));
}

double ScanObstacles::Clearance(const Eigen::Vector2d& p) const {
  double d2 = std::numeric_limits<double>::infinity();
  for (const auto& hits : kept_)
    for (const Eigen::Vector2d& h : hits) d2 = std::min(d2, (h - p).squaredNorm());
  return std::sqrt(d2);
}

std::vector<Eigen::Vector2d> ScanObstacles::Points() const {
  std::vector<Eigen::Vector2d> all;
  for (const auto& hits : kept_) all.insert(all.end(), hits.begin(), hits.end());
  return all;
}

void OdometryTrail::Add(const Eigen::Vector2d& p) {
  if (!points_.empty() && (p - points_.back()).norm() < 0.1) return;
  if (points_.size() >= 500) points_.erase(points_.begin(), points_.begin() + 100);
  points_.push_back(p);
}

double OdometryTrail::HeadingBack(const Eigen::Vector2d& from, double distance_m) const {
  for (auto it = points_.rbegin(); it != points_.rend(); ++it)
    if ((*it - from).norm() >= distance_m)
      return std::atan2(it->y() - from.y(), it->x() - from.x());
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace rbpf::exploration
