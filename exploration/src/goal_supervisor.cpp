#include "exploration/goal_supervisor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace rbpf::exploration {

namespace {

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

GoalSupervisor::GoalSupervisor(ExplorationPlanner& planner, Navigation& navigation,
                               const SupervisorOptions& options, Events events)
    : planner_(planner),
      nav_(navigation),
      options_(options),
      events_(std::move(events)),
      retry_rounds_(options.retry_rounds) {}

std::optional<Termination> GoalSupervisor::Update(const RobotState& robot) {
  if (escaping_) {
    if (nav_.escaping()) return std::nullopt;
    escaping_ = false;
    ++escapes_;
    failed_escapes_ = nav_.escape_succeeded() ? 0 : failed_escapes_ + 1;
    if (failed_escapes_ >= kMaxFailedEscapes) return Termination::kStuck;
    need_decision_ = true;
  }
  if (!has_goal_ || nav_.status() == NavStatus::kActive) return std::nullopt;
  const NavStatus status = nav_.status();
  end_reason_ = ToString(status);
  // A contact ends the goal and starts an escape. It is not the goal's failure the first time
  // (the pose estimate is off near walls); a second contact on the way to the same goal sets
  // it aside. Closer to what the scans see than the navigation allows, in every direction it
  // could drive, is handled the same way, without the bump.
  bool set_aside = status != NavStatus::kPreemptedByUs;
  if (status == NavStatus::kAbortedContact || status == NavStatus::kAbortedTooClose) {
    const bool again =
        contact_goal_ && (current_.goal.translation() - *contact_goal_).norm() < kSameGoal_m;
    if (again)
      contact_goal_.reset();
    else
      contact_goal_ = current_.goal.translation();
    set_aside = again;
    escaping_ = nav_.StartEscape(std::numeric_limits<double>::quiet_NaN());
  }
  // Stuck without having got anywhere (the path leads into what the scans see, the follower
  // turns away and back): the escape gets the robot out of the spot first, or the next goal
  // would start there again.
  if (status == NavStatus::kAbortedStuck &&
      (robot.odom.translation() - odom_at_send_.translation()).norm() < kNoProgress_m)
    escaping_ = nav_.StartEscape(std::numeric_limits<double>::quiet_NaN());
  // A failed goal is set aside; so is a reached one, so that a goal whose frontier the robot
  // cannot resolve from there is not chosen again until the map around it changes.
  if (set_aside) planner_.SetAside(current_.goal.translation(), end_reason_);
  has_goal_ = false;
  need_decision_ = !escaping_;
  return std::nullopt;
}

void GoalSupervisor::Sensed(const Pose2& odom, const mapper::LaserScan* scan) {
  trail_.Add(odom.translation());
  if (scan) obstacles_.Add(*scan);
}

bool GoalSupervisor::Due() const { return !escaping_ && (need_decision_ || need_check_); }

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
  odom_at_send_ = robot.odom;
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
  // Nothing reachable from here (the robot may stand where the map has no room for it, or
  // every goal failed from this spot): escape, then ask again. Not placed (boxed in, cut off,
  // no room on the map): back the way it came, along its track.
  if (d.status == DecisionStatus::kNoReachableGoal && no_goal_escapes_ < kMaxNoGoalEscapes &&
      nav_.StartEscape(d.placed ? std::numeric_limits<double>::quiet_NaN()
                                : trail_.HeadingBack(robot.odom.translation(), 1.0))) {
    escaping_ = true;
    tried_all_seen_ = tried_all_seen_ || d.placed;
    Log(d, robot);
    ++decisions_;
    ++no_goal_escapes_;
    end_reason_ = "no-reachable-goal";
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
