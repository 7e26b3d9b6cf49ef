// "Where next?" from a program outside the project, through the suggest-only API: a map_server
// map in ROS's layout (here the world's own map, known only within 3 m of the start, as if the
// robot had seen that much), the robot's pose, and the ranked goals back. Prints them and exits
// 0 when there is at least one; 1 when there is none (with the reason); 2 on bad input.
#include <cmath>
#include <cstdio>
#include <exception>

#include "exploration/suggest.h"
#include "sim/truth_map.h"
#include "sim/world.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: where_next WORLD.yaml\n");
    return 2;
  }
  try {
    const rbpf::sim::WorldOptions world = rbpf::sim::LoadWorldOptions(argv[1], {});
    const rbpf::sim::TruthMap truth = rbpf::sim::LoadMapServer(world.map_yaml);
    rbpf::exploration::MapMessage map;
    map.width = truth.width;
    map.height = truth.height;
    map.resolution = truth.resolution;
    map.origin = truth.origin;
    for (int row = 0; row < truth.height; ++row)
      for (int col = 0; col < truth.width; ++col) {
        const double x = truth.origin.x + (col + 0.5) * truth.resolution;
        const double y = truth.origin.y + (row + 0.5) * truth.resolution;
        const bool seen = std::hypot(x - world.start.x, y - world.start.y) < 3.0;
        map.data.push_back(seen ? truth.At(col, row) : std::int8_t{-1});
      }
    const rbpf::exploration::Suggestion s = rbpf::exploration::Suggest(map, world.start);
    std::printf("%s: %zu frontiers, %zu goals%s%s\n", s.status.c_str(), s.frontiers, s.goals.size(),
                s.reason.empty() ? "" : ": ", s.reason.c_str());
    for (size_t i = 0; i < s.goals.size(); ++i)
      std::printf("  %zu: %s goal (%.2f, %.2f, %.2f rad), path %.2f m, score %.3f\n", i + 1,
                  s.goals[i].type.c_str(), s.goals[i].goal.x, s.goals[i].goal.y,
                  s.goals[i].goal.theta, s.goals[i].path_m, s.goals[i].score);
    return s.goals.empty() ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "where_next: %s\n", e.what());
    return 2;
  }
}
