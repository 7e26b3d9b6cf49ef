#include "sim/render.h"

#include <cmath>

namespace rbpf::sim {

mapper::Canvas WorldCanvas(const World& world) {
  const TruthMap& m = world.map();
  mapper::Canvas canvas(m.width, m.height, m.origin.x, m.origin.y, m.resolution);
  for (int r = 0; r < m.height; ++r)
    for (int c = 0; c < m.width; ++c) {
      const int v = m.At(c, r);
      std::uint8_t g = v < 0 ? 190 : static_cast<std::uint8_t>(255 - (255 * v) / 100);
      if (world.Obstacle(c, r) && v >= 0) g = std::min<std::uint8_t>(g, 40);
      canvas.SetPixel(c, m.height - 1 - r, {g, g, g});
    }
  for (const Landmark& l : world.options().landmarks) {
    const int px = std::max(1, static_cast<int>(std::lround(l.radius / m.resolution)));
    canvas.Dot(l.x, l.y, px, {20, 40, 140});
  }
  return canvas;
}

void WriteWorldPng(const World& world, const std::vector<DrawnPath>& paths,
                   const std::string& file) {
  mapper::Canvas canvas = WorldCanvas(world);
  for (const auto& p : paths) canvas.Path(p.poses, p.colour);
  const Pose2& s = world.options().start;
  const double len = 0.5;
  canvas.Line(s.x, s.y, s.x + len * std::cos(s.theta), s.y + len * std::sin(s.theta), {0, 150, 0});
  canvas.Dot(s.x, s.y, 3, {0, 170, 0});
  canvas.WritePng(file);
}

}  // namespace rbpf::sim
