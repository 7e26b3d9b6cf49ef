#include "loop/run_record.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "loop/exploration_run.h"
#include "mapper/json.h"
#include "mapper/text.h"

namespace rbpf::loop {

using exploration::Candidate;
using exploration::RankedCandidate;

namespace {

std::string Num(double v) { return mapper::JsonNumber(v); }

mapper::Json PoseJson(const Pose2& p) { return mapper::Json::array({p.x, p.y, p.theta}); }

}  // namespace

RunRecord::RunRecord()
    : entropy_(
          "time_s,distance_m,map_entropy_bits,coverage,ate_m,trajectory_entropy_bits,"
          "joint_entropy_bits\n"),
      predicted_(std::numeric_limits<double>::quiet_NaN()) {}

void RunRecord::Decision(const exploration::Decision& d, const std::string& previous_goal_ended,
                         const Pose2& robot, long number, double time_s) {
  mapper::Json j;
  j["decision"] = number;
  j["time_s"] = time_s;
  j["previous_goal_ended"] = previous_goal_ended;
  j["status"] = ToString(d.status);
  j["robot"] = PoseJson(robot);
  j["frontiers"] = d.frontiers;
  j["reachable_frontiers"] = d.reachable_frontiers;
  j["tried_frontiers"] = d.frontiers_tried;
  if (d.cut_off) j["cut_off"] = true;
  j["chosen"] = d.chosen;
  mapper::Json& candidates = j["candidates"] = mapper::Json::array();
  for (const RankedCandidate& rc : d.ranked) {
    const Candidate& c = rc.candidate;
    mapper::Json e;
    e["type"] = ToString(c.type);
    e["target"] = PoseJson(c.goal);
    e["cost_m"] = c.path_m;
    e["score"] = c.score;
    mapper::Json& terms = e["terms"] = mapper::Json::object();
    for (const auto& [name, value] : c.terms) terms[name] = value;
    if (!rc.usable()) e["rejected"] = rc.RejectionText();
    candidates.push_back(std::move(e));
  }
  double len = 0.0;
  for (size_t i = 1; i < d.path.size(); ++i) len += (d.path[i] - d.path[i - 1]).norm();
  j["path_length_m"] = len;
  decisions_ += mapper::WriteJson(j) + "\n";
}

void RunRecord::Update(double time_s, double distance_m, const exploration::FilterUncertainty& u,
                       double coverage, double ate_m) {
  entropy_ += Num(time_s) + "," + Num(distance_m) + "," + Num(u.map_bits) + "," + Num(coverage) +
              "," + Num(ate_m) + "," + Num(u.trajectory_bits) + "," + Num(u.joint_bits) + "\n";
}

// The predicted map gain of each executed goal against the drop of the weighted map entropy
// while it was pursued (from its decision to the next).
void RunRecord::GoalSent(double predicted_map_gain_bits, double map_bits) {
  predicted_ = predicted_map_gain_bits;
  entropy_at_send_ = map_bits;
}

void RunRecord::GoalClosed(double map_bits) {
  if (!std::isnan(predicted_)) gains_.push_back({predicted_, entropy_at_send_ - map_bits});
  predicted_ = std::numeric_limits<double>::quiet_NaN();
}

std::string SummaryJson(const ExplorationResult& r) {
  mapper::Json j;
  j["termination"] = ToString(r.termination);
  j["coverage"] = r.coverage;
  j["distance_m"] = r.distance_m;
  j["time_s"] = r.time_s;
  j["decisions"] = r.decisions;
  j["collisions"] = r.collisions;
  j["escapes"] = r.escapes;
  j["frontiers_left"] = r.frontiers_left;
  j["frontiers_tried"] = r.frontiers_tried;
  j["ate_rmse_m"] = r.ate_rmse_m;
  j["map_accuracy"] = r.map_accuracy;
  j["map_entropy_bits"] = r.map_entropy_bits;
  j["map_entropy_bits_per_m2"] = r.map_entropy_bits_per_m2;
  j["trajectory_entropy_bits"] = r.trajectory_entropy_bits;
  j["joint_entropy_bits"] = r.joint_entropy_bits;
  mapper::AddConsistencyKeys(r.consistency, &j);
  j["gain_rank_correlation"] = r.gain_rank_correlation;
  j["gain_pairs"] = r.gain_pairs;
  j["decision_time_p50_s"] = r.decision_time_p50_s;
  j["decision_time_p95_s"] = r.decision_time_p95_s;
  j["wall_s"] = r.wall_s;
  j["strategy"] = r.strategy;
  j["seed"] = r.seed;
  for (const auto& m : r.milestones) {  // null: not reached
    const std::string pct = std::to_string(static_cast<int>(std::lround(m.coverage * 100)));
    j["distance_to_" + pct + "_m"] = m.distance_m < 0 ? mapper::Json() : mapper::Json(m.distance_m);
    j["time_to_" + pct + "_s"] = m.time_s < 0 ? mapper::Json() : mapper::Json(m.time_s);
  }
  return mapper::WriteJson(j) + "\n";
}

// TUM: timestamp tx ty tz qx qy qz qw, docs/formats.md §2.2.
std::string TumText(const std::string& header, const std::vector<double>& times_s,
                    const std::vector<Pose2>& poses) {
  std::string text = header + "\n";
  for (size_t i = 0; i < times_s.size() && i < poses.size(); ++i) {
    const Pose2& x = poses[i];
    char line[200];
    std::snprintf(line, sizeof line, "%.3f %.6f %.6f 0 0 0 %.9f %.9f\n", times_s[i], x.x, x.y,
                  std::sin(0.5 * x.theta), std::cos(0.5 * x.theta));
    text += line;
  }
  return text;
}

}  // namespace rbpf::loop
