#include "sim/map_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mapper/map_io.h"

namespace rbpf::sim {

MapBuilder::MapBuilder(double width_m, double height_m, double resolution, std::uint8_t background)
    : width_(static_cast<int>(std::lround(width_m / resolution))),
      height_(static_cast<int>(std::lround(height_m / resolution))),
      resolution_(resolution),
      pixels_(static_cast<size_t>(width_) * static_cast<size_t>(height_), background) {}

void MapBuilder::SetPixel(int col, int row, std::uint8_t value) {
  if (col < 0 || row < 0 || col >= width_ || row >= height_) return;
  pixels_[static_cast<size_t>(row) * width_ + col] = value;
}

std::uint8_t MapBuilder::Pixel(int col, int row) const {
  return pixels_[static_cast<size_t>(row) * width_ + col];
}

Eigen::Vector2d MapBuilder::PixelCenter(int col, int row) const {
  return {(col + 0.5) * resolution_, (row + 0.5) * resolution_};
}

void MapBuilder::Rect(double x0, double y0, double x1, double y1, std::uint8_t value) {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  const int c0 = std::max(0, static_cast<int>(std::ceil(x0 / resolution_ - 0.5)));
  const int c1 = std::min(width_ - 1, static_cast<int>(std::floor(x1 / resolution_ - 0.5)));
  const int r0 = std::max(0, static_cast<int>(std::ceil(y0 / resolution_ - 0.5)));
  const int r1 = std::min(height_ - 1, static_cast<int>(std::floor(y1 / resolution_ - 0.5)));
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) SetPixel(c, r, value);
}

void MapBuilder::Disc(double x, double y, double radius, std::uint8_t value) {
  const int c0 = static_cast<int>(std::floor((x - radius) / resolution_)) - 1;
  const int c1 = static_cast<int>(std::ceil((x + radius) / resolution_)) + 1;
  const int r0 = static_cast<int>(std::floor((y - radius) / resolution_)) - 1;
  const int r1 = static_cast<int>(std::ceil((y + radius) / resolution_)) + 1;
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      const Eigen::Vector2d p = PixelCenter(c, r);
      if ((p - Eigen::Vector2d(x, y)).squaredNorm() <= radius * radius) SetPixel(c, r, value);
    }
}

void MapBuilder::Wall(double x0, double y0, double x1, double y1, double thickness,
                      std::uint8_t value) {
  const Eigen::Vector2d a(x0, y0), b(x1, y1), ab = b - a;
  const double h = 0.5 * thickness, len2 = ab.squaredNorm();
  const int c0 = static_cast<int>(std::floor((std::min(x0, x1) - h) / resolution_)) - 1;
  const int c1 = static_cast<int>(std::ceil((std::max(x0, x1) + h) / resolution_)) + 1;
  const int r0 = static_cast<int>(std::floor((std::min(y0, y1) - h) / resolution_)) - 1;
  const int r1 = static_cast<int>(std::ceil((std::max(y0, y1) + h) / resolution_)) + 1;
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      const Eigen::Vector2d p = PixelCenter(c, r);
      const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      if ((a + t * ab - p).squaredNorm() <= h * h) SetPixel(c, r, value);
    }
}

void MapBuilder::WallLoop(const std::vector<Eigen::Vector2d>& pts, double thickness) {
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto& a = pts[i];
    const auto& b = pts[(i + 1) % pts.size()];
    Wall(a.x(), a.y(), b.x(), b.y(), thickness);
  }
}

std::string MapBuilder::Yaml(const std::string& image) const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "image: %s\nmode: trinary\nresolution: %.3f\norigin: [0.000, 0.000, 0.0]\n"
                "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
                image.c_str(), resolution_);
  return buf;
}

void MapBuilder::WritePng(const std::string& dir, const std::string& stem) const {
  mapper::Canvas canvas(width_, height_, 0.0, 0.0, resolution_);
  for (int r = 0; r < height_; ++r)
    for (int c = 0; c < width_; ++c) {
      const std::uint8_t v = Pixel(c, r);
      canvas.SetPixel(c, height_ - 1 - r, {v, v, v});
    }
  canvas.WritePng(dir + "/" + stem + ".png");
  mapper::WriteFileAtomic(dir + "/" + stem + ".yaml", Yaml(stem + ".png"));
}

void MapBuilder::WritePgm(const std::string& dir, const std::string& stem) const {
  std::string data = "P5\n" + std::to_string(width_) + " " + std::to_string(height_) + "\n255\n";
  for (int r = height_ - 1; r >= 0; --r)
    for (int c = 0; c < width_; ++c) data += static_cast<char>(Pixel(c, r));
  mapper::WriteFileAtomic(dir + "/" + stem + ".pgm", data);
  mapper::WriteFileAtomic(dir + "/" + stem + ".yaml", Yaml(stem + ".pgm"));
}

}  // namespace rbpf::sim
