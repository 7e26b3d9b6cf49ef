#include "mapper/map_io.h"

#include <png.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "mapper/error.h"

namespace rbpf::mapper {

void WriteFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot write");
    out << content;
    out.flush();
    if (!out) throw InputError(path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot rename temporary file into place");
  }
}

GridImage RasterizeTrinary(const OccupancyGrid& grid, int margin) {
  GridImage img;
  img.resolution = grid.resolution();
  CellBox box = grid.KnownBounds();
  if (box.empty()) box.min = box.max = Eigen::Array2i(0, 0);
  box.min -= margin;
  box.max += margin;
  img.box = box;
  img.width = box.max.x() - box.min.x() + 1;
  img.height = box.max.y() - box.min.y() + 1;
  img.origin_x = box.min.x() * img.resolution;
  img.origin_y = box.min.y() * img.resolution;
  img.pixels.assign(static_cast<size_t>(img.width) * static_cast<size_t>(img.height), 205);
  for (int row = 0; row < img.height; ++row) {
    const int j = box.max.y() - row;
    for (int col = 0; col < img.width; ++col) {
      const GridCell& c = grid.At(box.min.x() + col, j);
      if (!c.known()) continue;
      img.pixels[static_cast<size_t>(row) * static_cast<size_t>(img.width) +
                 static_cast<size_t>(col)] = c.occupied() ? 0 : 254;
    }
  }
  return img;
}

void WriteMapServer(const GridImage& image, const std::string& dir, const std::string& stem) {
  std::string pgm = "P5\n# CREATOR: rbpf-explore " + std::to_string(image.resolution) + " m/pix\n" +
                    std::to_string(image.width) + " " + std::to_string(image.height) + "\n255\n";
  pgm.append(reinterpret_cast<const char*>(image.pixels.data()), image.pixels.size());
  WriteFileAtomic(dir + "/" + stem + ".pgm", pgm);
  char origin[128];
  std::snprintf(origin, sizeof origin, "[%.3f, %.3f, 0.0]", image.origin_x, image.origin_y);
  std::ostringstream yaml;
  yaml << "image: " << stem << ".pgm\n"
       << "mode: trinary\n"
       << "resolution: " << image.resolution << "\n"
       << "origin: " << origin << "\n"
       << "negate: 0\n"
       << "occupied_thresh: 0.65\n"
       << "free_thresh: 0.196\n";
  WriteFileAtomic(dir + "/" + stem + ".yaml", yaml.str());
}

namespace {

void PngWrite(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}
void PngFlush(png_structp) {}

std::string EncodePngRgb(int w, int h, const std::vector<std::uint8_t>& rgb) {
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) throw std::runtime_error("libpng: out of memory");
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng: encoding failed");
  }
  png_set_write_fn(png, &out, PngWrite, PngFlush);
  png_set_compression_level(png, 3);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < h; ++y)
    png_write_row(png,
                  const_cast<png_bytep>(&rgb[static_cast<size_t>(y) * static_cast<size_t>(w) * 3]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace

void WriteMapPng(const GridImage& image, const std::vector<Pose2>& path, const std::string& file) {
  const int w = image.width, h = image.height;
  std::vector<std::uint8_t> rgb(static_cast<size_t>(w) * static_cast<size_t>(h) * 3);
  for (size_t k = 0; k < image.pixels.size(); ++k) {
    const std::uint8_t v = image.pixels[k];
    const std::uint8_t g = v == 0 ? 0 : (v == 254 ? 255 : 180);
    rgb[3 * k] = rgb[3 * k + 1] = rgb[3 * k + 2] = g;
  }
  auto put = [&](double x, double y, std::uint8_t r, std::uint8_t gg, std::uint8_t b) {
    const int col = static_cast<int>(std::floor((x - image.origin_x) / image.resolution));
    const int row = h - 1 - static_cast<int>(std::floor((y - image.origin_y) / image.resolution));
    if (col < 0 || row < 0 || col >= w || row >= h) return;
    const size_t k =
        (static_cast<size_t>(row) * static_cast<size_t>(w) + static_cast<size_t>(col)) * 3;
    rgb[k] = r;
    rgb[k + 1] = gg;
    rgb[k + 2] = b;
  };
  for (size_t i = 1; i < path.size(); ++i) {
    const double dx = path[i].x - path[i - 1].x, dy = path[i].y - path[i - 1].y;
    const int steps = 1 + static_cast<int>(std::hypot(dx, dy) / (0.5 * image.resolution));
    for (int s = 0; s <= steps; ++s) {
      const double t = static_cast<double>(s) / steps;
      put(path[i - 1].x + t * dx, path[i - 1].y + t * dy, 220, 30, 30);
    }
  }
  if (!path.empty())
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx)
        put(path[0].x + dx * image.resolution, path[0].y + dy * image.resolution, 0, 170, 0);
  WriteFileAtomic(file, EncodePngRgb(w, h, rgb));
}

}  // namespace rbpf::mapper
