#include "sim/metrics.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "mapper/distance_transform.h"
#include "stats/statistics.h"

namespace rbpf::sim {

ReachableArea ComputeReachable(const World& world, const Pose2& start) {
  const int w = world.width(), h = world.height();
  const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
  const double radius = world.options().robot.radius_m;
  ReachableArea out;
  out.centres.assign(n, 0);
  out.mask.assign(n, 0);
  const Eigen::Vector2i s = world.CellOf(start.x, start.y);
  auto fits = [&](int c, int r) {
    if (world.Obstacle(c, r)) return false;
    const Eigen::Vector2d p = world.CellCenter(c, r);
    return !world.DiscCollides(p.x(), p.y(), radius);
  };
  std::vector<std::uint8_t> tested(n, 0);  // 0 untested, 1 fits, 2 does not
  auto ok = [&](int c, int r) {
    if (c < 0 || r < 0 || c >= w || r >= h) return false;
    std::uint8_t& t = tested[static_cast<size_t>(r) * w + c];
    if (t == 0) t = fits(c, r) ? 1 : 2;
    return t == 1;
  };
  std::deque<Eigen::Vector2i> queue;
  // The start cell's centre may be a little off the start pose: seed from the start cell, or
  // its nearest neighbour the robot fits in.
  for (int d = 0; d <= 2 && queue.empty(); ++d)
    for (int dr = -d; dr <= d && queue.empty(); ++dr)
      for (int dc = -d; dc <= d && queue.empty(); ++dc)
        if (ok(s.x() + dc, s.y() + dr)) queue.emplace_back(s.x() + dc, s.y() + dr);
  for (const auto& q : queue) out.centres[static_cast<size_t>(q.y()) * w + q.x()] = 1;
  while (!queue.empty()) {
    const Eigen::Vector2i q = queue.front();
    queue.pop_front();
    static const int kD[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& d : kD) {
      const int c = q.x() + d[0], r = q.y() + d[1];
      if (!ok(c, r)) continue;
      std::uint8_t& m = out.centres[static_cast<size_t>(r) * w + c];
      if (m) continue;
      m = 1;
      queue.emplace_back(c, r);
    }
  }
  // Grow by the radius: free cells whose centre is within radius + half a cell of a reachable
  // centre (squared EDT to the reachable set, in cells).
  const std::vector<float> d2 = mapper::SquaredDistanceTransform(out.centres, w, h);
  const double reach = radius / world.resolution() + 0.5;
  const float reach2 = static_cast<float>(reach * reach);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const size_t i = static_cast<size_t>(r) * w + c;
      if (d2[i] <= reach2 && !world.Obstacle(c, r)) {
        out.mask[i] = 1;
        ++out.cells;
      }
    }
  out.area_m2 = static_cast<double>(out.cells) * world.resolution() * world.resolution();
  return out;
}

namespace {

const double kKnownLogOdds = mapper::KnownLogOdds();

int StateOf(const mapper::GridCell& cell) {
  if (!cell.known() || std::abs(cell.log_odds) < kKnownLogOdds) return -1;
  return cell.log_odds > 0 ? 1 : 0;
}

// Known state of the estimate at a world point: -1 unknown, 0 free, 1 occupied.
int StateAt(const mapper::OccupancyGrid& est, const Pose2& map_T_world, const Eigen::Vector2d& p) {
  return StateOf(est.At(est.WorldToCell(map_T_world * p)));
}

// The state at a world point, or, where the estimate's cell there is unknown, that of its 8
// neighbours (free if one is free, else occupied if one is): the world's cells and the
// estimate's are not aligned, so a free cell beside a wall or a frontier falls onto the
// estimate's wall or unknown cell about half the time, which is quantization, not a gap in the
// map. `known`: the estimate's known cells' bounds (nothing to find beyond them).
int StateNear(const mapper::OccupancyGrid& est, const mapper::CellBox& known,
              const Pose2& map_T_world, const Eigen::Vector2d& p) {
  const Eigen::Array2i c = est.WorldToCell(map_T_world * p);
  const int st = StateOf(est.At(c));
  if (st >= 0 || (c < known.min - 1).any() || (c > known.max + 1).any()) return st;
  bool occupied = false;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      const int n = StateOf(est.At(c.x() + di, c.y() + dj));
      if (n == 0) return 0;
      occupied = occupied || n == 1;
    }
  return occupied ? 1 : -1;
}

}  // namespace

double Coverage(const World& world, const ReachableArea& reachable,
                const mapper::OccupancyGrid& estimate, const Pose2& world_T_map) {
  const Pose2 map_T_world = world_T_map.inverse();
  const mapper::CellBox bounds = estimate.KnownBounds();
  long known = 0;
  for (int r = 0; r < world.height(); ++r)
    for (int c = 0; c < world.width(); ++c)
      if (reachable.mask[static_cast<size_t>(r) * world.width() + c] &&
          StateNear(estimate, bounds, map_T_world, world.CellCenter(c, r)) >= 0)
        ++known;
  return reachable.cells > 0 ? static_cast<double>(known) / reachable.cells : 0.0;
}

MapScore ScoreMap(const World& world, const ReachableArea& reachable,
                  const mapper::OccupancyGrid& estimate, const Pose2& world_T_map) {
  const Pose2 map_T_world = world_T_map.inverse();
  const mapper::CellBox bounds = estimate.KnownBounds();
  const int w = world.width(), h = world.height();
  MapScore s;
  s.reachable = reachable.cells;
  const double res = world.resolution();
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const size_t i = static_cast<size_t>(r) * w + c;
      const Eigen::Vector2d p = world.CellCenter(c, r);
      if (reachable.mask[i]) {
        const int st = StateNear(estimate, bounds, map_T_world, p);
        if (st < 0) continue;
        ++s.known;
        ++s.free_known;
        if (st == 0) ++s.free_correct;
        continue;
      }
      if (!world.Obstacle(c, r)) continue;
      bool wall = false;
      for (int dr = -1; dr <= 1 && !wall; ++dr)
        for (int dc = -1; dc <= 1 && !wall; ++dc) {
          const int cc = c + dc, rr = r + dr;
          wall = cc >= 0 && rr >= 0 && cc < w && rr < h &&
                 reachable.mask[static_cast<size_t>(rr) * w + cc];
        }
      if (!wall) continue;
      ++s.walls;
      bool any_known = false, occupied = false;
      for (int dr = -1; dr <= 1 && !occupied; ++dr)
        for (int dc = -1; dc <= 1 && !occupied; ++dc) {
          const Eigen::Vector2d q = p + Eigen::Vector2d(dc * res, dr * res);
          const int st = StateAt(estimate, map_T_world, q);
          if (dr == 0 && dc == 0) any_known = st >= 0;
          occupied = st == 1;
        }
      if (!any_known && !occupied) continue;
      ++s.walls_known;
      if (occupied) ++s.walls_correct;
    }
  s.known = s.free_known;
  s.coverage = s.reachable > 0 ? static_cast<double>(s.free_known) / s.reachable : 0.0;
  const long evaluated = s.free_known + s.walls_known;
  s.accuracy =
      evaluated > 0 ? static_cast<double>(s.free_correct + s.walls_correct) / evaluated : 0.0;
  return s;
}

Pose2 AlignRigid(const std::vector<Pose2>& truth, const std::vector<Pose2>& estimate) {
  const size_t n = std::min(truth.size(), estimate.size());
  if (n == 0) return {};
  Eigen::Vector2d mt = Eigen::Vector2d::Zero(), me = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < n; ++i) mt += truth[i].translation(), me += estimate[i].translation();
  mt /= static_cast<double>(n);
  me /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0;  // sum of dot and cross products of the centred points
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = estimate[i].translation() - me, b = truth[i].translation() - mt;
    sxx += a.dot(b);
    sxy += a.x() * b.y() - a.y() * b.x();
  }
  const double th = (sxx == 0.0 && sxy == 0.0) ? 0.0 : std::atan2(sxy, sxx);
  const double c = std::cos(th), s = std::sin(th);
  const Eigen::Vector2d t = mt - Eigen::Vector2d(c * me.x() - s * me.y(), s * me.x() + c * me.y());
  return {t.x(), t.y(), th};
}

TrajectoryError EvaluateTrajectory(const std::vector<Pose2>& truth,
                                   const std::vector<Pose2>& estimate, double segment_m) {
  TrajectoryError e;
  const size_t n = std::min(truth.size(), estimate.size());
  e.poses = n;
  e.rpe_segment_m = segment_m;
  if (n == 0) return e;
  const Pose2 T = e.world_T_estimate = AlignRigid(truth, estimate);
  const Pose2 T0 = truth[0] * estimate[0].inverse();
  double s2 = 0.0, s2f = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double d = (truth[i].translation() - (T * estimate[i]).translation()).norm();
    const double df = (truth[i].translation() - (T0 * estimate[i]).translation()).norm();
    s2 += d * d;
    s2f += df * df;
    e.ate_max_m = std::max(e.ate_max_m, d);
  }
  e.ate_rmse_m = std::sqrt(s2 / static_cast<double>(n));
  e.ate_first_pose_rmse_m = std::sqrt(s2f / static_cast<double>(n));
  std::vector<double> dist(n, 0.0);
  for (size_t i = 1; i < n; ++i)
    dist[i] = dist[i - 1] + (truth[i].translation() - truth[i - 1].translation()).norm();
  double sum_t = 0.0, sum_r = 0.0;
  size_t count = 0, j = 0;
  for (size_t i = 0; i < n; ++i) {
    j = std::max(j, i + 1);
    while (j < n && dist[j] - dist[i] < segment_m) ++j;
    if (j >= n) break;
    const double len = dist[j] - dist[i];
    const Pose2 dt = mapper::Between(truth[i], truth[j]);
    const Pose2 de = mapper::Between(estimate[i], estimate[j]);
    const Pose2 err = mapper::Between(dt, de);
    sum_t += std::hypot(err.x, err.y) / len;
    sum_r += std::abs(err.theta) * 180.0 / M_PI / len;
    ++count;
  }
  if (count > 0) {
    e.rpe_trans_per_m = sum_t / static_cast<double>(count);
    e.rpe_rot_deg_per_m = sum_r / static_cast<double>(count);
  }
  return e;
}

size_t PairByTime(const std::vector<mapper::TimedPose>& truth,
                  const std::vector<mapper::TimedPose>& estimate, std::vector<Pose2>* truth_out,
                  std::vector<Pose2>* estimate_out, double tolerance_s) {
  std::vector<mapper::TimedPose> sorted = truth;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto& a, const auto& b) { return a.t < b.t; });
  size_t missing = 0;
  for (const auto& e : estimate) {
    auto it = std::lower_bound(sorted.begin(), sorted.end(), e.t - tolerance_s,
                               [](const auto& a, double t) { return a.t < t; });
    if (it == sorted.end() || std::abs(it->t - e.t) > tolerance_s) {
      ++missing;
      continue;
    }
    truth_out->push_back(it->pose);
    estimate_out->push_back(e.pose);
  }
  return missing;
}

Agreement SeedAgreement(const std::vector<std::vector<mapper::TimedPose>>& runs,
                        double tolerance_s) {
  Agreement a;
  a.rmse_m.assign(runs.size(), 0.0);
  if (runs.size() < 2) return a;
  // Poses at the timestamps of the first run that every other run has too.
  std::vector<mapper::TrajectoryIndex> index;
  for (size_t k = 1; k < runs.size(); ++k) index.emplace_back(runs[k]);
  std::vector<std::vector<Pose2>> poses(runs.size());
  for (const mapper::TimedPose& p : runs[0]) {
    std::vector<Pose2> at{p.pose};
    for (const auto& idx : index) {
      const mapper::TimedPose* q = idx.Find(p.t, tolerance_s);
      if (!q) break;
      at.push_back(q->pose);
    }
    if (at.size() != runs.size()) continue;
    for (size_t k = 0; k < runs.size(); ++k) poses[k].push_back(at[k]);
  }
  const size_t n = a.poses = poses[0].size();
  if (n == 0) return a;
  std::vector<Pose2> consensus = poses[0];
  std::vector<std::vector<Pose2>> aligned(runs.size());
  std::vector<double> xs(runs.size()), ys(runs.size());
  for (int iteration = 0; iteration < 100; ++iteration) {
    for (size_t k = 0; k < runs.size(); ++k) {
      const Pose2 T = AlignRigid(consensus, poses[k]);
      aligned[k].resize(n);
      for (size_t i = 0; i < n; ++i) aligned[k][i] = T * poses[k][i];
    }
    double moved = 0.0;
    for (size_t i = 0; i < n; ++i) {
      for (size_t k = 0; k < runs.size(); ++k) {
        xs[k] = aligned[k][i].x;
        ys[k] = aligned[k][i].y;
      }
      const Pose2 c{stats::Quantile(xs, 0.5), stats::Quantile(ys, 0.5), 0.0};
      moved = std::max(moved, (c.translation() - consensus[i].translation()).norm());
      consensus[i] = c;
    }
    if (moved < 1e-9) break;
  }
  for (size_t k = 0; k < runs.size(); ++k) {
    double s2 = 0.0;
    for (size_t i = 0; i < n; ++i)
      s2 += (aligned[k][i].translation() - consensus[i].translation()).squaredNorm();
    a.rmse_m[k] = std::sqrt(s2 / static_cast<double>(n));
    if (a.rmse_m[k] > a.worst_rmse_m) {
      a.worst_rmse_m = a.rmse_m[k];
      a.worst = k;
    }
  }
  return a;
}

}  // namespace rbpf::sim
