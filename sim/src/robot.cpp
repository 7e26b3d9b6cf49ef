#include "sim/robot.h"

#include <algorithm>
#include <cmath>

namespace rbpf::sim {

std::uint64_t SimStreamSeed(std::uint64_t seed, std::uint64_t purpose) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + purpose * 0xBF58476D1CE4E5B9ULL + 0x1234567ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

Pose2 IntegrateArc(const Pose2& p, double v, double w, double dt) {
  const double dth = w * dt;
  if (std::abs(dth) < 1e-9) {
    return {p.x + v * dt * std::cos(p.theta + 0.5 * dth),
            p.y + v * dt * std::sin(p.theta + 0.5 * dth), mapper::NormalizeAngle(p.theta + dth)};
  }
  const double r = v / w;
  return {p.x + r * (std::sin(p.theta + dth) - std::sin(p.theta)),
          p.y - r * (std::cos(p.theta + dth) - std::cos(p.theta)),
          mapper::NormalizeAngle(p.theta + dth)};
}

DiffDrive::DiffDrive(const World& world, const Pose2& start) : world_(world), pose_(start) {}

namespace {
double Approach(double current, double target, double max_delta) {
  return current + std::clamp(target - current, -max_delta, max_delta);
}
}  // namespace

bool DiffDrive::Step(const Twist& command, double dt) {
  const RobotOptions& r = world_.options().robot;
  const double v_cmd = std::clamp(command.v, -r.max_speed, r.max_speed);
  const double w_cmd = std::clamp(command.w, -r.max_turn_rate, r.max_turn_rate);
  velocity_.v = Approach(velocity_.v, v_cmd, r.max_accel * dt);
  velocity_.w = Approach(velocity_.w, w_cmd, r.max_turn_accel * dt);

  const double half_cell = 0.5 * world_.resolution();
  const int substeps =
      std::max(1, static_cast<int>(std::ceil(std::abs(velocity_.v) * dt / half_cell)));
  const double h = dt / substeps;
  Pose2 p = pose_;
  bool blocked = false;
  for (int s = 0; s < substeps; ++s) {
    const Pose2 next = IntegrateArc(p, velocity_.v, velocity_.w, h);
    if (velocity_.v != 0.0 && world_.DiscCollides(next.x, next.y, r.radius_m)) {
      blocked = true;
      // Keep the rotation of the remaining sub-steps; stop the translation.
      p.theta = mapper::NormalizeAngle(p.theta + velocity_.w * h * (substeps - s));
      break;
    }
    distance_ += std::hypot(next.x - p.x, next.y - p.y);
    p = next;
  }
  pose_ = p;
  if (blocked) {
    velocity_.v = 0.0;
    if (!in_contact_) ++collisions_;
    in_contact_ = true;
  } else if (velocity_.v != 0.0) {
    in_contact_ = false;
  }
  return blocked;
}

NoisyOdometry::NoisyOdometry(const OdometryNoiseOptions& options, const Pose2& start,
                             std::uint64_t seed)
    : options_(options), pose_(start), last_truth_(start), rng_(SimStreamSeed(seed, 1)) {}

void NoisyOdometry::Update(const Pose2& truth) {
  const double dx = truth.x - last_truth_.x, dy = truth.y - last_truth_.y;
  double trans = std::hypot(dx, dy);
  double rot1 = 0.0;
  if (trans > 1e-9) {
    rot1 = mapper::NormalizeAngle(std::atan2(dy, dx) - last_truth_.theta);
    if (std::abs(rot1) > 0.5 * M_PI) {  // backward motion
      rot1 = mapper::NormalizeAngle(rot1 + M_PI);
      trans = -trans;
    }
  }
  const double rot2 = mapper::NormalizeAngle(truth.theta - last_truth_.theta - rot1);
  last_truth_ = truth;
  const OdometryNoiseOptions& o = options_;
  const double t2 = trans * trans;
  // Always draw three numbers, so the stream does not depend on the motion.
  const double n1 = normal_(rng_), n2 = normal_(rng_), n3 = normal_(rng_);
  const double r1 = rot1 + n1 * std::sqrt(o.alpha1 * rot1 * rot1 + o.alpha2 * t2);
  const double tr = (1.0 + o.scale_error) * trans +
                    n2 * std::sqrt(o.alpha3 * t2 + o.alpha4 * (rot1 * rot1 + rot2 * rot2));
  const double r2 = rot2 + o.heading_drift_rad_per_m * std::abs(trans) +
                    n3 * std::sqrt(o.alpha1 * rot2 * rot2 + o.alpha2 * t2);
  pose_.x += tr * std::cos(pose_.theta + r1);
  pose_.y += tr * std::sin(pose_.theta + r1);
  pose_.theta = mapper::NormalizeAngle(pose_.theta + r1 + r2);
}

}  // namespace rbpf::sim
