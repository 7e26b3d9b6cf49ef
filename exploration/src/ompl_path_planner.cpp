// The only file that includes OMPL: an adapter from our costmap to an OMPL planning problem.
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <cmath>

#include "exploration/path_planner.h"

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
  const MapSnapshot& m = *costmap.map;
  const double len = (b - a).norm();
  const int steps = 1 + static_cast<int>(std::ceil(len / (0.5 * m.resolution)));
  for (int s = 0; s <= steps; ++s) {
    const Eigen::Vector2i c = m.CellOf(a + (b - a) * (static_cast<double>(s) / steps));
    if (tight_ok ? !costmap.Passable(c.x(), c.y()) : !costmap.Traversable(c.x(), c.y()))
      return false;
  }
  return true;
}

namespace {

std::optional<std::vector<Eigen::Vector2d>> PlanOnce(const Costmap& costmap,
                                                     const Eigen::Vector2d& start,
                                                     const Eigen::Vector2d& goal,
                                                     const PathPlannerOptions& options,
                                                     bool tight_ok) {
  const MapSnapshot& m = *costmap.map;
  auto valid_at = [&](double x, double y) {
    const Eigen::Vector2i c = m.CellOf({x, y});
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
  // Shortcut: from each kept vertex, jump to the farthest vertex in sight.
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

}  // namespace

std::optional<std::vector<Eigen::Vector2d>> PlanPath(const Costmap& costmap,
                                                     const Eigen::Vector2d& start,
                                                     const Eigen::Vector2d& goal,
                                                     const PathPlannerOptions& options) {
  static const QuietOmpl quiet;
  if (costmap.map->width == 0) return std::nullopt;
  if (auto path = PlanOnce(costmap, start, goal, options, /*tight_ok=*/false)) return path;
  return PlanOnce(costmap, start, goal, options, /*tight_ok=*/true);
}

}  // namespace rbpf::exploration
