// The goal lifecycle of an exploration, as a state machine between the planner and a robot's
// navigation (any Navigation: the simulator's, or a robot's stack): ask the planner for a goal,
// send it, watch it end (reached, failed, preempted), set ended goals aside, keep or replace the
// current goal when the map changes (hysteresis), give failed goals another round when nothing
// else is left, ask the navigation to escape from contacts and from spots no plan starts from
// where it can, and say when and why exploration ends. It sends no velocities: the navigation
// drives.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "exploration/navigation.h"
#include "exploration/planner.h"
#include "mapper/laser_scan.h"
#include "mapper/occupancy_grid.h"
#include "mapper/pose2.h"

namespace rbpf::exploration {

// How a run ended: no reachable frontier of useful size left untried (complete), the distance or
// time budget spent, no progress after repeated escapes (stuck), or the robot standing where no
// plan can start after the escapes (no-reachable-goal), or stopped from outside (interrupted: the
// stop flag, Ctrl-C in rbpf-explore).
enum class Termination { kComplete, kBudget, kStuck, kNoReachableGoal, kInterrupted };
// "complete", "budget", "stuck", "no-reachable-goal", "interrupted"
const char* ToString(Termination t);
// A decision without a goal as a run's end (kGoal is not an end).
Termination TerminationOf(DecisionStatus s);

struct SupervisorOptions {
  // A better goal replaces the current one when its score exceeds the current goal's by
  // hysteresis + ratio * |current score| (strategies that preempt only).
  double hysteresis = 2.0, ratio = 0.5;
  // When every remaining frontier was tried, the goals set aside after failures get this many
  // more rounds (from wherever the robot is then) before exploration ends `complete`.
  int retry_rounds = 1;
};

// Where the robot is.
struct RobotState {
  double now_s = 0.0;
  Pose2 odom;      // odometry pose
  Pose2 estimate;  // estimated pose (map frame)
};

class GoalSupervisor {
 public:
  // What the supervisor tells the run record: a decision logged (with its number: decisions()
  // at the time), a goal sent (after its decision), the goal pursued since the last send ended
  // (before the next decision is logged, and at the end of the run through GoalEnded()).
  struct Events {
    std::function<void(const Decision&, const std::string& previous_goal_ended, const Pose2& robot,
                       long number)>
        decision;
    std::function<void(const Candidate&)> goal_sent;
    std::function<void()> goal_closed;
  };

  GoalSupervisor(ExplorationPlanner& planner, Navigation& navigation,
                 const SupervisorOptions& options, Events events);
  GoalSupervisor(const GoalSupervisor&) = delete;
  GoalSupervisor& operator=(const GoalSupervisor&) = delete;

  // Watches the navigation (call it after every control step of the navigation, or whenever
  // its status may have changed). When it ended the goal, the goal is set aside (unless
  // preempted by us), and a contact or a goal stuck where it started asks for an escape.
  // Returns kStuck when five escapes in a row failed.
  std::optional<Termination> Update(const RobotState& robot);
  // What the robot sensed after the step: its odometry pose, and the scan taken if any.
  void Sensed(const Pose2& odom, const mapper::LaserScan* scan);
  // The map changed: the current goal is checked at the next Decide.
  void MapUpdated() { need_check_ = true; }
  // Whether Decide has work now: no escape running, and a decision or a check due.
  bool Due() const;
  // Decides on `map` (the planner's), or checks the current goal against it. Returns how
  // exploration ends when it does.
  std::optional<Termination> Decide(const mapper::OccupancyGrid& map, const RobotState& robot,
                                    const FilterState* filter);
  // Ends the bookkeeping of the goal pursued (at the end of the run).
  void GoalEnded();

  bool has_goal() const { return has_goal_; }
  const Candidate& goal() const { return current_; }
  long decisions() const { return decisions_; }
  long escapes() const { return escapes_; }
  // The wall time of every planner call (decisions and checks) [s].
  const std::vector<double>& decision_seconds() const { return decision_seconds_; }

 private:
  void Log(const Decision& d, const RobotState& robot);
  void Send(const Decision& d, const RobotState& robot);
  std::optional<Termination> NewGoal(const mapper::OccupancyGrid& map, const RobotState& robot,
                                     const FilterState* filter);
  void CheckGoal(const mapper::OccupancyGrid& map, const RobotState& robot,
                 const FilterState* filter);

  ExplorationPlanner& planner_;
  Navigation& nav_;
  SupervisorOptions options_;
  Events events_;

  bool has_goal_ = false, need_decision_ = true, need_check_ = false;
  bool escaping_ = false;  // an escape asked for has not ended yet
  Candidate current_;
  std::string end_reason_ = "start";  // how the previous goal ended
  long decisions_ = 0, escapes_ = 0;
  Pose2 odom_at_send_;  // where the current goal was sent from (odometry frame)
  // What the recent scans saw, for the costmap's obstacle layer.
  ScanObstacles obstacles_;
  OdometryTrail trail_;
  // The goal of the last contact, if it was not yet the second contact on the way to it.
  std::optional<Eigen::Vector2d> contact_goal_;
  int failed_escapes_ = 0, no_goal_escapes_ = 0;
  int retry_rounds_;
  // Every remaining frontier was tried while the robot stood where plans start, in this run of
  // no-goal decisions (the escapes that follow may leave it in a pocket: that does not undo it).
  bool tried_all_seen_ = false;
  std::vector<double> decision_seconds_;
};

}  // namespace rbpf::exploration
