#include "exploration/frontier.h"

#include <algorithm>
#include <cmath>
#include <deque>

namespace rbpf::exploration {

namespace {
// A free cell with an unknown 4-neighbour. With `large`, only unknown cells marked in it count
// (beyond the snapshot counts always: unknown and unbounded).
bool IsFrontierCell(const MapSnapshot& m, int c, int r,
                    const std::vector<std::uint8_t>* large = nullptr) {
  if (m.At(c, r) != CellState::kFree) return false;
  static const int kD[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (const auto& d : kD) {
    const int nc = c + d[0], nr = r + d[1];
    if (!m.Inside(nc, nr)) return true;
    if (m.At(nc, nr) == CellState::kUnknown && (!large || (*large)[m.Index(nc, nr)])) return true;
  }
  return false;
}
}  // namespace

std::vector<Eigen::Vector2i> FrontierCells(const MapSnapshot& map) {
  std::vector<Eigen::Vector2i> out;
  for (int r = 0; r < map.height; ++r)
    for (int c = 0; c < map.width; ++c)
      if (IsFrontierCell(map, c, r)) out.emplace_back(c, r);
  return out;
}

namespace {
// Marks the unknown cells that belong to a 4-connected unknown region of at least min_cells.
std::vector<std::uint8_t> LargeUnknown(const MapSnapshot& m, long min_cells) {
  std::vector<std::uint8_t> large(m.state.size(), 0);
  std::vector<std::int32_t> label(m.state.size(), -1);
  std::vector<Eigen::Vector2i> region;
  for (int r = 0; r < m.height; ++r)
    for (int c = 0; c < m.width; ++c) {
      if (m.At(c, r) != CellState::kUnknown || label[m.Index(c, r)] >= 0) continue;
      region.clear();
      std::deque<Eigen::Vector2i> queue{{c, r}};
      label[m.Index(c, r)] = 1;
      while (!queue.empty()) {
        const Eigen::Vector2i q = queue.front();
        queue.pop_front();
        region.push_back(q);
        static const int kD[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& d : kD) {
          const int nc = q.x() + d[0], nr = q.y() + d[1];
          if (!m.Inside(nc, nr) || m.At(nc, nr) != CellState::kUnknown ||
              label[m.Index(nc, nr)] >= 0)
            continue;
          label[m.Index(nc, nr)] = 1;
          queue.emplace_back(nc, nr);
        }
      }
      if (static_cast<long>(region.size()) >= min_cells)
        for (const auto& q : region) large[m.Index(q.x(), q.y())] = 1;
    }
  return large;
}
}  // namespace

std::vector<Frontier> FindFrontiers(const Wavefront& wf, const Eigen::Vector2d& robot,
                                    const FrontierOptions& options,
                                    const std::vector<Eigen::Vector2d>& excluded) {
  const Costmap& cm = *wf.costmap;
  const MapSnapshot& m = *cm.map;
  const std::vector<std::uint8_t> large = LargeUnknown(
      m, static_cast<long>(std::ceil(options.min_unknown_area_m2 / (m.resolution * m.resolution))));
  auto is_frontier = [&](int c, int r) { return IsFrontierCell(m, c, r, &large); };
  std::vector<std::uint8_t> seen(m.state.size(), 0);
  std::vector<Frontier> out;
  const double reach = cm.radius_m + cm.margin_m + options.reach_extra_m;
  const int reach_cells = static_cast<int>(std::ceil(reach / m.resolution));
  const int gap = std::max(1, static_cast<int>(std::lround(options.cluster_gap_m / m.resolution)));
  for (int r = 0; r < m.height; ++r)
    for (int c = 0; c < m.width; ++c) {
      if (seen[m.Index(c, r)] || !is_frontier(c, r)) continue;
      Frontier f;
      std::deque<Eigen::Vector2i> queue{{c, r}};
      seen[m.Index(c, r)] = 1;
      while (!queue.empty()) {
        const Eigen::Vector2i q = queue.front();
        queue.pop_front();
        f.cells.push_back(q);
        for (int dr = -gap; dr <= gap; ++dr)
          for (int dc = -gap; dc <= gap; ++dc) {
            const int nc = q.x() + dc, nr = q.y() + dr;
            if (!m.Inside(nc, nr) || seen[m.Index(nc, nr)] || !is_frontier(nc, nr)) continue;
            seen[m.Index(nc, nr)] = 1;
            queue.emplace_back(nc, nr);
          }
      }
      f.size_m = static_cast<double>(f.cells.size()) * m.resolution;
      if (f.size_m < options.min_size_m) continue;
      Eigen::Vector2d sum = Eigen::Vector2d::Zero(), dir = Eigen::Vector2d::Zero();
      f.min_distance_m = std::numeric_limits<double>::infinity();
      for (const auto& q : f.cells) {
        const Eigen::Vector2d p = m.Center(q.x(), q.y());
        sum += p;
        f.min_distance_m = std::min(f.min_distance_m, (p - robot).norm());
        static const int kD[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& d : kD)
          if (m.At(q.x() + d[0], q.y() + d[1]) == CellState::kUnknown)
            dir += Eigen::Vector2d(d[0], d[1]);
      }
      f.centroid = sum / static_cast<double>(f.cells.size());
      f.heading = std::atan2(dir.y(), dir.x());
      // Goals: reachable traversable cells within `reach` of a cluster cell.
      double best_centroid_d2 = std::numeric_limits<double>::infinity();
      for (const auto& q : f.cells)
        for (int dr = -reach_cells; dr <= reach_cells; ++dr)
          for (int dc = -reach_cells; dc <= reach_cells; ++dc) {
            if ((dc * dc + dr * dr) * m.resolution * m.resolution > reach * reach) continue;
            const int gc = q.x() + dc, gr = q.y() + dr;
            const float cost = wf.Cost(gc, gr);
            if (!std::isfinite(cost) || !cm.Traversable(gc, gr)) continue;  // goals on safe cells
            const Eigen::Vector2d gp = m.Center(gc, gr);
            bool skip = false;
            for (const auto& x : excluded) skip = skip || (gp - x).squaredNorm() < 0.25;
            if (skip) {
              f.goals_set_aside = true;
              continue;
            }
            if (cost < f.nearest_cost_m) {
              f.nearest_cost_m = cost;
              f.nearest_goal = {gc, gr};
            }
            const double d2 = (m.Center(gc, gr) - f.centroid).squaredNorm();
            if (d2 < best_centroid_d2) {
              best_centroid_d2 = d2;
              f.centroid_goal = {gc, gr};
              f.centroid_cost_m = cost;
            }
          }
      if (f.reachable()) f.goals_set_aside = false;
      out.push_back(std::move(f));
    }
  return out;
}

}  // namespace rbpf::exploration
