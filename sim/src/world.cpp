#include "sim/world.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mapper/distance_transform.h"
#include "mapper/error.h"
#include "mapper/grid_ray.h"
#include "mapper/settings.h"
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

std::string Fmt(double v) { return mapper::Significant(v); }

}  // namespace

const mapper::SettingsTable<WorldOptions>& WorldSettings() {
  using Table = mapper::SettingsTable<WorldOptions>;
  static const Table table = [] {
    const auto radians = [](double deg) { return deg * M_PI / 180.0; };
    Table t;
    // The map's path is resolved against the world file's folder, and the landmarks are a
    // list: LoadWorldOptions reads both.
    t.Custom(
        "map", [](const mapper::StrictConfig&, WorldOptions&) {},
        [](const WorldOptions& a, const WorldOptions& b) { return a.map_yaml == b.map_yaml; });
    t.Choice(
        "unknown", [](auto& o) -> auto& { return o.unknown_is_occupied; },
        std::vector<std::pair<std::string, bool>>{{"occupied", true}, {"free", false}});
    t.Number(
        "occupiedThreshold", 1, 100, [](auto& o) -> auto& { return o.occupied_threshold; });
    t.Seed(
        "seed", [](auto& o) -> auto& { return o.seed; });
    t.Number(
        "start.x", -1e6, 1e6, [](auto& o) -> auto& { return o.start.x; });
    t.Number(
        "start.y", -1e6, 1e6, [](auto& o) -> auto& { return o.start.y; });
    t.Custom(
        "start.theta",
        [](const mapper::StrictConfig& cfg, WorldOptions& o) {
          o.start.theta = mapper::NormalizeAngle(cfg.GetDouble("start.theta", -1e6, 1e6));
        },
        [](const WorldOptions& a, const WorldOptions& b) {
          return a.start.theta == b.start.theta;
        });
    t.Positive(
        "robot.radius", 10.0, [](auto& o) -> auto& { return o.robot.radius_m; });
    t.Positive(
        "robot.maxSpeed", 20.0, [](auto& o) -> auto& { return o.robot.max_speed; });
    t.Positive(
        "robot.maxTurnRate", 20.0, [](auto& o) -> auto& { return o.robot.max_turn_rate; });
    t.Positive(
        "robot.maxAccel", 100.0, [](auto& o) -> auto& { return o.robot.max_accel; });
    t.Positive(
        "robot.maxTurnAccel", 100.0, [](auto& o) -> auto& { return o.robot.max_turn_accel; });
    t.Number(
        "laser.beams", 1, 100000, [](auto& o) -> auto& { return o.laser.beams; });
    t.Number(
        "laser.fov", 0.0, 360.0, [](auto& o) -> auto& { return o.laser.fov_rad; }, +radians,
        Table::Low::kOpen);
    t.Positive(
        "laser.maxRange", 1000.0, [](auto& o) -> auto& { return o.laser.max_range_m; });
    t.Number(
        "laser.noise", 0.0, 10.0, [](auto& o) -> auto& { return o.laser.noise_m; });
    t.Number(
        "laser.dropProbability", 0.0, 1.0,
        [](auto& o) -> auto& { return o.laser.drop_probability; });
    t.Positive(
        "laser.rate", 1000.0, [](auto& o) -> auto& { return o.laser.rate_hz; });
    t.Number(
        "laser.offsetX", -5.0, 5.0, [](auto& o) -> auto& { return o.laser.offset_x_m; });
    t.Number(
        "odometry.alpha1", 0.0, 10.0, [](auto& o) -> auto& { return o.odometry.alpha1; });
    t.Number(
        "odometry.alpha2", 0.0, 10.0, [](auto& o) -> auto& { return o.odometry.alpha2; });
    t.Number(
        "odometry.alpha3", 0.0, 10.0, [](auto& o) -> auto& { return o.odometry.alpha3; });
    t.Number(
        "odometry.alpha4", 0.0, 10.0, [](auto& o) -> auto& { return o.odometry.alpha4; });
    t.Positive(
        "odometry.rate", 1000.0, [](auto& o) -> auto& { return o.odometry.rate_hz; });
    t.Number(
        "odometry.scaleError", -0.5, 0.5, [](auto& o) -> auto& { return o.odometry.scale_error; });
    t.Number(
        "odometry.headingDrift", -1.0, 1.0,
        [](auto& o) -> auto& { return o.odometry.heading_drift_rad_per_m; });
    t.Positive(
        "follower.lookahead", 100.0, [](auto& o) -> auto& { return o.follower.lookahead_m; });
    t.Positive(
        "follower.goalTolerance", 100.0,
        [](auto& o) -> auto& { return o.follower.goal_tolerance_m; });
    t.Number(
        "follower.turnInPlace", 0.0, M_PI,
        [](auto& o) -> auto& { return o.follower.turn_in_place_rad; });
    t.Positive(
        "follower.stuckTime", 1e5, [](auto& o) -> auto& { return o.follower.stuck_time_s; });
    t.Positive(
        "follower.stuckProgress", 100.0,
        [](auto& o) -> auto& { return o.follower.stuck_progress_m; });
    t.Number(
        "follower.blockedLookahead", 0.0, 100.0,
        [](auto& o) -> auto& { return o.follower.blocked_lookahead_m; });
    t.Number(
        "follower.arcCheck", 0.0, 100.0, [](auto& o) -> auto& { return o.follower.arc_check_s; });
    t.Number(
        "follower.scanClearance", 0.0, 10.0,
        [](auto& o) -> auto& { return o.follower.scan_clearance_m; });
    t.Custom(
        "landmarks", [](const mapper::StrictConfig&, WorldOptions&) {},
        [](const WorldOptions& a, const WorldOptions& b) {
          return a.landmarks.size() == b.landmarks.size();
        });
    t.Number(
        "step", 1e-4, 0.1, [](auto& o) -> auto& { return o.step_s; });
    return t;
  }();
  return table;
}

WorldOptions LoadWorldOptions(const std::string& world_path, const std::vector<std::string>& sets,
                              std::string* merged_yaml) {
  StrictConfig cfg(DefaultWorldYaml(), "sim/config/world_default.yaml");
  cfg.MergeFile(world_path, "world file");
  for (const auto& s : sets) cfg.Set(s);

  WorldOptions o;
  const std::string map = cfg.GetString("map");
  if (map.empty()) throw InputError(world_path + ": missing key 'map' (the map_server YAML)");
  o.map_yaml = map[0] == '/' ? map : Dirname(world_path) + "/" + map;
  WorldSettings().Load(cfg, &o);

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
    throw InputError(world_path + ": key 'start' (" + Fmt(s.x) + ", " + Fmt(s.y) +
                     ") is outside the map " + world.options().map_yaml);
  if (world.DiscCollides(s.x, s.y, world.options().robot.radius_m))
    throw InputError(world_path + ": key 'start' (" + Fmt(s.x) + ", " + Fmt(s.y) +
                     ") puts the robot (radius " + Fmt(world.options().robot.radius_m) +
                     " m) inside an obstacle");
  return world;
}

}  // namespace rbpf::sim
