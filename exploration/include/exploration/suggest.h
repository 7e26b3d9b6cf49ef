// "Where next?" for a map from any SLAM system: the suggest-only call of the decision library.
// It takes an occupancy grid as ROS gives it (nav_msgs/OccupancyGrid: -1 unknown, 0..100
// percent occupied, a resolution and an origin) and the robot's pose in the map frame, and
// returns the ranked goals with their terms, or the reason there is none. It plans no path and
// keeps no state: a robot's own planner sends the goal it likes and asks again when the map
// changes. The information-gain strategies work on the map and the laser's model too: `ig-map`
// weighs what each action would observe of the map; `ig` also weighs how it would narrow the
// pose's uncertainty, given as a covariance (from AMCL's /amcl_pose, a SLAM system's pose
// covariance): the pose cloud it weighs is `particles` samples of N(pose, covariance) on the map.
// With raw scans and odometry, StreamingExplorer (exploration/streaming.h) runs this project's
// filter, whose particles carry maps of their own.
//
// Example (a ROS 1 callback; any map of the same layout works):
//
//   rbpf::exploration::MapMessage map;
//   map.width = msg.info.width;
//   map.height = msg.info.height;
//   map.resolution = msg.info.resolution;
//   map.origin = {msg.info.origin.position.x, msg.info.origin.position.y,
//                 tf2::getYaw(msg.info.origin.orientation)};
//   map.data.assign(msg.data.begin(), msg.data.end());
//   const rbpf::exploration::Suggestion s = rbpf::exploration::Suggest(map, robot_in_map);
//   if (!s.goals.empty()) SendToMoveBase(s.goals.front().goal);
//   else ROS_INFO("no goal: %s (%s)", s.status.c_str(), s.reason.c_str());
//
// With the pose's uncertainty (ig):
//
//   rbpf::exploration::SuggestOptions o;
//   o.strategy = "ig";
//   for (int i = 0; i < 360; ++i) o.sensor.angles_rad.push_back(-M_PI + i * M_PI / 180.0);
//   o.sensor.max_range_m = 8.0;
//   o.covariance = Eigen::Matrix3d(Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal());
//   const rbpf::exploration::Suggestion s = rbpf::exploration::Suggest(map, robot_in_map, o);
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "exploration/information_gain.h"
#include "exploration/planner.h"
#include "exploration/strategy.h"
#include "mapper/occupancy_grid.h"
#include "mapper/pose2.h"

namespace rbpf::exploration {

// An occupancy grid in ROS's layout: `data` row-major from the origin cell, row 0 at the bottom
// (the origin's y), each -1 (unknown) or 0..100 (probability of occupation in percent).
struct MapMessage {
  int width = 0, height = 0;
  double resolution = 0.05;  // m per cell
  mapper::Pose2 origin;      // the lower-left corner of cell (0, 0) in the map frame
  std::vector<std::int8_t> data;
};

struct SuggestOptions {
  std::string strategy = "frontier";  // frontier | explore-lite | ig-map | ig
  PlannerConfig planner;              // robot size, margins, frontier options
  size_t max_goals = 10;              // the best this many usable goals
  // ig-map and ig: the laser the robot scans with (beam directions in the robot frame, range),
  // and the information-gain options (alpha, simulated beams, ...; exploration/config/default.yaml
  // `ig.*`). Their paths are planned (OMPL), as the loop's decisions are.
  SensorModel sensor;
  InformationGainOptions ig;
  // ig: the covariance of `robot` (x [m], y [m], heading [rad]; map frame), symmetric positive
  // semi-definite; none: one pose, so the trajectory term is 0. Sampled with `particles` poses
  // from `seed` (the same call gives the same answer).
  std::optional<Eigen::Matrix3d> covariance;
  int particles = 30;
  std::uint64_t seed = 1;
};

struct SuggestedGoal {
  mapper::Pose2 goal;                                 // map frame; the heading faces the unknown
  std::string type;                                   // "frontier", "loop-closing", "revisit"
  double score = 0.0;                                 // larger is better
  double path_m = 0.0;                                // length of the grid path from the robot
  std::vector<std::pair<std::string, double>> terms;  // the strategy's terms of the score
};

struct Suggestion {
  std::string status;                // "goal", "complete", "no-reachable-goal"
  std::string reason;                // why there is no goal ("" when there is one)
  std::vector<SuggestedGoal> goals;  // best first
  size_t frontiers = 0;              // frontiers found on the map
};

// The ranked goals on `map` for a robot at `robot` (map frame). Throws mapper::InputError naming
// what is wrong with the map (size, resolution, a value outside -1..100), the strategy, the
// sensor (ig-map, ig) or the covariance.
Suggestion Suggest(const MapMessage& map, const mapper::Pose2& robot,
                   const SuggestOptions& options = {});

// The planner's grid of `map`, in the frame of its origin (its cell (0, 0) at (0, 0), or at
// `cell_offset` for a map whose origin moved by whole cells from a first map's): a map frame pose
// p is map.origin.inverse() * p there. Throws mapper::InputError as Suggest does.
mapper::OccupancyGrid GridOf(const MapMessage& map, const Eigen::Vector2i& cell_offset = {0, 0});

// A decision as a suggestion: its usable goals (at most `max_goals`), moved into the map frame
// by `map_T_grid`, its status and the reason when there is no goal.
Suggestion SuggestionOf(const Decision& decision, const mapper::Pose2& map_T_grid,
                        size_t max_goals);

}  // namespace rbpf::exploration
