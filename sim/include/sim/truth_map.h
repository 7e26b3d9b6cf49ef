#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mapper/pose2.h"

namespace rbpf::sim {

using mapper::Pose2;

// A ROS map_server occupancy map as nav2 loads it (docs/formats.md §1.3; nav2_map_server
// map_io.cpp): cells hold -1 (unknown) or 0..100 (occupancy in percent). Row 0 is the BOTTOM row of
// the map (the image's last row); cell (col, row) covers [col, col+1) x [row, row+1) times
// `resolution` in the grid frame, which sits at `origin` (x, y, yaw) in the world frame.
struct TruthMap {
  int width = 0, height = 0;
  double resolution = 0.05;
  Pose2 origin;
  std::vector<std::int8_t> cells;
  std::string source;  // the map YAML it came from

  bool Inside(int col, int row) const {
    return col >= 0 && row >= 0 && col < width && row < height;
  }
  std::int8_t At(int col, int row) const {
    return cells[static_cast<size_t>(row) * static_cast<size_t>(width) + static_cast<size_t>(col)];
  }
};

// A decoded image: 8-bit grey (colour averaged) and alpha, row 0 = top.
struct GreyImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> grey, alpha;
};

// Reads a PGM (P2 or P5, 8 or 16 bit; 16-bit values are scaled to 8) or a PNG (any colour
// type, via libpng). Throws InputError naming the file and what is wrong.
GreyImage ReadGreyImage(const std::string& path);

enum class MapMode { kTrinary, kScale, kRaw };

struct MapServerParams {
  std::string image;  // resolved path
  MapMode mode = MapMode::kTrinary;
  double resolution = 0.0;
  Pose2 origin;
  bool negate = false;
  double occupied_thresh = 0.65, free_thresh = 0.196;
};

// Reads the map YAML: keys image, resolution, origin (required), mode, negate,
// occupied_thresh, free_thresh (optional, nav2's defaults). Unknown keys are errors; the image
// path is relative to the YAML. Throws InputError naming the file, line and key.
MapServerParams ReadMapServerYaml(const std::string& yaml_path);

// Converts an image to cells the way nav2 does: p = (255 - x)/255 (x/255 if negate);
// trinary: p >= occ -> 100, p <= free -> 0, else -1; scale: the same ends, in between
// round(100 (p - free)/(occ - free)), alpha < 255 -> -1; raw: x if x <= 100 else -1.
TruthMap CellsFromImage(const GreyImage& image, const MapServerParams& params);

// ReadMapServerYaml + ReadGreyImage + CellsFromImage.
TruthMap LoadMapServer(const std::string& yaml_path);

}  // namespace rbpf::sim
