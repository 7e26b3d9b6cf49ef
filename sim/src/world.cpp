#include "sim/world.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mapper/distance_transform.h"
#include "mapper/error.h"
#include "mapper/grid_ray.h"
#include "mapper/text.h"
#include "mapper/yaml_config.h"

namespace rbpf::sim {

using mapper::InputError;
using mapper::StrictConfig;

extern const char* const kDefaultWorldYaml;  // generated from config/world_default.yaml

const std::string& DefaultWorldYaml() {
  static const std::string text(kDefaultWorldYaml);
  return text;
}

double LaserOptions::Step() const {
  const bool full = fov_rad >= 2.0 * M_PI - 1e-9;
  return beams > 1 ? (full ? fov_rad / beams : fov_rad / (beams - 1)) : 0.0;
}

double LaserOptions::StartAngle() const {
  return fov_rad >= 2.0 * M_PI - 1e-9 ? -M_PI : -0.5 * fov_rad;
}

std::vector<float> LaserOptions::Angles() const {
  std::vector<float> a(static_cast<size_t>(beams));
  for (int i = 0; i < beams; ++i)
    a[static_cast<size_t>(i)] = static_cast<float>(StartAngle() + i * Step());
  return a;
}

namespace {

std::string Dirname(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

class Checker {
 public:
  explicit Checker(const StrictConfig& cfg) : cfg_(cfg) {}
  double Double(const std::string& key, double lo, double hi, const char* what) const {
    const double v = cfg_.GetDouble(key);
    if (!(v >= lo && v <= hi)) throw InputError(cfg_.Where(key) + " " + what);
    return v;
  }
  double Positive(const std::string& key, double hi = 1e6) const {
    const double v = cfg_.GetDouble(key);
    if (!(v > 0.0 && v <= hi))
      throw InputError(cfg_.Where(key) + " must be > 0 and <= " + Fmt(hi) + ", got " + Fmt(v));
    return v;
  }
  double NonNegative(const std::string& key, double hi = 1e6) const {
    const double v = cfg_.GetDouble(key);
    if (!(v >= 0.0 && v <= hi))
      throw InputError(cfg_.Where(key) + " must be >= 0 and <= " + Fmt(hi) + ", got " + Fmt(v));
    return v;
  }
  static std::string Fmt(double v) { return mapper::Significant(v); }

 private:
  const StrictConfig& cfg_;
};

}  // namespace

WorldOptions LoadWorldOptions(const std::string& world_path, const std::vector<std::string>& sets,
                              std::string* merged_yaml) {
  StrictConfig cfg(DefaultWorldYaml(), "sim/config/world_default.yaml");
  cfg.MergeFile(world_path, "world file");
  for (const auto& s : sets) cfg.Set(s);
  const Checker c(cfg);

  WorldOptions o;
  const std::string map = cfg.GetString("map");
  if (map.empty()) throw InputError(world_path + ": missing key 'map' (the map_server YAML)");
  o.map_yaml = map[0] == '/' ? map : Dirname(world_path) + "/" + map;
  const std::string unknown = cfg.GetString("unknown");
  if (unknown != "occupied" && unknown != "free")
    throw InputError(cfg.Where("unknown") + " must be 'occupied' or 'free', got '" + unknown + "'");
  o.unknown_is_occupied = unknown == "occupied";
  o.occupied_threshold = cfg.GetInt("occupiedThreshold");
  if (o.occupied_threshold < 1 || o.occupied_threshold > 100)
    throw InputError(cfg.Where("occupiedThreshold") + " must be in [1, 100]");
  o.seed = cfg.GetSeed("seed");
  o.start = {cfg.GetDouble("start.x", -1e6, 1e6), cfg.GetDouble("start.y", -1e6, 1e6),
             mapper::NormalizeAngle(cfg.GetDouble("start.theta", -1e6, 1e6))};

  o.robot.radius_m = c.Positive("robot.radius", 10.0);
  o.robot.max_speed = c.Positive("robot.maxSpeed", 20.0);
  o.robot.max_turn_rate = c.Positive("robot.maxTurnRate", 20.0);
  o.robot.max_accel = c.Positive("robot.maxAccel", 100.0);
  o.robot.max_turn_accel = c.Positive("robot.maxTurnAccel", 100.0);

  o.laser.beams = cfg.GetInt("laser.beams");
  if (o.laser.beams < 1 || o.laser.beams > 100000)
    throw InputError(cfg.Where("laser.beams") + " must be in [1, 100000]");
  o.laser.fov_rad = c.Double("laser.fov", 0.0, 360.0, "must be in (0, 360] deg") * M_PI / 180.0;
  if (o.laser.fov_rad <= 0.0) throw InputError(cfg.Where("laser.fov") + " must be > 0");
  o.laser.max_range_m = c.Positive("laser.maxRange", 1000.0);
  o.laser.noise_m = c.NonNegative("laser.noise", 10.0);
  o.laser.drop_probability = c.Double("laser.dropProbability", 0.0, 1.0, "must be in [0, 1]");
  o.laser.rate_hz = c.Positive("laser.rate", 1000.0);
  o.laser.offset_x_m = c.Double("laser.offsetX", -5.0, 5.0, "must be in [-5, 5] m");

  o.odometry.alpha1 = c.NonNegative("odometry.alpha1", 10.0);
  o.odometry.alpha2 = c.NonNegative("odometry.alpha2", 10.0);
  o.odometry.alpha3 = c.NonNegative("odometry.alpha3", 10.0);
  o.odometry.alpha4 = c.NonNegative("odometry.alpha4", 10.0);
  o.odometry.rate_hz = c.Positive("odometry.rate", 1000.0);
  o.odometry.scale_error = c.Double("odometry.scaleError", -0.5, 0.5, "must be in [-0.5, 0.5]");
  o.odometry.heading_drift_rad_per_m =
      c.Double("odometry.headingDrift", -1.0, 1.0, "must be in [-1, 1] rad/m");

  o.follower.lookahead_m = c.Positive("follower.lookahead", 100.0);
  o.follower.goal_tolerance_m = c.Positive("follower.goalTolerance", 100.0);
  o.follower.turn_in_place_rad = c.Double("follower.turnInPlace", 0.0, M_PI, "must be in [0, pi]");
  o.follower.stuck_time_s = c.Positive("follower.stuckTime", 1e5);
  o.follower.stuck_progress_m = c.Positive("follower.stuckProgress", 100.0);
  o.follower.blocked_lookahead_m = c.NonNegative("follower.blockedLookahead", 100.0);
  o.follower.arc_check_s = c.NonNegative("follower.arcCheck", 100.0);
  o.follower.scan_clearance_m = c.NonNegative("follower.scanClearance", 10.0);

  const YAML::Node lm = cfg.GetNode("landmarks");
  for (const auto& item : lm) {
    const std::string where =
        cfg.Where("landmarks") +
        (item.Mark().line >= 0 ? " (item at line " + std::to_string(item.Mark().line + 1) + ")"
                               : std::string());
    if (!item.IsMap()) throw InputError(where + ": each landmark must be {x, y, radius}");
    Landmark l;
    int seen = 0;
    for (const auto& kv : item) {
      const std::string k = kv.first.Scalar();
      double v = 0.0;
      try {
        v = kv.second.as<double>();
      } catch (const YAML::Exception&) {
        throw InputError(where + ": landmark key '" + k + "' must be a number");
      }
      if (!std::isfinite(v)) throw InputError(where + ": landmark key '" + k + "' must be finite");
      if (k == "x")
        l.x = v, seen |= 1;
      else if (k == "y")
        l.y = v, seen |= 2;
      else if (k == "radius")
        l.radius = v, seen |= 4;
      else
        throw InputError(where + ": unknown landmark key '" + k + "' (x, y, radius)");
    }
    if (seen != 7) throw InputError(where + ": a landmark needs x, y and radius");
    if (!(l.radius > 0.0 && l.radius < 100.0))
      throw InputError(where + ": landmark radius must be in (0, 100) m");
    o.landmarks.push_back(l);
  }
  o.step_s = c.Double("step", 1e-4, 0.1, "must be in [0.0001, 0.1] s");
  if (1.0 / o.laser.rate_hz < o.step_s || 1.0 / o.odometry.rate_hz < o.step_s)
    throw InputError(cfg.Where("step") + " must be at most the laser and odometry periods");
  if (merged_yaml) *merged_yaml = cfg.Yaml();
  return o;
}

World::World(WorldOptions options, TruthMap map)
    : options_(std::move(options)),
      map_(std::move(map)),
      cos_o_(std::cos(map_.origin.theta)),
      sin_o_(std::sin(map_.origin.theta)) {
  const size_t n = map_.cells.size();
  map_obstacle_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const int v = map_.cells[i];
    map_obstacle_[i] = v < 0 ? options_.unknown_is_occupied : v >= options_.occupied_threshold;
  }
  obstacle_ = map_obstacle_;
  // The distance transform over map obstacles only (landmarks are checked as exact discs).
  const int w = map_.width;
  edt2_ = mapper::SquaredDistanceTransform(map_obstacle_, map_.width, map_.height);
  // Landmark discs join the obstacle grid (used by flood fill and metrics): every cell whose
  // centre lies in the disc, and the cell of the centre itself (thin poles).
  for (const Landmark& l : options_.landmarks) {
    const Eigen::Vector2d g = ToGrid(l.x, l.y) / map_.resolution;
    const double rc = l.radius / map_.resolution;
    for (int r = static_cast<int>(std::floor(g.y() - rc)); r <= static_cast<int>(g.y() + rc); ++r)
      for (int c = static_cast<int>(std::floor(g.x() - rc)); c <= static_cast<int>(g.x() + rc);
           ++c) {
        if (!map_.Inside(c, r)) continue;
        const double dx = c + 0.5 - g.x(), dy = r + 0.5 - g.y();
        if (dx * dx + dy * dy <= rc * rc) obstacle_[static_cast<size_t>(r) * w + c] = 1;
      }
    const int c = static_cast<int>(std::floor(g.x())), r = static_cast<int>(std::floor(g.y()));
    if (map_.Inside(c, r)) obstacle_[static_cast<size_t>(r) * w + c] = 1;
  }
}

Eigen::Vector2d World::ToGrid(double x, double y) const {
  const double dx = x - map_.origin.x, dy = y - map_.origin.y;
  return {cos_o_ * dx + sin_o_ * dy, -sin_o_ * dx + cos_o_ * dy};
}

Eigen::Vector2d World::FromGrid(double gx, double gy) const {
  return {map_.origin.x + cos_o_ * gx - sin_o_ * gy, map_.origin.y + sin_o_ * gx + cos_o_ * gy};
}

Eigen::Vector2i World::CellOf(double x, double y) const {
  const Eigen::Vector2d g = ToGrid(x, y) / map_.resolution;
  return {static_cast<int>(std::floor(g.x())), static_cast<int>(std::floor(g.y()))};
}

Eigen::Vector2d World::CellCenter(int col, int row) const {
  return FromGrid((col + 0.5) * map_.resolution, (row + 0.5) * map_.resolution);
}

bool World::DiscCollides(double x, double y, double radius) const {
  for (const Landmark& l : options_.landmarks) {
    const double dx = x - l.x, dy = y - l.y, rr = radius + l.radius;
    if (dx * dx + dy * dy < rr * rr) return true;
  }
  const double res = map_.resolution;
  const Eigen::Vector2d g = ToGrid(x, y) / res;  // in cells
  const int c0 = static_cast<int>(std::floor(g.x())), r0 = static_cast<int>(std::floor(g.y()));
  const double rc = radius / res;
  // Conservative early out: every obstacle square is at least sqrt(EDT) - sqrt(2) cells away.
  if (map_.Inside(c0, r0)) {
    const double d = std::sqrt(static_cast<double>(Edt2(c0, r0))) - M_SQRT2;
    if (d >= rc) {
      // Cells outside the map also count as obstacles: check the distance to the map border.
      const double border = std::min({g.x(), g.y(), map_.width - g.x(), map_.height - g.y()});
      if (border >= rc) return false;
    }
  }
  for (int r = static_cast<int>(std::floor(g.y() - rc));
       r <= static_cast<int>(std::floor(g.y() + rc)); ++r)
    for (int c = static_cast<int>(std::floor(g.x() - rc));
         c <= static_cast<int>(std::floor(g.x() + rc)); ++c) {
      const bool obstacle = map_.Inside(c, r) ? obstacle_map(c, r) : true;
      if (!obstacle) continue;
      const double dx = std::max({c - g.x(), 0.0, g.x() - (c + 1)});
      const double dy = std::max({r - g.y(), 0.0, g.y() - (r + 1)});
      if (dx * dx + dy * dy < rc * rc) return true;
    }
  return false;
}

double World::CastRay(double x, double y, double angle, double max_range) const {
  double best = max_range;
  const double ca = std::cos(angle), sa = std::sin(angle);
  for (const Landmark& l : options_.landmarks) {
    const double ox = x - l.x, oy = y - l.y;
    const double b = ox * ca + oy * sa;
    const double cc = ox * ox + oy * oy - l.radius * l.radius;
    if (cc <= 0.0) return 0.0;  // inside the pole
    const double disc = b * b - cc;
    if (disc < 0.0 || b > 0.0) continue;
    const double t = -b - std::sqrt(disc);
    if (t < best) best = t;
  }
  const double res = map_.resolution;
  const Eigen::Vector2d g = ToGrid(x, y) / res;
  const double dx = cos_o_ * ca + sin_o_ * sa, dy = -sin_o_ * ca + cos_o_ * sa;
  mapper::GridRay ray(g.x(), g.y(), dx, dy);
  if (!map_.Inside(ray.i(), ray.j())) return best;
  if (obstacle_map(ray.i(), ray.j())) return 0.0;
  const double limit = best / res;
  while (true) {
    const double t = ray.exit_t();
    ray.Step();
    if (t >= limit || !map_.Inside(ray.i(), ray.j())) return best;
    if (obstacle_map(ray.i(), ray.j())) return t * res;
  }
}

World LoadWorld(const std::string& world_path, const std::vector<std::string>& sets) {
  WorldOptions options = LoadWorldOptions(world_path, sets);
  TruthMap map = LoadMapServer(options.map_yaml);
  World world(std::move(options), std::move(map));
  const Pose2& s = world.options().start;
  const Eigen::Vector2i cell = world.CellOf(s.x, s.y);
  if (!world.map().Inside(cell.x(), cell.y()))
    throw InputError(world_path + ": key 'start' (" + Checker::Fmt(s.x) + ", " + Checker::Fmt(s.y) +
                     ") is outside the map " + world.options().map_yaml);
  if (world.DiscCollides(s.x, s.y, world.options().robot.radius_m))
    throw InputError(world_path + ": key 'start' (" + Checker::Fmt(s.x) + ", " + Checker::Fmt(s.y) +
                     ") puts the robot (radius " + Checker::Fmt(world.options().robot.radius_m) +
                     " m) inside an obstacle");
  return world;
}

}  // namespace rbpf::sim
