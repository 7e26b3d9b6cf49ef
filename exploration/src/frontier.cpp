#include "exploration/frontier.h"

#include <cmath>
#include <deque>

namespace rbpf::exploration {

namespace {
bool IsFrontierCell(const MapSnapshot& m, int c, int r) {
  if (m.At(c, r) != CellState::kFree) return false;
  return m.At(c + 1, r) == CellState::kUnknown || m.At(c - 1, r) == CellState::kUnknown ||
         m.At(c, r + 1) == CellState::kUnknown || m.At(c, r - 1) == CellState::kUnknown;
}
}  // namespace

std::vector<Eigen::Vector2i> FrontierCells(const MapSnapshot& map) {
  std::vector<Eigen::Vector2i> out;
  for (int r = 0; r < map.height; ++r)
    for (int c = 0; c < map.width; ++c)
      if (IsFrontierCell(map, c, r)) out.emplace_back(c, r);
  return out;
}

std::vector<Frontier> FindFrontiers(const Wavefront& wf, const Eigen::Vector2d& robot,
                                    const FrontierOptions& options) {
  const Costmap& cm = *wf.costmap;
  const MapSnapshot& m = *cm.map;
  std::vector<std::uint8_t> seen(m.state.size(), 0);
  std::vector<Frontier> out;
  const double reach = cm.radius_m + cm.margin_m + options.reach_extra_m;
  const int reach_cells = static_cast<int>(std::ceil(reach / m.resolution));
  for (int r = 0; r < m.height; ++r)
    for (int c = 0; c < m.width; ++c) {
      if (seen[m.Index(c, r)] || !IsFrontierCell(m, c, r)) continue;
      Frontier f;
      std::deque<Eigen::Vector2i> queue{{c, r}};
      seen[m.Index(c, r)] = 1;
      while (!queue.empty()) {
        const Eigen::Vector2i q = queue.front();
        queue.pop_front();
        f.cells.push_back(q);
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            const int nc = q.x() + dc, nr = q.y() + dr;
            if (!m.Inside(nc, nr) || seen[m.Index(nc, nr)] || !IsFrontierCell(m, nc, nr)) continue;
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
          if (m.At(q.x() + d[0], q.y() + d[1]) == CellState::kUnknown) dir += Eigen::Vector2d(d[0], d[1]);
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
            if (!std::isfinite(cost)) continue;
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
      out.push_back(std::move(f));
    }
  return out;
}

}  // namespace rbpf::exploration
