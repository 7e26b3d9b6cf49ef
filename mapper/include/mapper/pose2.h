#pragma once

#include <Eigen/Core>
#include <cmath>

namespace rbpf::mapper {

// Wraps an angle to (-pi, pi].
inline double NormalizeAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

// A rigid transform in the plane, `parent_T_child`: translation and heading (rad).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Eigen::Vector2d translation() const { return {x, y}; }

  // this ⊕ other: `other` expressed in this pose's frame, returned in the parent frame.
  Pose2 operator*(const Pose2& other) const;
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const;
  Pose2 inverse() const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {-c * x - s * y, s * x - c * y, NormalizeAngle(-theta)};
  }
};

// A pose's transform of points with its cosine and sine computed once, for mapping many points.
// Pose2's products are defined through it, so both give the same values.
struct PointTransform {
  explicit PointTransform(const Pose2& pose)
      : x(pose.x), y(pose.y), c(std::cos(pose.theta)), s(std::sin(pose.theta)) {}
  Eigen::Vector2d operator()(const Eigen::Vector2d& p) const {
    return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
  }
  double x, y, c, s;
};

inline Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& p) const {
  return PointTransform(*this)(p);
}
inline Pose2 Pose2::operator*(const Pose2& other) const {
  const Eigen::Vector2d t = PointTransform(*this)(other.translation());
  return {t.x(), t.y(), NormalizeAngle(theta + other.theta)};
}

// a⁻¹ ⊕ b: the pose of b expressed in a's frame.
inline Pose2 Between(const Pose2& a, const Pose2& b) { return a.inverse() * b; }

}  // namespace rbpf::mapper
