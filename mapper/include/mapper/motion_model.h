#pragma once

#include <Eigen/Core>
#include <random>

#include "mapper/pose2.h"

namespace rbpf::mapper {

// Odometry motion model in GMapping's form (Grisetti et al. 2007; GMapping motionmodel.cpp).
// The odometry increment u = (dx, dy, dθ), expressed in the previous robot frame, is corrupted
// by independent zero-mean Gaussian noise in that frame, then composed onto the previous pose:
//   σx = srr·|dx| + srt·|dθ| + 0.3·srr·|dy|
//   σy = srr·|dy| + srt·|dθ| + 0.3·srr·|dx|
//   σθ = stt·|dθ| + str·√(dx² + dy²)
// (each σ floored, by default at kMinSigmaXy / kMinSigmaTheta, so the density stays proper when
// standing still).
// Naming: we follow GMapping's header comments and ROS wiki — srr: translation from translation,
// srt: translation from rotation, str: rotation from translation, stt: rotation from rotation.
// GMapping's *code* uses str where this says srt and vice versa; so GMapping's srt=0.2, str=0.1
// correspond to our srt=0.1, str=0.2 (our defaults).
class MotionModel {
 public:
  static constexpr double kMinSigmaXy = 1e-3;
  static constexpr double kMinSigmaTheta = 5e-4;

  MotionModel(double srr, double srt, double str, double stt, double min_sigma_xy = kMinSigmaXy,
              double min_sigma_theta = kMinSigmaTheta)
      : srr_(srr),
        srt_(srt),
        str_(str),
        stt_(stt),
        min_xy_(min_sigma_xy),
        min_theta_(min_sigma_theta) {}

  // Standard deviations (x, y, θ) of the noise on increment `u`.
  Eigen::Vector3d Sigmas(const Pose2& u) const;

  // prev ⊕ (u + noise).
  Pose2 Sample(const Pose2& prev, const Pose2& u, std::mt19937_64& rng) const;

  // log p(x | prev, u) of the model above (a Gaussian in the increment coordinates).
  double LogDensity(const Pose2& prev, const Pose2& u, const Pose2& x) const;

  // log p(x | prev, u) for many x with prev and u fixed (a climb, the proposal's samples): the
  // values of LogDensity, with what depends on prev and u alone computed once.
  class Density {
   public:
    Density(const MotionModel& model, const Pose2& prev, const Pose2& u);
    double operator()(const Pose2& x) const;

   private:
    Pose2 u_, prev_inverse_;
    PointTransform from_prev_;  // x's position in prev's frame: Between(prev, x)
    Eigen::Vector3d sigmas_;
    double log_sigmas_;
  };

 private:
  double srr_, srt_, str_, stt_;
  double min_xy_, min_theta_;
};

}  // namespace rbpf::mapper
