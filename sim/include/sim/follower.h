#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "sim/robot.h"

namespace rbpf::sim {

// The obstacles a robot's recent scans saw, for the follower's arcs: `clearance(x, y)` is the
// distance from a point (the frame of the poses) to the nearest of them; `velocity` the base's
// measured velocity now (the arcs start from it).
struct ScanCheck {
  std::function<double(double, double)> clearance;
  Twist velocity;
};

enum class FollowStatus { kIdle, kRunning, kReached, kBlocked, kStuck };
const char* ToString(FollowStatus s);

// Pure pursuit (Coulter, "Implementation of the Pure Pursuit Path Tracking Algorithm", CMU-RI-
// TR-92-01, 1992): steer on the arc through the point `lookahead` metres further along the
// path than the robot's projection onto it, with curvature 2 sin(alpha) / L; turn in place when
// the heading error exceeds `turnInPlace`; slow down toward the end. The projection searches a
// window around the current arc length only, so a path that passes the same place twice is
// followed in order.
//
// Outcome: `reached` within goalTolerance of the end; `blocked` when the robot's motion was
// stopped by an obstacle or the next blockedLookahead metres of the path are not free (the
// `free` predicate, e.g. the true map inflated by the radius, standing in for a robot's local
// costmap), or when, with scans, no arc keeps clear of what they saw while the robot faces the
// path; `stuck` when progress along the path stays below stuckProgress for stuckTime.
class PathFollower {
 public:
  // `check_step_m`: spacing of the free-space checks along the path (half a cell).
  PathFollower(const FollowerOptions& options, const RobotOptions& robot, double check_step_m);

  // A new path (points in the frame of the poses given to Step), starting now.
  void SetPath(std::vector<Eigen::Vector2d> path, double now_s);
  void Cancel() { status_ = FollowStatus::kIdle; }

  // One control step. `free(x, y)`: whether the robot fits at a point (may be empty: no check).
  // `collided`: the robot's last motion was stopped by an obstacle. `arc_free`: the check of
  // the arc the command would drive (empty: `free`).
  // `scans` (may be null): what the robot's recent scans saw; the command's arc keeps
  // scanClearance beyond the radius from it.
  Twist Step(const Pose2& pose, double now_s, const std::function<bool(double, double)>& free,
             bool collided, const std::function<bool(double, double)>& arc_free = nullptr,
             const ScanCheck* scans = nullptr);

  FollowStatus status() const { return status_; }
  // Blocked because no arc keeps clear of what the scans saw (not by the map or a contact).
  bool blocked_by_scans() const { return blocked_by_scans_; }
  double progress_m() const { return s_proj_; }
  double length_m() const { return cum_.empty() ? 0.0 : cum_.back(); }
  const std::vector<Eigen::Vector2d>& path() const { return path_; }

 private:
  Eigen::Vector2d PointAt(double s) const;
  // Pure pursuit with the map checks (`free`, `arc_free`).
  Twist PursuitStep(const Pose2& pose, double now_s,
                    const std::function<bool(double, double)>& free, bool collided,
                    const std::function<bool(double, double)>& arc_free);
  // The scan checks, keeping clearance `need` from what the scans saw: whether the arc of
  // `curvature` for `length_m` keeps it; whether `cmd`, held for a control period and then
  // braking, does.
  bool ArcKeepsClear(const Pose2& pose, double curvature, double length_m, const ScanCheck& scans,
                     double need) const;
  bool Admissible(const Pose2& pose, const Twist& cmd, const ScanCheck& scans, double need) const;

  FollowerOptions options_;
  RobotOptions robot_;
  double check_step_m_;
  std::vector<Eigen::Vector2d> path_;
  std::vector<double> cum_;  // arc length at each vertex
  FollowStatus status_ = FollowStatus::kIdle;
  bool blocked_by_scans_ = false;
  double s_proj_ = 0.0;
  double best_progress_ = 0.0, progress_time_ = 0.0;
};

}  // namespace rbpf::sim
