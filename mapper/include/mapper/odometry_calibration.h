#pragma once

#include "mapper/pose2.h"

namespace rbpf::mapper {

// Online estimate of the odometry's systematic errors, in the spirit of Roy and Thrun, "Online
// Self-Calibration for Mobile Robots", ICRA 1999: a heading drift b [rad per metre of odometry
// translation] (unequal wheel radii, a wrong wheel base) and a scale error s [m of error per metre
// of odometry translation] (a wheel radius 1 % too large: s = 0.01 / 1.01), estimated by weighted
// least squares from the filter's own corrections and removed from every odometry increment before
// the motion model sees it.
//
// Model, for a raw increment u = (dx, dy, dθ) with d = |(dx, dy)| and the filter's estimate e of
// the same step (the weighted mean of the particles' proposal means relative to their previous
// poses):
//   dθ − eθ = b · d + noise,  var ∝ (str·d + stt·|dθ|)²  (the motion model's σθ, motion_model.h)
//   d − e∥   = s · d + noise,  var ∝ (srr·d + srt·|dθ|)²  (e∥: e's translation along u's)
// b = Σ dₖ rₖ / vₖ / (P + Σ dₖ² / vₖ), the same for s, where P is a prior of `prior_m` metres of
// straight driving with no error (so a few steps cannot swing the estimate), and every sum decays
// by exp(−d / window_m) per step (the estimate follows a bias that changes over the run). The
// corrected increment turns dθ by −b·d and its translation by −b·d/2 (the heading error at the
// middle of the step) and divides it by 1 + s (to first order in s the exact 1 − s: 6·10⁻⁵ apart
// at s = 0.008).
//
// The scale is optional (odometryCalibration.scale): along a corridor seen lengthwise the scan
// matcher lags the robot a little, and the scale estimate takes that lag for odometry error.
//
// Where the scan pins no pose (a corridor seen lengthwise, a fallback to the motion model) the
// estimate follows the corrected odometry and the residual is what the correction removed: such
// steps confirm the current b and s instead of pulling them to zero.
class OdometryCalibration {
 public:
  // srr, srt, str, stt: the mapper's motion model (their ratios weight the steps). scale: also
  // estimate and remove the scale error (else it is estimated but not used: scale_error() 0).
  OdometryCalibration(double window_m, double prior_m, bool scale, double srr, double srt,
                      double str, double stt);

  // `u` with the current estimate of the systematic errors removed.
  Pose2 Correct(const Pose2& u) const;
  // One step: the raw odometry increment and the filter's estimate of the same step.
  void Observe(const Pose2& u, const Pose2& estimated);

  double heading_drift_rad_per_m() const { return heading_.Value(); }
  double scale_error() const { return scale_on_ ? scale_.Value() : 0.0; }

 private:
  // One weighted least-squares fit of r = k · d (the header's sums): a step of length d with
  // residual r and noise σ adds d·r/σ² and d²/σ²; Decay forgets by a factor.
  struct Sums {
    double num = 0.0, den = 0.0, prior = 0.0;
    double Value() const { return num / (prior + den); }
    void Decay(double factor) {
      num *= factor;
      den *= factor;
    }
    void Add(double d, double r, double sigma) {
      num += d * r / (sigma * sigma);
      den += d * d / (sigma * sigma);
    }
  };
  double window_m_;
  bool scale_on_;
  double srr_, srt_, str_, stt_;
  Sums heading_, scale_;
};

}  // namespace rbpf::mapper
