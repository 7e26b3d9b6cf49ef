#include "exploration/goal_supervisor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace rbpf::exploration {

namespace {

// Free for the follower at the start of a goal, on the way out of the tight spot it was sent
// from: the path's first kExemptStart_m, or its first leg (to where the wavefront started, up
// to 1 m away) and kExemptBeyondLeg_m more.
constexpr double kExemptStart_m = 0.6, kExemptBeyondLeg_m = 0.2;
// Goals within this distance of each other are the same goal (for a second contact).
constexpr double kSameGoal_m = 0.3;
// A goal that ends stuck having brought the robot less than this far starts an escape.
constexpr double kNoProgress_m = 0.25;
// Escapes in a row that end without clearing the contact before exploration ends `stuck`.
constexpr int kMaxFailedEscapes = 5;
// Escapes in a row from spots where no goal is reachable before that decision ends exploration.
constexpr int kMaxNoGoalEscapes = 3;
// The current goal is kept while a frontier with a cell this close to it remains.
constexpr double kKeepReach_m = 1.0;

}  // namespace

const char* ToString(Termination t) {
  static constexpr const char* kNames[] = {"complete", "budget", "stuck", "no-reachable-goal",
                                           "interrupted"};
  return kNames[static_cast<int>(t)];
}

Termination TerminationOf(DecisionStatus s) {
  return s == DecisionStatus::kComplete ? Termination::kComplete : Termination::kNoReachableGoal;
}

GoalSupervisor::GoalSupervisor(ExplorationPlanner& planner, SimNavigation& navigation,
                               const SupervisorOptions& options, Events events)
    : planner_(planner),
      nav_(navigation),
      options_(options),
      events_(std::move(events)),
      exempt_m_(kExemptStart_m),
      recovery_(options.robot_radius_m, options.max_turn_rate),
      retry_rounds_(options.retry_rounds) {
  // Free for the follower: a passable cell of the current costmap (clear of walls by the radius,
  // half the safety margin and half a cell, as the paths are), or on the way out of the spot the
  // goal was sent from.
  free_ = [this](double x, double y) {
    if ((Eigen::Vector2d(x, y) - goal_start_).norm() < exempt_m_) return true;
    const long i = CellAt(x, y);
    return i < 0 || planner_.costmap().level[static_cast<size_t>(i)] != 0;  // passable
  };
  // The arc a command would drive must not touch a mapped wall (clearance >= radius), on the way
  // out of a tight spot too.
  arc_free_ = [this](double x, double y) {
    const long i = CellAt(x, y);
    return i < 0 ||
           planner_.costmap().clearance_m[static_cast<size_t>(i)] >= options_.robot_radius_m;
  };
  // A map point goes to the odometry frame through the current estimate (the estimate's error
  // cancels: the robot, the arc and the hits are all where odometry says relative to one
  // another).
  scans_.clearance = [this](double x, double y) {
    return obstacles_.Clearance(odom_T_map_ * Eigen::Vector2d(x, y));
  };
}

long GoalSupervisor::CellAt(double x, double y) const {
  const Costmap& cm = planner_.costmap();
  if (!cm.map || cm.map->width == 0) return -1;
  const Eigen::Vector2i c = cm.map->CellOf({x, y});
  return cm.map->Inside(c.x(), c.y()) ? static_cast<long>(cm.map->Index(c.x(), c.y())) : -1;
}

sim::Twist GoalSupervisor::Control(const RobotState& robot, std::optional<Termination>* end) {
  // A contact before the current goal was sent is not this goal's failure.
  const bool collided = robot.collided && !contact_cleared_;
  contact_cleared_ = false;
  sim::Twist cmd;
  if (recovery_.active()) {
    cmd = recovery_.Step(robot.odom, fresh_scan_, collided);
    if (!recovery_.active()) {
      ++escapes_;
      failed_escapes_ = recovery_.succeeded() ? 0 : failed_escapes_ + 1;
      if (failed_escapes_ >= kMaxFailedEscapes) {
        *end = Termination::kStuck;
        return cmd;
      }
      need_decision_ = true;
    }
  } else if (has_goal_) {
    odom_T_map_ = robot.odom * robot.estimate.inverse();
    scans_.velocity = robot.velocity;
    cmd = nav_.Step(robot.estimate, robot.now_s, free_, collided, arc_free_, &scans_);
  }
  if (has_goal_ && nav_.status() != NavStatus::kActive) {
    end_reason_ = ToString(nav_.status());
    // A contact ends the goal and starts an escape planned on the scan. It is not the goal's
    // failure the first time (the pose estimate is off near walls); a second contact on the
    // way to the same goal sets it aside. Closer to what the scans see than the follower
    // allows, in every direction it could drive, is handled the same way, without the bump.
    bool set_aside = nav_.status() != NavStatus::kPreemptedByUs;
    if ((collided || nav_.too_close()) && nav_.status() == NavStatus::kAbortedUnreachable) {
      end_reason_ = collided ? "contact" : "too-close";
      const bool again =
          contact_goal_ && (current_.goal.translation() - *contact_goal_).norm() < kSameGoal_m;
      if (again)
        contact_goal_.reset();
      else
        contact_goal_ = current_.goal.translation();
      set_aside = again;
      if (last_scan_) recovery_.Start(*last_scan_, robot.odom);
    }
    // Stuck without having got anywhere (the path leads into what the scans see, the follower
    // turns away and back): the escape gets the robot out of the spot first, or the next goal
    // would start there again.
    if (nav_.status() == NavStatus::kAbortedStuck && last_scan_ &&
        (robot.odom.translation() - odom_at_send_.translation()).norm() < kNoProgress_m)
      recovery_.Start(*last_scan_, robot.odom);
    // A failed goal is set aside; so is a reached one, so that a goal whose frontier the robot
    // cannot resolve from there is not chosen again until the map around it changes.
    if (set_aside) planner_.SetAside(current_.goal.translation(), end_reason_);
    has_goal_ = false;
    need_decision_ = !recovery_.active();
  }
  return cmd;
}

void GoalSupervisor::Sensed(const Pose2& odom, const mapper::LaserScan* scan) {
  trail_.Add(odom.translation());
  fresh_scan_ = nullptr;
  if (!scan) return;
  last_scan_ = *scan;
  obstacles_.Add(*scan);
  fresh_scan_ = &*last_scan_;
}

bool GoalSupervisor::Due() const { return !recovery_.active() && (need_decision_ || need_check_); }

std::optional<Termination> GoalSupervisor::Decide(const mapper::OccupancyGrid& map,
                                                  const RobotState& robot,
                                                  const FilterState* filter) {
  // The costmap's obstacle layer: the last scans' endpoints, from the odometry frame to the
  // map through the current estimate.
  const Pose2 map_T_odom = robot.estimate * robot.odom.inverse();
  std::vector<Eigen::Vector2d> seen = obstacles_.Points();
  for (Eigen::Vector2d& p : seen) p = map_T_odom * p;
  planner_.SetObstacles(std::move(seen));
  if (need_decision_) return NewGoal(map, robot, filter);
  CheckGoal(map, robot, filter);
  return std::nullopt;
}

void GoalSupervisor::GoalEnded() {
  if (events_.goal_closed) events_.goal_closed();
}

void GoalSupervisor::Log(const Decision& d, const RobotState& robot) {
  if (events_.decision) events_.decision(d, end_reason_, robot.estimate, decisions_);
}

void GoalSupervisor::Send(const Decision& d, const RobotState& robot) {
  GoalEnded();
  Log(d, robot);
  if (events_.goal_sent) events_.goal_sent(*d.best());
  ++decisions_;
  current_ = *d.best();
  nav_.SendGoal(current_.goal, d.path);
  has_goal_ = true;
  contact_cleared_ = true;
  goal_start_ = robot.estimate.translation();
  odom_at_send_ = robot.odom;
  exempt_m_ = d.path.size() > 1
                  ? std::max(kExemptStart_m, (d.path[1] - d.path[0]).norm() + kExemptBeyondLeg_m)
                  : kExemptStart_m;
}

std::optional<Termination> GoalSupervisor::NewGoal(const mapper::OccupancyGrid& map,
                                                   const RobotState& robot,
                                                   const FilterState* filter) {
  const Decision d = planner_.Decide(map, robot.estimate, /*plan_path=*/true, filter);
  decision_seconds_.push_back(d.seconds);
  need_decision_ = need_check_ = false;
  if (d.status == DecisionStatus::kGoal) {
    Send(d, robot);
    no_goal_escapes_ = 0;
    tried_all_seen_ = false;
    return std::nullopt;
  }
  if (d.status == DecisionStatus::kNoReachableGoal && no_goal_escapes_ < kMaxNoGoalEscapes &&
      last_scan_) {
    tried_all_seen_ = tried_all_seen_ || d.placed;
    // Nothing reachable from here (the robot may stand where the map has no room for it, or
    // every goal failed from this spot): move on the scan, then ask again. Not placed (boxed
    // in, cut off, no room on the map): back the way it came, along its track.
    Log(d, robot);
    ++decisions_;
    ++no_goal_escapes_;
    recovery_.Start(*last_scan_, robot.odom,
                    d.placed ? std::numeric_limits<double>::quiet_NaN()
                             : trail_.HeadingBack(robot.odom.translation(), 1.0));
    end_reason_ = "no-reachable-goal";
    if (!recovery_.active()) return TerminationOf(d.status);
    return std::nullopt;
  }
  Log(d, robot);
  // After the escapes, frontiers whose goals were all tried and set aside while the map around
  // them stays unchanged are not reachable by this robot: exploration is complete (as
  // explore_lite ends when only blacklisted frontiers remain; the summary counts them). The
  // robot standing where no plan can start is not.
  const bool tried_all =
      d.status == DecisionStatus::kNoReachableGoal && (d.placed || tried_all_seen_);
  // Before that, the goals that failed get another chance from where the robot is now (a door
  // that a path from the other side could not pass, a follower stuck on a corner).
  if (tried_all && retry_rounds_ > 0 && planner_.ForgetFailures() > 0) {
    --retry_rounds_;
    ++decisions_;
    no_goal_escapes_ = 0;
    tried_all_seen_ = false;
    end_reason_ = "retry-failed-goals";
    need_decision_ = true;
    return std::nullopt;
  }
  return tried_all ? Termination::kComplete : TerminationOf(d.status);
}

void GoalSupervisor::CheckGoal(const mapper::OccupancyGrid& map, const RobotState& robot,
                               const FilterState* filter) {
  // A check after a map update: is the goal's frontier still there, is there a clearly better
  // goal?
  need_check_ = false;
  const Decision d = planner_.Decide(map, robot.estimate, /*plan_path=*/false, filter);
  decision_seconds_.push_back(d.seconds);
  // A loop-closing or revisiting goal serves no frontier: it is kept until it ends, unless
  // exploration itself is over.
  if (current_.frontier < 0 && !d.ranked.empty()) return;
  // The current goal is kept while a frontier it serves remains: a ranked candidate whose
  // frontier has a cell within reach of the goal.
  const Candidate* kept = nullptr;
  for (const auto& rc : d.ranked) {
    if (!rc.usable() || rc.candidate.frontier < 0) continue;
    const Frontier& f = planner_.frontiers()[static_cast<size_t>(rc.candidate.frontier)];
    for (const auto& cell : f.cells)
      if ((planner_.snapshot().Center(cell.x(), cell.y()) - current_.goal.translation()).norm() <
          kKeepReach_m) {
        kept = &rc.candidate;
        break;
      }
    if (kept) break;
  }
  const Candidate* best = d.best();
  std::string why;
  if (!kept)
    why = "goal-explored";
  else if (planner_.strategy().preempts() && best && best != kept &&
           best->score > kept->score + options_.hysteresis + options_.ratio * std::abs(kept->score))
    why = "preempted-by-us";
  if (why.empty()) return;
  nav_.Cancel();
  has_goal_ = false;
  end_reason_ = why;
  need_decision_ = true;
}

}  // namespace rbpf::exploration
