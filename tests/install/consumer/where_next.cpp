// "Where next?" from a program outside the project: loads a world (a map_server map and a start
// pose), integrates one 360-degree scan taken there into an occupancy grid, and asks the
// frontier planner for its ranked goals without planning a path (suggest only). Prints them and
// exits 0 when there is at least one; 1 otherwise.
#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

#include "exploration/planner.h"
#include "exploration/strategy.h"
#include "mapper/occupancy_grid.h"
#include "sim/world.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: where_next WORLD.yaml\n");
    return 2;
  }
  try {
    const rbpf::sim::World world = rbpf::sim::LoadWorld(argv[1], {});
    const rbpf::mapper::Pose2 start = world.options().start;
    rbpf::mapper::OccupancyGrid grid(rbpf::mapper::GridParams{});
    const Eigen::Vector2d origin(start.x, start.y);
    const double max_range = 6.0;
    std::vector<Eigen::Vector2d> ends;
    std::vector<bool> hit;
    for (int b = 0; b < 360; ++b) {
      const double a = b * M_PI / 180.0;
      const double r = world.CastRay(origin.x(), origin.y(), a, max_range);
      ends.push_back(origin + std::min(r, max_range) * Eigen::Vector2d(std::cos(a), std::sin(a)));
      hit.push_back(r < max_range);
    }
    grid.IntegrateScan(origin, ends, hit);
    rbpf::exploration::ExplorationPlanner planner(rbpf::exploration::PlannerConfig{},
                                                  rbpf::exploration::MakeFrontierStrategy(15.0));
    const rbpf::exploration::Decision d = planner.Decide(grid, start, /*plan_path=*/false);
    std::printf("%zu frontiers, %zu ranked goals\n", d.frontiers, d.ranked.size());
    for (size_t i = 0; i < d.ranked.size() && i < 5; ++i) {
      const auto& c = d.ranked[i].candidate;
      std::printf("  %zu: goal (%.2f, %.2f) path %.2f m score %.3f\n", i + 1, c.goal.x, c.goal.y,
                  c.path_m, c.score);
    }
    return d.status == rbpf::exploration::DecisionStatus::kGoal && !d.ranked.empty() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "where_next: %s\n", e.what());
    return 2;
  }
}
