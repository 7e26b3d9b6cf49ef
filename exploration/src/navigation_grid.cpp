#include "exploration/navigation_grid.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include "mapper/distance_transform.h"

namespace rbpf::exploration {

MapSnapshot SnapshotOf(const mapper::OccupancyGrid& grid, int margin, double known_threshold) {
  MapSnapshot s;
  s.resolution = grid.resolution();
  const mapper::CellBox box = grid.KnownBounds();
  if (box.empty()) return s;
  const Eigen::Array2i lo = box.min - margin, hi = box.max + margin;
  s.width = hi.x() - lo.x() + 1;
  s.height = hi.y() - lo.y() + 1;
  s.origin = {lo.x() * s.resolution, lo.y() * s.resolution};
  s.state.assign(static_cast<size_t>(s.width) * static_cast<size_t>(s.height), CellState::kUnknown);
  const double known_lo = mapper::KnownLogOdds(known_threshold);
  for (int r = 0; r < s.height; ++r)
    for (int c = 0; c < s.width; ++c) {
      const mapper::GridCell& cell = grid.At(lo.x() + c, lo.y() + r);
      if (!cell.known() || std::abs(cell.log_odds) < known_lo) continue;
      s.state[s.Index(c, r)] = cell.log_odds > 0 ? CellState::kOccupied : CellState::kFree;
    }
  return s;
}

std::vector<float> SquaredCellDistanceTo(const MapSnapshot& map,
                                         const std::vector<Eigen::Vector2d>& points) {
  std::vector<std::uint8_t> site(map.state.size(), 0);
  bool any = false;
  for (const Eigen::Vector2d& p : points) {
    const Eigen::Vector2i c = map.CellOf(p);
    if (map.Inside(c.x(), c.y())) site[map.Index(c.x(), c.y())] = 1, any = true;
  }
  if (!any) return {};
  return mapper::SquaredDistanceTransform(site, map.width, map.height);
}

Costmap InflatedCostmap(const MapSnapshot& map, double radius_m, double margin_m,
                        const std::vector<Eigen::Vector2d>& obstacles,
                        double obstacle_clearance_m) {
  Costmap cm;
  cm.map = &map;
  cm.radius_m = radius_m;
  cm.margin_m = margin_m;
  const size_t n = map.state.size();
  std::vector<std::uint8_t> occupied(n);
  for (size_t i = 0; i < n; ++i) occupied[i] = map.state[i] == CellState::kOccupied;
  const std::vector<float> d2 = mapper::SquaredDistanceTransform(occupied, map.width, map.height);
  cm.level.assign(n, 0);
  cm.clearance_m.resize(n);
  const double safe = radius_m + margin_m + 0.5 * map.resolution;
  const double tight = radius_m + 0.5 * margin_m + 0.5 * map.resolution;
  for (size_t i = 0; i < n; ++i) {
    cm.clearance_m[i] = static_cast<float>(std::sqrt(static_cast<double>(d2[i])) * map.resolution);
    if (map.state[i] != CellState::kFree) continue;
    cm.level[i] = cm.clearance_m[i] >= safe ? 2 : (cm.clearance_m[i] >= tight ? 1 : 0);
  }
  const std::vector<float> o2 = SquaredCellDistanceTo(map, obstacles);
  const double limit = obstacle_clearance_m / map.resolution;
  for (size_t i = 0; i < o2.size(); ++i)
    if (static_cast<double>(o2[i]) < limit * limit) cm.level[i] = 0;
  return cm;
}

Eigen::Vector2i NearestTraversable(const Costmap& costmap, const Eigen::Vector2i& cell,
                                   int max_cells) {
  // The nearest cell within `radius` cells that satisfies `ok`, or (-1, -1).
  auto nearest = [&](int radius, auto ok) {
    Eigen::Vector2i best(-1, -1);
    int best_d2 = radius * radius + 1;
    for (int dr = -radius; dr <= radius; ++dr)
      for (int dc = -radius; dc <= radius; ++dc) {
        const int d2 = dc * dc + dr * dr;
        if (d2 < best_d2 && ok(cell.x() + dc, cell.y() + dr)) {
          best_d2 = d2;
          best = {cell.x() + dc, cell.y() + dr};
        }
      }
    return best;
  };
  // A safe cell within twice the distance is preferred over a tight one (a tight pocket may be
  // cut off from the rest of the map).
  const Eigen::Vector2i safe =
      nearest(2 * max_cells, [&](int c, int r) { return costmap.Traversable(c, r); });
  if (safe.x() >= 0) return safe;
  return nearest(max_cells, [&](int c, int r) { return costmap.Passable(c, r); });
}

Wavefront ComputeWavefront(const Costmap& costmap, const Eigen::Vector2i& source) {
  const MapSnapshot& m = *costmap.map;
  Wavefront wf;
  wf.costmap = &costmap;
  wf.source = source;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  wf.cost_m.assign(m.state.size(), kInf);
  wf.parent.assign(m.state.size(), -1);
  if (!costmap.Passable(source.x(), source.y())) return wf;
  using Item = std::pair<float, std::int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const std::int32_t s = static_cast<std::int32_t>(m.Index(source.x(), source.y()));
  wf.cost_m[static_cast<size_t>(s)] = 0.0f;
  open.emplace(0.0f, s);
  const float straight = static_cast<float>(m.resolution);
  const float diagonal = static_cast<float>(m.resolution * M_SQRT2);
  const float penalty = static_cast<float>(costmap.tight_penalty);
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > wf.cost_m[static_cast<size_t>(i)]) continue;
    const int c = i % m.width, r = i / m.width;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        if (dc == 0 && dr == 0) continue;
        const int nc = c + dc, nr = r + dr;
        if (!costmap.Passable(nc, nr)) continue;
        if (dc != 0 && dr != 0 && (!costmap.Passable(c + dc, r) || !costmap.Passable(c, r + dr)))
          continue;  // no corner cutting
        const float step = dc != 0 && dr != 0 ? diagonal : straight;
        const float nd = d + (costmap.Traversable(nc, nr) ? step : penalty * step);
        const size_t j = m.Index(nc, nr);
        if (nd < wf.cost_m[j]) {
          wf.cost_m[j] = nd;
          wf.parent[j] = i;
          open.emplace(nd, static_cast<std::int32_t>(j));
        }
      }
  }
  return wf;
}

std::vector<Eigen::Vector2d> Wavefront::PathTo(int c, int r) const {
  std::vector<Eigen::Vector2d> path;
  const MapSnapshot& m = *costmap->map;
  if (!std::isfinite(Cost(c, r))) return path;
  for (std::int32_t i = static_cast<std::int32_t>(m.Index(c, r)); i >= 0;
       i = parent[static_cast<size_t>(i)])
    path.push_back(m.Center(i % m.width, i / m.width));
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace rbpf::exploration
