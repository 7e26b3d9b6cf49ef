// The only file that includes OMPL: an adapter from our costmap to an OMPL planning problem.
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "exploration/path_planner.h"
#include "mapper/grid_ray.h"

namespace rbpf::exploration {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// A uniform sampler whose RNG is seeded by us, not by OMPL's process-global seed sequence.
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededRRTConnect : public og::RRTConnect {
 public:
  SeededRRTConnect(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }
};

struct QuietOmpl {
  QuietOmpl() { ompl::msg::noOutputHandler(); }
};

}  // namespace

bool SegmentFree(const Costmap& costmap, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                 bool tight_ok) {
  // Every cell the segment passes through, in order (mapper::GridRay), both side cells where it
  // crosses a cell corner exactly: no point of the segment lies in an unchecked cell, so a
  // follower sampling the path at any resolution finds it valid too (sampling every half cell
  // can clip a corner).
  const MapSnapshot& m = *costmap.map;
  auto ok = [&](int c, int r) {
    return tight_ok ? costmap.Passable(c, r) : costmap.Traversable(c, r);
  };
  const Eigen::Vector2d p0 = (a - m.origin) / m.resolution, p1 = (b - m.origin) / m.resolution;
  const Eigen::Vector2d d = p1 - p0;
  mapper::GridRay ray(p0.x(), p0.y(), d.x(), d.y());
  const int ec = static_cast<int>(std::floor(p1.x())), er = static_cast<int>(std::floor(p1.y()));
  if (!ok(ray.i(), ray.j())) return false;
  for (int n = std::abs(ec - ray.i()) + std::abs(er - ray.j());
       n > 0 && (ray.i() != ec || ray.j() != er); --n) {
    if (ray.at_corner()) {  // both cells beside the corner, then the diagonal one
      if (!ok(ray.i() + ray.step_i(), ray.j()) || !ok(ray.i(), ray.j() + ray.step_j()))
        return false;
      ray.StepDiagonal();
      --n;
    } else {
      ray.Step();
    }
    if (!ok(ray.i(), ray.j())) return false;
  }
  return ok(ec, er);
}

namespace {

// From each kept vertex, the farthest later vertex in straight-line sight.
std::vector<Eigen::Vector2d> Shortcut(const Costmap& costmap,
                                      const std::vector<Eigen::Vector2d>& raw, bool tight_ok) {
  std::vector<Eigen::Vector2d> path{raw.front()};
  std::size_t i = 0;
  while (i + 1 < raw.size()) {
    std::size_t j = raw.size() - 1;
    while (j > i + 1 && !SegmentFree(costmap, raw[i], raw[j], tight_ok)) --j;
    path.push_back(raw[j]);
    i = j;
  }
  return path;
}

// The polyline with points at most `step` apart (its vertices kept).
std::vector<Eigen::Vector2d> Resample(const std::vector<Eigen::Vector2d>& path, double step) {
  std::vector<Eigen::Vector2d> out{path.front()};
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d d = path[i] - path[i - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / step)));
    for (int k = 1; k <= n; ++k) out.push_back(path[i - 1] + d * (static_cast<double>(k) / n));
  }
  return out;
}

std::optional<std::vector<Eigen::Vector2d>> PlanOnce(
    const Costmap& costmap, const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
    const PathPlannerOptions& options, bool tight_ok, const std::vector<float>* tube_d2 = nullptr,
    float tube_limit = 0.0f) {
  const MapSnapshot& m = *costmap.map;
  auto valid_at = [&](double x, double y) {
    const Eigen::Vector2i c = m.CellOf({x, y});
    if (tube_d2 && (!m.Inside(c.x(), c.y()) || (*tube_d2)[m.Index(c.x(), c.y())] > tube_limit))
      return false;
    return tight_ok ? costmap.Passable(c.x(), c.y()) : costmap.Traversable(c.x(), c.y());
  };
  if (!valid_at(start.x(), start.y()) || !valid_at(goal.x(), goal.y())) return std::nullopt;
  if (SegmentFree(costmap, start, goal, tight_ok)) return std::vector<Eigen::Vector2d>{start, goal};

  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, m.origin.x());
  bounds.setHigh(0, m.origin.x() + m.width * m.resolution);
  bounds.setLow(1, m.origin.y());
  bounds.setHigh(1, m.origin.y() + m.height * m.resolution);
  space->setBounds(bounds);
  const std::uint32_t seed = options.seed;
  space->setStateSamplerAllocator([seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, seed * 2654435761u + 17u);
  });
  og::SimpleSetup setup(space);
  setup.setStateValidityChecker([&](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    return valid_at(v->values[0], v->values[1]);
  });
  // Motions are checked every half cell.
  setup.getSpaceInformation()->setStateValidityCheckingResolution(0.5 * m.resolution /
                                                                  space->getMaximumExtent());
  setup.setPlanner(std::make_shared<SeededRRTConnect>(setup.getSpaceInformation(), seed));
  ob::ScopedState<> s(space), g(space);
  s[0] = start.x();
  s[1] = start.y();
  g[0] = goal.x();
  g[1] = goal.y();
  setup.setStartAndGoalStates(s, g, 0.25 * m.resolution);
  ob::IterationTerminationCondition iterations(options.max_iterations);
  const ob::PlannerStatus status = setup.solve(ob::PlannerTerminationCondition(iterations));
  if (status != ob::PlannerStatus::EXACT_SOLUTION) return std::nullopt;

  og::PathGeometric& solution = setup.getSolutionPath();
  // Dense states (every ~2 cells) so that the shortcut below can cut the tree's detours.
  solution.interpolate(static_cast<unsigned>(std::ceil(solution.length() / (2.0 * m.resolution))) +
                       2);
  std::vector<Eigen::Vector2d> raw;
  for (std::size_t i = 0; i < solution.getStateCount(); ++i) {
    const auto* v = solution.getState(i)->as<ob::RealVectorStateSpace::StateType>();
    raw.emplace_back(v->values[0], v->values[1]);
  }
  raw.back() = goal;
  // Shortcut: from each kept vertex, jump to the farthest vertex in sight. The corners of that
  // path are states the tree happened to visit; resampled every two cells, it is pulled taut:
  // each inner point moves to the midpoint of its neighbours (or halfway there) when both its
  // segments stay valid, as an elastic band contracts (Quinlan, Khatib, ICRA 1993), so that the
  // path bends at the inflated obstacles' corners. Each move only shortens the path; a last
  // shortcut drops the points that ended up in line.
  std::vector<Eigen::Vector2d> path =
      Resample(Shortcut(costmap, raw, tight_ok), 2.0 * m.resolution);
  for (int pass = 0; pass < 30; ++pass)
    for (std::size_t i = 1; i + 1 < path.size(); ++i)
      for (const double step : {1.0, 0.5}) {
        const Eigen::Vector2d q = path[i] + step * (0.5 * (path[i - 1] + path[i + 1]) - path[i]);
        if (SegmentFree(costmap, path[i - 1], q, tight_ok) &&
            SegmentFree(costmap, q, path[i + 1], tight_ok)) {
          path[i] = q;
          break;
        }
      }
  return Shortcut(costmap, path, tight_ok);
}

}  // namespace

std::optional<std::vector<Eigen::Vector2d>> PlanPath(const Costmap& costmap,
                                                     const Eigen::Vector2d& start,
                                                     const Eigen::Vector2d& goal,
                                                     const PathPlannerOptions& options,
                                                     const std::vector<Eigen::Vector2d>& guide) {
  static const QuietOmpl quiet;
  const MapSnapshot& m = *costmap.map;
  if (m.width == 0) return std::nullopt;
  // The tube: cells within guide_tube_m of a guide cell.
  const std::vector<float> d2 =
      options.guide_tube_m > 0.0 ? SquaredCellDistanceTo(m, guide) : std::vector<float>{};
  if (!d2.empty()) {
    const double cells = options.guide_tube_m / m.resolution;
    const auto limit = static_cast<float>(cells * cells);
    for (const bool tight_ok : {false, true})
      if (auto path = PlanOnce(costmap, start, goal, options, tight_ok, &d2, limit)) return path;
  }
  if (auto path = PlanOnce(costmap, start, goal, options, /*tight_ok=*/false)) return path;
  return PlanOnce(costmap, start, goal, options, /*tight_ok=*/true);
}

}  // namespace rbpf::exploration
