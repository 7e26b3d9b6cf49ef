#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "mapper/laser_scan.h"
#include "mapper/occupancy_grid.h"
#include "mapper/options.h"
#include "mapper/pose2.h"

namespace rbpf::mapper {

// Match quality of a scan at one pose.
struct MatchScore {
  double score = 0.0;           // Σ exp(-d²/sigma): what the hill climbing maximizes
  double log_likelihood = 0.0;  // Σ -d²/lsigma (−0.5 for a beam with no hit in reach)
  int valid_beams = 0;          // beams whose endpoint has an occupied cell in reach
};

// Scan-to-map matching on the grid's likelihood field (GMapping scanmatcher.cpp, with its
// kernel search replaced by the field the grid maintains). d is the distance from the beam
// endpoint to the nearest occupied cell, bilinearly interpolated between the field values
// (squared distances) of the four surrounding cell centres. Per beam: no sin/cos (one pair per
// pose), no exp (lookup tables over the integer squared distances), four cell reads.
class ScanMatcher {
 public:
  // The least log-likelihood one beam can contribute (GMapping's nullLikelihood: no hit in
  // reach; a far hit is never scored below it): n beams never score below n times this.
  static constexpr double kMinBeamLogLikelihood = -0.5;

  explicit ScanMatcher(const MapperOptions& options);

  // Robot-frame endpoints of the beams used for matching: r < maxUrange, every (skip+1)-th
  // (skip = lskip unless given).
  std::vector<Eigen::Vector2f> MatchPoints(const LaserScan& scan, int skip = -1) const;

  MatchScore Evaluate(const OccupancyGrid& grid, const Pose2& pose,
                      const std::vector<Eigen::Vector2f>& points) const;
  // Evaluate(...).score alone (what the hill climbing needs), cheaper.
  double Score(const OccupancyGrid& grid, const Pose2& pose,
               const std::vector<Eigen::Vector2f>& points) const;
  // Evaluate(...).log_likelihood alone (the proposal's samples), cheaper; the same value.
  double LogLikelihood(const OccupancyGrid& grid, const Pose2& pose,
                       const std::vector<Eigen::Vector2f>& points) const;

  // Hill climbing of the score from `start` (GMapping ScanMatcher::optimize): six moves
  // (±x, ±y in the world frame, ±θ); steps lstep/astep are halved when no move improves, until
  // `iterations` halvings. Returns the mode; *at_mode receives its MatchScore.
  Pose2 Optimize(const OccupancyGrid& grid, const Pose2& start,
                 const std::vector<Eigen::Vector2f>& points, MatchScore* at_mode) const;

  // The same hill climbing on any objective f(pose) (larger is better), e.g. a MAP objective of
  // log-likelihood plus a motion prior. Returns the local maximum found.
  template <class Objective>
  Pose2 Climb(const Pose2& start, Objective&& f) const;

 private:
  // valid_beams is counted only with kWithValid (LogLikelihood and Score do not need it).
  template <bool kWithScore, bool kWithLikelihood, bool kWithValid>
  MatchScore EvaluateImpl(const OccupancyGrid& grid, const Pose2& pose,
                          const std::vector<Eigen::Vector2f>& points) const;

  MapperOptions options_;
  float unknown_score_ = 0.0f, unknown_ll_ = 0.0f;
  std::array<float, 256> score_lut_{};
  std::array<float, 256> ll_lut_{};
};

template <class Objective>
Pose2 ScanMatcher::Climb(const Pose2& start, Objective&& f) const {
  Pose2 current = start;
  double current_value = f(current);
  double ldelta = options_.lstep_m, adelta = options_.astep_rad;
  double best_value = current_value;
  int refinement = 0;
  bool first = true;
  int came_from = -1;  // index of the move that led here; its opposite is the pose we left
  do {
    if (!first && best_value >= current_value) {
      ++refinement;
      ldelta *= 0.5;
      adelta *= 0.5;
      came_from = -1;  // new step size: every move is new
    }
    first = false;
    best_value = current_value;
    Pose2 best_local = current;
    int best_move = -1;
    const Pose2 moves[6] = {
        {current.x + ldelta, current.y, current.theta},
        {current.x - ldelta, current.y, current.theta},
        {current.x, current.y + ldelta, current.theta},
        {current.x, current.y - ldelta, current.theta},
        {current.x, current.y, NormalizeAngle(current.theta + adelta)},
        {current.x, current.y, NormalizeAngle(current.theta - adelta)},
    };
    for (int m = 0; m < 6; ++m) {
      if (came_from >= 0 && m == (came_from ^ 1)) continue;  // known to be worse
      const double v = f(moves[m]);
      if (v > current_value) {
        current_value = v;
        best_local = moves[m];
        best_move = m;
      }
    }
    current = best_local;
    came_from = best_move;
  } while (current_value > best_value || refinement < options_.iterations);
  return current;
}

}  // namespace rbpf::mapper
