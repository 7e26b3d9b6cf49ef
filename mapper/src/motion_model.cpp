// Odometry motion model: GMapping motionmodel.cpp (drawFromMotion), as used by the proposal of
// Grisetti, Stachniss, Burgard, IEEE T-RO 2007, eq. (9) and (15)-(18) for p(x_t | x_{t-1}, u).
#include "mapper/motion_model.h"

#include <algorithm>
#include <cmath>

namespace rbpf::mapper {

Eigen::Vector3d MotionModel::Sigmas(const Pose2& u) const {
  const double ax = std::abs(u.x), ay = std::abs(u.y), at = std::abs(u.theta);
  const double sxy = 0.3 * srr_;
  return {std::max(min_xy_, srr_ * ax + srt_ * at + sxy * ay),
          std::max(min_xy_, srr_ * ay + srt_ * at + sxy * ax),
          std::max(min_theta_, stt_ * at + str_ * std::sqrt(ax * ax + ay * ay))};
}

Pose2 MotionModel::Sample(const Pose2& prev, const Pose2& u, std::mt19937_64& rng) const {
  const Eigen::Vector3d s = Sigmas(u);
  std::normal_distribution<double> n(0.0, 1.0);
  const Pose2 noisy{u.x + s.x() * n(rng), u.y + s.y() * n(rng),
                    NormalizeAngle(u.theta + s.z() * n(rng))};
  return prev * noisy;
}

double MotionModel::LogDensity(const Pose2& prev, const Pose2& u, const Pose2& x) const {
  const Eigen::Vector3d s = Sigmas(u);
  const Pose2 d = Between(prev, x);
  const Eigen::Vector3d r((d.x - u.x) / s.x(), (d.y - u.y) / s.y(),
                          NormalizeAngle(d.theta - u.theta) / s.z());
  return -0.5 * r.squaredNorm() - std::log(s.prod()) - 1.5 * std::log(2.0 * M_PI);
}

}  // namespace rbpf::mapper
