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
  return Density(*this, prev, u)(x);
}

MotionModel::Density::Density(const MotionModel& model, const Pose2& prev, const Pose2& u)
    : u_(u),
      prev_inverse_(prev.inverse()),
      from_prev_(prev_inverse_),
      sigmas_(model.Sigmas(u)),
      log_sigmas_(std::log(sigmas_.prod())) {}

double MotionModel::Density::operator()(const Pose2& x) const {
  // d = Between(prev, x) = prev⁻¹ ⊕ x, as Pose2's product computes it (through PointTransform).
  const Eigen::Vector2d dp = from_prev_(x.translation());
  const double d_theta = NormalizeAngle(prev_inverse_.theta + x.theta);
  const Eigen::Vector3d r((dp.x() - u_.x) / sigmas_.x(), (dp.y() - u_.y) / sigmas_.y(),
                          NormalizeAngle(d_theta - u_.theta) / sigmas_.z());
  return -0.5 * r.squaredNorm() - log_sigmas_ - 1.5 * std::log(2.0 * M_PI);
}

}  // namespace rbpf::mapper
