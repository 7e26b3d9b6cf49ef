#pragma once
// A tiny analytic 2-D world of line segments for synthetic scans in tests.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "mapper/laser_scan.h"
#include "mapper/occupancy_grid.h"
#include "mapper/pose2.h"

namespace rbpf::testing {

struct Segment {
  double x0, y0, x1, y1;
};

// A 10 x 8 m room with a few inner walls and a pillar, so poses are well constrained.
inline std::vector<Segment> TestRoom() {
  return {{-5, -4, 5, -4},      {5, -4, 5, 4},    {5, 4, -5, 4},   {-5, 4, -5, -4},
          {-2, -4, -2, -1},     {1, 4, 1, 1.5},   {3, -1, 5, -1},  {-1, 0.5, -0.5, 0.5},
          {-0.5, 0.5, -0.5, 1}, {-0.5, 1, -1, 1}, {-1, 1, -1, 0.5}};
}

inline double CastRay(const std::vector<Segment>& world, double ox, double oy, double a,
                      double max_range) {
  const double dx = std::cos(a), dy = std::sin(a);
  double best = max_range;
  for (const Segment& s : world) {
    const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
    const double den = dx * ey - dy * ex;
    if (std::abs(den) < 1e-12) continue;
    const double t = ((s.x0 - ox) * ey - (s.y0 - oy) * ex) / den;
    const double u = ((s.x0 - ox) * dy - (s.y0 - oy) * dx) / den;
    if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
  }
  return best;
}

// A 180-beam scan (CARMEN angles) from the true pose, with the given odometry pose.
inline mapper::LaserScan MakeScan(const std::vector<Segment>& world, const mapper::Pose2& truth,
                                  const mapper::Pose2& odom, double t, double max_range = 80.0) {
  mapper::LaserScan s;
  for (int i = 0; i < 180; ++i) {
    const double a = -M_PI / 2 + i * M_PI / 180;
    s.angles_rad.push_back(static_cast<float>(a));
    s.ranges_m.push_back(
        static_cast<float>(CastRay(world, truth.x, truth.y, truth.theta + a, max_range)));
  }
  s.odom = odom;
  s.timestamp_s = t;
  s.timestamp_text = std::to_string(t);
  return s;
}

// Integrates the true scans of `world` from each of `poses` into `grid` (beams at or beyond
// `max_usable_m` clear free space only).
inline void MapFromTruth(mapper::OccupancyGrid& grid, const std::vector<Segment>& world,
                         const std::vector<mapper::Pose2>& poses, double max_usable_m = 30.0) {
  for (const mapper::Pose2& p : poses) {
    const mapper::LaserScan s = MakeScan(world, p, p, 0.0);
    std::vector<Eigen::Vector2d> ends;
    std::vector<bool> hit;
    for (size_t i = 0; i < s.ranges_m.size(); ++i) {
      const double r = std::min<double>(s.ranges_m[i], max_usable_m);
      ends.push_back(p *
                     Eigen::Vector2d(r * std::cos(s.angles_rad[i]), r * std::sin(s.angles_rad[i])));
      hit.push_back(s.ranges_m[i] < max_usable_m);
    }
    grid.IntegrateScan(p.translation(), ends, hit);
  }
}

}  // namespace rbpf::testing
