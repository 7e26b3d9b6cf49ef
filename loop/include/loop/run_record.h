// The record of an exploration run as the tools write it (docs/formats.md §2.5):
// decisions.jsonl (one line per decision, every candidate with its terms), entropy.csv (one row
// per mapper update), the predicted-against-realized map gain of every goal, summary.json, and
// the TUM trajectories.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "exploration/entropy.h"
#include "exploration/goal_supervisor.h"
#include "exploration/planner.h"
#include "mapper/pose2.h"

namespace rbpf::loop {

using mapper::Pose2;

struct ExplorationResult;

class RunRecord {
 public:
  RunRecord();

  // A decision, numbered `number`, taken at simulated time `time_s` with the robot at `robot`;
  // `previous_goal_ended` says how the goal before it ended.
  void Decision(const exploration::Decision& d, const std::string& previous_goal_ended,
                const Pose2& robot, long number, double time_s);
  // A mapper update: its time, the distance driven, the filter's uncertainty, the coverage and
  // the ATE of the best particle's path so far.
  void Update(double time_s, double distance_m, const exploration::FilterUncertainty& u,
              double coverage, double ate_m);
  // A goal sent with its predicted map gain, when the weighted map entropy was `map_bits`;
  // and the goal pursued since ended, the entropy being `map_bits` then.
  void GoalSent(double predicted_map_gain_bits, double map_bits);
  void GoalClosed(double map_bits);

  const std::string& decisions_jsonl() const { return decisions_; }
  const std::string& entropy_csv() const { return entropy_; }
  // (predicted, realized) map gain of every goal with a prediction.
  const std::vector<std::pair<double, double>>& gains() const { return gains_; }

 private:
  std::string decisions_, entropy_;
  std::vector<std::pair<double, double>> gains_;
  double predicted_, entropy_at_send_ = 0.0;
};

// summary.json's text (one line).
std::string SummaryJson(const ExplorationResult& r);
// A TUM trajectory (timestamp tx ty tz qx qy qz qw per line) after the comment `header`.
std::string TumText(const std::string& header, const std::vector<double>& times_s,
                    const std::vector<Pose2>& poses);

}  // namespace rbpf::loop
