#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mapper/pose2.h"
#include "mapper/settings.h"
#include "sim/truth_map.h"

namespace rbpf::sim {

struct RobotOptions {
  double radius_m = 0.18;
  double max_speed = 0.5, max_turn_rate = 1.2;
  double max_accel = 1.0, max_turn_accel = 3.0;
};

struct LaserOptions {
  int beams = 181;
  double fov_rad = M_PI;
  double max_range_m = 8.0;
  double noise_m = 0.01;
  double drop_probability = 0.0;
  double rate_hz = 5.0;
  double offset_x_m = 0.0;
  // Beam directions in the laser frame (counter-clockwise, beam 0 on the right), and the
  // angle of beam 0 and the step between beams.
  std::vector<float> Angles() const;
  double StartAngle() const;
  double Step() const;
};

struct OdometryNoiseOptions {
  double alpha1 = 0.05, alpha2 = 0.01, alpha3 = 0.05, alpha4 = 0.01;
  double rate_hz = 20.0;
  double scale_error = 0.01;
  double heading_drift_rad_per_m = 0.01;
};

struct FollowerOptions {
  double lookahead_m = 0.5;
  double goal_tolerance_m = 0.15;
  double turn_in_place_rad = 0.8;
  double stuck_time_s = 15.0;
  double stuck_progress_m = 0.1;
  double blocked_lookahead_m = 0.6;
  double arc_check_s = 1.0;
  double scan_clearance_m = 0.03;
};

struct Landmark {
  double x = 0.0, y = 0.0, radius = 0.05;
};

// Everything a world file says (sim/config/world_default.yaml documents each key).
struct WorldOptions {
  std::string map_yaml;  // resolved path
  bool unknown_is_occupied = true;
  int occupied_threshold = 50;
  std::uint64_t seed = 1;
  Pose2 start;
  RobotOptions robot;
  LaserOptions laser;
  OdometryNoiseOptions odometry;
  FollowerOptions follower;
  std::vector<Landmark> landmarks;
  double step_s = 0.01;
};

// The embedded default world file.
const std::string& DefaultWorldYaml();
// Every key of DefaultWorldYaml() with its range and its member of WorldOptions: loads the
// options, and checks a struct a program filled itself (Check: "" when valid).
const mapper::SettingsTable<WorldOptions>& WorldSettings();

// Reads a world file over the defaults, applies `--set` overrides, validates. Throws InputError
// naming the file (and line) and key.
// With `merged_yaml`: the merged settings as YAML text too (--print-config).
WorldOptions LoadWorldOptions(const std::string& world_path, const std::vector<std::string>& sets,
                              std::string* merged_yaml = nullptr);

// The ground truth: the map, landmarks rasterized into an obstacle grid, and the geometric
// queries the simulator needs (collision of the robot disc, ray casting). All queries take
// world-frame coordinates; cells outside the map are obstacles for collisions and nothing for
// the laser (a beam leaving the map reads no return).
class World {
 public:
  World(WorldOptions options, TruthMap map);

  const WorldOptions& options() const { return options_; }
  const TruthMap& map() const { return map_; }
  int width() const { return map_.width; }
  int height() const { return map_.height; }
  double resolution() const { return map_.resolution; }

  // Obstacle cell (map value >= occupiedThreshold, unknown per `unknown`, or a landmark disc
  // covering the cell centre). Outside the map: true.
  bool Obstacle(int col, int row) const {
    if (!map_.Inside(col, row)) return true;
    return obstacle_[static_cast<size_t>(row) * static_cast<size_t>(map_.width) +
                     static_cast<size_t>(col)] != 0;
  }
  // World point -> grid frame (metres from the lower-left corner of the map).
  Eigen::Vector2d ToGrid(double x, double y) const;
  Eigen::Vector2d FromGrid(double gx, double gy) const;
  // The cell containing a world point.
  Eigen::Vector2i CellOf(double x, double y) const;
  // Centre of a cell in the world frame.
  Eigen::Vector2d CellCenter(int col, int row) const;

  // Whether a disc of `radius` at world (x, y) overlaps an obstacle cell (exactly: the distance
  // from the centre to the cell square is < radius) or a landmark disc.
  bool DiscCollides(double x, double y, double radius) const;

  // Distance from the laser origin along a world-frame direction to the first obstacle cell
  // boundary or landmark disc; `max_range` if none is closer (exact grid traversal,
  // mapper::GridRay).
  double CastRay(double x, double y, double angle, double max_range) const;

  // Squared distance in cells from a cell centre to the nearest obstacle cell centre (exact
  // Euclidean distance transform, Felzenszwalb & Huttenlocher 2012).
  float Edt2(int col, int row) const {
    return edt2_[static_cast<size_t>(row) * static_cast<size_t>(map_.width) +
                 static_cast<size_t>(col)];
  }

 private:
  bool obstacle_map(int col, int row) const {
    return map_obstacle_[static_cast<size_t>(row) * static_cast<size_t>(map_.width) +
                         static_cast<size_t>(col)] != 0;
  }

  WorldOptions options_;
  TruthMap map_;
  double cos_o_, sin_o_;
  std::vector<std::uint8_t> map_obstacle_;  // map cells only (laser and collisions add discs)
  std::vector<std::uint8_t> obstacle_;      // map cells and rasterized landmarks
  std::vector<float> edt2_;
};

// The largest world map LoadWorld accepts (6,000 x 6,000 cells: 300 m square at 0.05 m), and the
// memory an exploration needs per cell of it (docs: memory bounds).
inline constexpr double kMaxWorldCells = 36e6;
inline constexpr double kBytesPerWorldCell = 22.0;

// LoadWorldOptions + LoadMapServer + World, and checks the start pose (inside the map, the
// robot disc clear of obstacles). Throws InputError.
World LoadWorld(const std::string& world_path, const std::vector<std::string>& sets);

}  // namespace rbpf::sim
