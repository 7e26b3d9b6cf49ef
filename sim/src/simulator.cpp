#include "sim/simulator.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "mapper/error.h"
#include "mapper/yaml_config.h"

namespace rbpf::sim {

using mapper::InputError;

namespace {
double Round(double v, double unit) { return std::round(v / unit) * unit; }
Pose2 RoundPose(const Pose2& p) {
  return {Round(p.x, 1e-6), Round(p.y, 1e-6), Round(p.theta, 1e-6)};
}
long Period(double rate_hz, double step_s) {
  return std::max(1L, std::lround(1.0 / (rate_hz * step_s)));
}
}  // namespace

Simulator::Simulator(const World& world, std::uint64_t seed)
    : world_(world),
      robot_(world, world.options().start),
      odometry_(world.options().odometry, world.options().start, seed),
      laser_rng_(SimStreamSeed(seed, 2)),
      angles_(world.options().laser.Angles()),
      odom_period_(Period(world.options().odometry.rate_hz, world.options().step_s)),
      laser_period_(Period(world.options().laser.rate_hz, world.options().step_s)) {}

SimScan Simulator::ScanAt(const Pose2& truth, double t) {
  const LaserOptions& l = world_.options().laser;
  SimScan out;
  out.truth = truth;
  mapper::LaserScan& s = out.scan;
  s.angles_rad = angles_;
  s.robot_T_laser = {l.offset_x_m, 0.0, 0.0};
  s.max_range_m = l.max_range_m;
  s.timestamp_s = Round(t, 1e-6);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", t);
  s.timestamp_text = buf;
  const Pose2 laser = truth * s.robot_T_laser;
  s.ranges_m.resize(angles_.size());
  for (size_t i = 0; i < angles_.size(); ++i) {
    const double r = world_.CastRay(laser.x, laser.y, laser.theta + angles_[i], l.max_range_m);
    const double noise = normal_(laser_rng_);
    const bool drop = uniform_(laser_rng_) < l.drop_probability;
    double reading = l.max_range_m;  // no return
    if (r < l.max_range_m && !drop)
      reading = std::clamp(r + l.noise_m * noise, 0.0, l.max_range_m - 1e-3);
    s.ranges_m[i] = static_cast<float>(Round(reading, 1e-3));
  }
  return out;
}

StepOutput Simulator::Step(const Twist& command) {
  StepOutput out;
  const double t = time();
  const bool odom_tick = steps_ % odom_period_ == 0;
  const bool laser_tick = steps_ % laser_period_ == 0;
  if (steps_ > 0 && (odom_tick || laser_tick)) odometry_.Update(robot_.pose());
  if (odom_tick)
    out.odometry = OdometrySample{Round(t, 1e-6), RoundPose(odometry_.pose()), robot_.velocity(),
                                  robot_.pose()};
  if (laser_tick) {
    out.scan = ScanAt(robot_.pose(), t);
    out.scan->scan.odom = RoundPose(odometry_.pose());
  }
  out.collided = robot_.Step(command, world_.options().step_s);
  ++steps_;
  return out;
}

Route LoadRoute(const std::string& path, const World& world) {
  mapper::StrictConfig cfg("waypoints: []\ntimeLimit: 7200.0\n", "route defaults");
  cfg.MergeFile(path);
  Route route;
  route.time_limit_s = cfg.GetDouble("timeLimit");
  if (!(route.time_limit_s > 0.0 && route.time_limit_s <= 1e6))
    throw InputError(cfg.Where("timeLimit") + " must be in (0, 1e6] s");
  const YAML::Node list = cfg.GetNode("waypoints");
  for (const auto& item : list) {
    const std::string where =
        path + (item.Mark().line >= 0 ? ":" + std::to_string(item.Mark().line + 1) : "");
    if (!item.IsSequence() || item.size() != 2)
      throw InputError(where + ": key 'waypoints': each waypoint must be [x, y]");
    Eigen::Vector2d w;
    try {
      w = {item[0].as<double>(), item[1].as<double>()};
    } catch (const YAML::Exception&) {
      throw InputError(where + ": key 'waypoints': coordinates must be numbers");
    }
    if (!std::isfinite(w.x()) || !std::isfinite(w.y()))
      throw InputError(where + ": key 'waypoints': coordinates must be finite");
    const Eigen::Vector2i c = world.CellOf(w.x(), w.y());
    if (!world.map().Inside(c.x(), c.y()))
      throw InputError(where + ": waypoint (" + std::to_string(w.x()) + ", " +
                       std::to_string(w.y()) + ") is outside the map");
    if (world.DiscCollides(w.x(), w.y(), world.options().robot.radius_m))
      throw InputError(where + ": waypoint (" + std::to_string(w.x()) + ", " +
                       std::to_string(w.y()) + ") puts the robot inside an obstacle");
    route.waypoints.push_back(w);
  }
  if (route.waypoints.empty())
    throw InputError(path + ": key 'waypoints' must list at least one point");
  return route;
}

RouteResult RunRoute(Simulator& sim, const Route& route,
                     const std::function<void(const OdometrySample&)>& on_odometry,
                     const std::function<void(const SimScan&)>& on_scan) {
  const World& world = sim.world();
  PathFollower follower(world.options().follower, world.options().robot, 0.5 * world.resolution());
  std::vector<Eigen::Vector2d> path;
  path.emplace_back(sim.truth().x, sim.truth().y);
  for (const auto& w : route.waypoints) path.push_back(w);
  follower.SetPath(path, 0.0);
  const double radius = world.options().robot.radius_m;
  const auto free = [&](double x, double y) { return !world.DiscCollides(x, y, radius); };
  RouteResult result;
  bool collided = false;
  while (sim.time() < route.time_limit_s) {
    const Twist cmd = follower.Step(sim.truth(), sim.time(), free, collided);
    if (follower.status() != FollowStatus::kRunning) break;
    const StepOutput out = sim.Step(cmd);
    collided = out.collided;
    if (out.odometry && on_odometry) on_odometry(*out.odometry);
    if (out.scan) {
      ++result.scans;
      if (on_scan) on_scan(*out.scan);
    }
  }
  result.status = follower.status();
  result.timed_out = result.status == FollowStatus::kRunning;
  result.time_s = sim.time();
  result.distance_m = sim.robot().distance();
  result.collisions = sim.robot().collisions();
  return result;
}

}  // namespace rbpf::sim
