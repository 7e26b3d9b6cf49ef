// Scan matcher of the RBPF: the score and likelihood of Grisetti, Stachniss, Burgard, IEEE T-RO
// 2007, Sec. IV (GMapping scanmatcher.cpp: score = Σ exp(-d²/σ), likelihood = Σ -d²/σ_l with a
// "null" value for beams that find no occupied cell within the kernel), evaluated on a likelihood
// field (Thrun, Burgard, Fox, Probabilistic Robotics 2005, Sec. 6.4) that the grid maintains.
#include "mapper/scan_matcher.h"

#include <algorithm>
#include <cmath>

namespace rbpf::mapper {

namespace {
constexpr float kNullLikelihood = -0.5f;  // GMapping's nullLikelihood
}

ScanMatcher::ScanMatcher(const MapperOptions& options) : options_(options) {
  const double r2 = options.delta_m * options.delta_m;
  for (int code = 0; code < 256; ++code) {
    if (code == GridCell::kFar) {
      score_lut_[static_cast<size_t>(code)] = 0.0f;
      ll_lut_[static_cast<size_t>(code)] = kNullLikelihood;
    } else {
      const double d2 = code * r2;
      score_lut_[static_cast<size_t>(code)] = static_cast<float>(std::exp(-d2 / options.sigma));
      // Never below the no-hit value: a far hit must not score worse than no hit.
      ll_lut_[static_cast<size_t>(code)] =
          std::max(kNullLikelihood, static_cast<float>(-d2 / options.lsigma));
    }
  }
}

std::vector<Eigen::Vector2f> ScanMatcher::MatchPoints(const LaserScan& scan) const {
  std::vector<Eigen::Vector2f> pts;
  const size_t stride = static_cast<size_t>(options_.lskip) + 1;
  pts.reserve(scan.ranges_m.size() / stride + 1);
  for (size_t i = 0; i < scan.ranges_m.size(); i += stride) {
    const double r = scan.ranges_m[i];
    if (r >= options_.max_usable_range_m || r >= options_.max_range_m || r <= 0.0) continue;
    const double a = scan.angles_rad[i];
    const Eigen::Vector2d p = scan.robot_T_laser * Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
    pts.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  }
  return pts;
}

MatchScore ScanMatcher::Evaluate(const OccupancyGrid& grid, const Pose2& pose,
                                 const std::vector<Eigen::Vector2f>& points) const {
  const float inv = static_cast<float>(1.0 / grid.resolution());
  const float c = static_cast<float>(std::cos(pose.theta));
  const float s = static_cast<float>(std::sin(pose.theta));
  // Grid coordinates with cell centres at integers: g = world / res - 0.5.
  const float ox = static_cast<float>(pose.x) * inv - 0.5f;
  const float oy = static_cast<float>(pose.y) * inv - 0.5f;
  const float cs = c * inv, ss = s * inv;
  double score = 0.0, ll = 0.0;
  int valid = 0;
  for (const Eigen::Vector2f& p : points) {
    const float gx = ox + cs * p.x() - ss * p.y();
    const float gy = oy + ss * p.x() + cs * p.y();
    const float fx0 = std::floor(gx), fy0 = std::floor(gy);
    const int i = static_cast<int>(fx0), j = static_cast<int>(fy0);
    const float fx = gx - fx0, fy = gy - fy0;
    const std::uint8_t d00 = grid.At(i, j).dist2, d10 = grid.At(i + 1, j).dist2;
    const std::uint8_t d01 = grid.At(i, j + 1).dist2, d11 = grid.At(i + 1, j + 1).dist2;
    const float w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy, w11 = fx * fy;
    score += w00 * score_lut_[d00] + w10 * score_lut_[d10] + w01 * score_lut_[d01] +
             w11 * score_lut_[d11];
    ll += w00 * ll_lut_[d00] + w10 * ll_lut_[d10] + w01 * ll_lut_[d01] + w11 * ll_lut_[d11];
    valid += (d00 & d10 & d01 & d11) != GridCell::kFar;
  }
  return {score, ll, valid};
}

Pose2 ScanMatcher::Optimize(const OccupancyGrid& grid, const Pose2& start,
                            const std::vector<Eigen::Vector2f>& points, MatchScore* at_mode) const {
  const Pose2 mode =
      Climb(start, [&](const Pose2& x) { return Evaluate(grid, x, points).score; });
  if (at_mode) *at_mode = Evaluate(grid, mode, points);
  return mode;
}

}  // namespace rbpf::mapper
