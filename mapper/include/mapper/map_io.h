#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mapper/occupancy_grid.h"
#include "mapper/pose2.h"

namespace rbpf::mapper {

// Writes `content` to `path` through a temporary file and a rename, so a reader never sees a
// half-written file and an existing file survives a failed write. Throws InputError on failure.
void WriteFileAtomic(const std::string& path, const std::string& content);

// An 8-bit image of the known part of a grid: row 0 is the top (max y), as map_server wants.
struct GridImage {
  int width = 0, height = 0;
  double origin_x = 0.0, origin_y = 0.0;  // world position of the lower-left corner
  double resolution = 0.05;
  std::vector<std::uint8_t> pixels;  // 254 free, 0 occupied, 205 unknown
  CellBox box;
};

// Rasterizes the observed part of `grid` plus `margin` cells: occupied (p > 0.5) -> 0,
// free (observed, p <= 0.5) -> 254, never observed -> 205.
GridImage RasterizeTrinary(const OccupancyGrid& grid, int margin = 5);

// ROS map_server / nav2 format (docs/formats.md §2.1): DIR/STEM.pgm (P5) and DIR/STEM.yaml with
// image, mode trinary, resolution, origin, negate 0, occupied_thresh 0.65, free_thresh 0.196.
void WriteMapServer(const GridImage& image, const std::string& dir, const std::string& stem);

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

// An RGB picture of a metric area (row 0 = top = max y), white at first; drawn on in world
// coordinates and encoded as PNG with libpng.
class Canvas {
 public:
  Canvas(int width, int height, double origin_x, double origin_y, double resolution);
  int width() const { return width_; }
  int height() const { return height_; }
  void SetPixel(int col, int row_from_top, Rgb c);
  void Plot(double x, double y, Rgb c);
  void Line(double x0, double y0, double x1, double y1, Rgb c);
  void Path(const std::vector<Pose2>& path, Rgb c);
  void Dot(double x, double y, int radius_px, Rgb c);
  std::string EncodePng() const;
  void WritePng(const std::string& file) const;  // atomically

 private:
  int width_, height_;
  double origin_x_, origin_y_, resolution_;
  std::vector<std::uint8_t> rgb_;
};

// A canvas showing `image`: occupied black, free white, unknown grey.
Canvas CanvasFrom(const GridImage& image);

// The map as an RGB PNG (via libpng) with `path` drawn on it (red), start in green.
void WriteMapPng(const GridImage& image, const std::vector<Pose2>& path, const std::string& file);

// The map as an OctoMap octree (.bt, binary): each occupied cell becomes a column of occupied
// voxels from 0 to `height_m`; each free cell two free voxels at the floor. The pruned tree is
// encoded top-down straight into the file's bytes, without building it: time of the pruned tree,
// memory of the map's block pyramid (about 1.4 bytes per cell of the known box).
void WriteOctomap(const OccupancyGrid& grid, double height_m, const std::string& file);

}  // namespace rbpf::mapper
