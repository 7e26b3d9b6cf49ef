#pragma once

#include <cstdint>
#include <random>

#include "sim/world.h"

namespace rbpf::sim {

// A velocity command or state: translational v [m/s], rotational w [rad/s].
struct Twist {
  double v = 0.0, w = 0.0;
};

// Exact differential-drive motion over `dt` at constant (v, w): an arc of radius v/w, or a
// straight line when w = 0 (Siegwart & Nourbakhsh, Introduction to Autonomous Mobile Robots,
// sec. 3.2; Thrun et al., Probabilistic Robotics, eq. 5.9).
Pose2 IntegrateArc(const Pose2& p, double v, double w, double dt);

// The true robot: a disc with velocity and acceleration limits, moved in exact arcs at a fixed
// step. Each step's motion is checked against the world in sub-steps of at most half a cell; a
// motion that would collide is stopped at the last free sub-step with the velocity zeroed, and
// one collision is counted per contact (a robot pushing into a wall for many steps counts once).
// A disc can always turn in place, so a blocked step still applies its rotation.
class DiffDrive {
 public:
  DiffDrive(const World& world, const Pose2& start);

  // Advances `dt` toward the command. Returns true when the motion was stopped by an obstacle.
  bool Step(const Twist& command, double dt);

  const Pose2& pose() const { return pose_; }
  const Twist& velocity() const { return velocity_; }
  long collisions() const { return collisions_; }
  double distance() const { return distance_; }

 private:
  const World& world_;
  Pose2 pose_;
  Twist velocity_;
  long collisions_ = 0;
  bool in_contact_ = false;
  double distance_ = 0.0;
};

// Wheel odometry with the odometry motion model of Thrun et al., Probabilistic Robotics,
// table 5.6 (sample_motion_model_odometry), plus systematic errors: the true motion of each
// interval, decomposed into (rot1, trans, rot2), is scaled by 1 + scaleError, given
// headingDrift * |trans| of extra rotation, and corrupted with zero-mean Gaussians
//   rot_k' = rot_k + N(0, alpha1 rot_k^2 + alpha2 trans^2),
//   trans' = trans + N(0, alpha3 trans^2 + alpha4 (rot1^2 + rot2^2)),
// and the result is composed onto the odometry pose. Backward motion is handled as a negative
// translation (so rot1 stays small).
class NoisyOdometry {
 public:
  NoisyOdometry(const OdometryNoiseOptions& options, const Pose2& start, std::uint64_t seed);

  // Closes an interval: `truth` is the true pose now.
  void Update(const Pose2& truth);
  const Pose2& pose() const { return pose_; }

 private:
  OdometryNoiseOptions options_;
  Pose2 pose_, last_truth_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// A seed for the stream `purpose` of `seed` (SplitMix64), so each noise source has its own.
std::uint64_t SimStreamSeed(std::uint64_t seed, std::uint64_t purpose);

}  // namespace rbpf::sim
