#pragma once

#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "mapper/laser_scan.h"
#include "sim/follower.h"
#include "sim/robot.h"
#include "sim/world.h"

namespace rbpf::sim {

// One odometry reading.
struct OdometrySample {
  double t = 0.0;
  Pose2 odom;      // noisy odometry pose (odometry frame = start pose), rounded to 1e-6
  Twist velocity;  // true velocity
  Pose2 truth;
};

// One laser scan, exactly what the mapper consumes, plus the truth.
struct SimScan {
  mapper::LaserScan scan;  // ranges (rounded to mm), angles, robot_T_laser, odom, timestamp
  Pose2 truth;             // true robot pose when the scan was taken
};

struct StepOutput {
  std::optional<OdometrySample> odometry;
  std::optional<SimScan> scan;
  bool collided = false;
};

// The simulated robot in a world: exact kinematics at the world's step, noisy odometry at
// `odometry.rate`, laser scans at `laser.rate` from the true pose (Gaussian range noise, dropped
// beams, "no return" = maxRange). Time starts at 0; step k covers [k dt, (k+1) dt) and reports
// the readings taken at its start, so the first step yields the scan at t = 0. Every noise
// source has its own RNG stream derived from the seed: same world and seed, same output.
class Simulator {
 public:
  Simulator(const World& world, std::uint64_t seed);

  StepOutput Step(const Twist& command);

  double time() const { return static_cast<double>(steps_) * world_.options().step_s; }
  const Pose2& truth() const { return robot_.pose(); }
  const Pose2& odometry() const { return odometry_.pose(); }
  const DiffDrive& robot() const { return robot_; }
  const World& world() const { return world_; }

  // A scan from an arbitrary true pose with this simulator's laser noise (for tests and tools).
  SimScan ScanAt(const Pose2& truth, double t);

 private:
  const World& world_;
  DiffDrive robot_;
  NoisyOdometry odometry_;
  std::mt19937_64 laser_rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::vector<float> angles_;
  long steps_ = 0;
  long odom_period_, laser_period_;
};

// A scripted route: waypoints (world frame) driven in order from the start pose.
struct Route {
  std::vector<Eigen::Vector2d> waypoints;
  double time_limit_s = 7200.0;
};

// Reads route.yaml: `waypoints: [[x, y], ...]` and `timeLimit` (s). Unknown keys and malformed
// waypoints are InputErrors naming the file and line; a waypoint outside the map or where the
// robot does not fit is one too.
Route LoadRoute(const std::string& path, const World& world);

struct RouteResult {
  FollowStatus status = FollowStatus::kIdle;
  double time_s = 0.0, distance_m = 0.0;
  long collisions = 0;
  size_t scans = 0;
  bool timed_out = false;  // the time limit ended it (status still running)
};

// Drives the route with the pure-pursuit follower on the true pose (the route is ground truth),
// checking the path ahead against the true map. Calls `on_odometry` and `on_scan` for every
// reading, in time order. Ends when the route is reached, blocked, stuck or out of time.
RouteResult RunRoute(Simulator& sim, const Route& route,
                     const std::function<void(const OdometrySample&)>& on_odometry,
                     const std::function<void(const SimScan&)>& on_scan);

}  // namespace rbpf::sim
