#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace rbpf::sim {

// Draws a map_server map from geometric primitives (for the shipped worlds and for tests).
// Pixel values as map_saver writes them: 0 occupied, 254 free, 205 unknown. Coordinates are
// metres in the map frame, origin at the lower-left corner.
class MapBuilder {
 public:
  static constexpr std::uint8_t kOccupied = 0, kFree = 254, kUnknown = 205;

  MapBuilder(double width_m, double height_m, double resolution,
             std::uint8_t background = kUnknown);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }

  // Every pixel whose centre lies in the shape gets `value`.
  void Rect(double x0, double y0, double x1, double y1, std::uint8_t value);
  void Disc(double x, double y, double radius, std::uint8_t value);
  // A thick segment (all points within thickness/2 of it).
  void Wall(double x0, double y0, double x1, double y1, double thickness,
            std::uint8_t value = kOccupied);
  // A closed outline of walls through the points.
  void WallLoop(const std::vector<Eigen::Vector2d>& points, double thickness);
  void SetPixel(int col, int row_from_bottom, std::uint8_t value);
  std::uint8_t Pixel(int col, int row_from_bottom) const;
  Eigen::Vector2d PixelCenter(int col, int row_from_bottom) const;

  // Writes DIR/STEM.png (8-bit grey as RGB) and DIR/STEM.yaml (trinary, negate 0,
  // occupied_thresh 0.65, free_thresh 0.196, origin [0, 0, 0]).
  void WritePng(const std::string& dir, const std::string& stem) const;
  // The same as a binary PGM (P5).
  void WritePgm(const std::string& dir, const std::string& stem) const;

 private:
  std::string Yaml(const std::string& image) const;
  int width_, height_;
  double resolution_;
  std::vector<std::uint8_t> pixels_;  // row 0 = bottom
};

}  // namespace rbpf::sim
