#pragma once

#include <string>
#include <vector>

#include "mapper/map_io.h"
#include "sim/world.h"

namespace rbpf::sim {

// A picture of the world (one pixel per cell; obstacles black, free white, unknown grey,
// landmarks dark blue, the start pose as a green dot with a heading tick). Requires a world
// whose map is not rotated relative to the world frame to draw paths at their true place; a
// rotated map is drawn in its own grid frame.
mapper::Canvas WorldCanvas(const World& world);

struct DrawnPath {
  std::vector<Pose2> poses;
  mapper::Rgb colour;
};

// The world with paths drawn on it, written atomically as PNG.
void WriteWorldPng(const World& world, const std::vector<DrawnPath>& paths,
                   const std::string& file);

}  // namespace rbpf::sim
