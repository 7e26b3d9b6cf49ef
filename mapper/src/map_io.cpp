#include "mapper/map_io.h"

#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "mapper/error.h"

namespace rbpf::mapper {

void WriteFileAtomic(const std::string& path, const std::string& content) {
  // The temporary file is created exclusively under a fresh name (mkstemp: O_CREAT | O_EXCL, so
  // a link planted at any name is never followed) beside the target, and renamed over it.
  std::string tmp = path + ".tmp.XXXXXX";
  const int fd = mkstemp(tmp.data());
  if (fd < 0) throw InputError(path + ": cannot write: " + std::strerror(errno));
  auto fail = [&](const char* what) {
    const int err = errno;
    close(fd);
    unlink(tmp.c_str());
    throw InputError(path + ": " + what + ": " + std::strerror(err));
  };
  fchmod(fd, 0644);
  const char* p = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t n = write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write failed");
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (close(fd) != 0) {
    const int err = errno;
    unlink(tmp.c_str());
    throw InputError(path + ": write failed: " + std::strerror(err));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    unlink(tmp.c_str());
    throw InputError(path + ": cannot rename temporary file into place: " + std::strerror(err));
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

// The image's colours as a palette and one index per pixel, if it has at most 256 colours (maps,
// and frames drawn in a few colours); false otherwise. An open-addressing table of 24-bit keys.
bool Palettize(const std::vector<std::uint8_t>& rgb, std::vector<png_color>* palette,
               std::vector<std::uint8_t>* index) {
  constexpr std::uint32_t kEmpty = 0xffffffffu;
  constexpr int kSlotBits = 10;  // 1024 slots for at most 256 keys
  std::array<std::uint32_t, 1 << kSlotBits> keys;
  std::array<std::uint8_t, 1 << kSlotBits> values{};
  keys.fill(kEmpty);
  palette->clear();
  index->resize(rgb.size() / 3);
  std::uint32_t last = kEmpty;
  std::uint8_t last_value = 0;
  for (size_t k = 0; k < index->size(); ++k) {
    const std::uint32_t key =
        (std::uint32_t{rgb[3 * k]} << 16) | (std::uint32_t{rgb[3 * k + 1]} << 8) | rgb[3 * k + 2];
    if (key != last) {
      std::uint32_t slot = (key * 2654435761u) >> (32 - kSlotBits);
      while (keys[slot] != key && keys[slot] != kEmpty) slot = (slot + 1) & ((1u << kSlotBits) - 1);
      if (keys[slot] == kEmpty) {
        if (palette->size() == 256) return false;
        keys[slot] = key;
        values[slot] = static_cast<std::uint8_t>(palette->size());
        palette->push_back({rgb[3 * k], rgb[3 * k + 1], rgb[3 * k + 2]});
      }
      last = key;
      last_value = values[slot];
    }
    (*index)[k] = last_value;
  }
  return true;
}

// Rows of `stride` bytes as a PNG of the given colour type (libpng's setjmp error handling: no
// local of this function changes after setjmp).
std::string EncodeRows(int w, int h, int colour_type, const std::vector<png_color>& palette,
                       const std::vector<std::uint8_t>& rows, size_t stride) {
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
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 8, colour_type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (!palette.empty()) png_set_PLTE(png, info, palette.data(), static_cast<int>(palette.size()));
  png_write_info(png, info);
  for (int y = 0; y < h; ++y)
    png_write_row(png, const_cast<png_bytep>(&rows[static_cast<size_t>(y) * stride]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

// An RGB image as PNG: 8-bit palette when it has at most 256 colours (a third of the bytes to
// filter and compress), RGB otherwise. Either decodes to the same pixels.
std::string EncodePngRgb(int w, int h, const std::vector<std::uint8_t>& rgb) {
  std::vector<png_color> palette;
  std::vector<std::uint8_t> index;
  if (Palettize(rgb, &palette, &index))
    return EncodeRows(w, h, PNG_COLOR_TYPE_PALETTE, palette, index, static_cast<size_t>(w));
  return EncodeRows(w, h, PNG_COLOR_TYPE_RGB, {}, rgb, static_cast<size_t>(w) * 3);
}

}  // namespace

Canvas::Canvas(int width, int height, double origin_x, double origin_y, double resolution)
    : width_(width),
      height_(height),
      origin_x_(origin_x),
      origin_y_(origin_y),
      resolution_(resolution),
      rgb_(static_cast<size_t>(width) * static_cast<size_t>(height) * 3, 255) {}

void Canvas::SetPixel(int col, int row_from_top, Rgb c) {
  if (col < 0 || row_from_top < 0 || col >= width_ || row_from_top >= height_) return;
  const size_t k =
      (static_cast<size_t>(row_from_top) * static_cast<size_t>(width_) + static_cast<size_t>(col)) *
      3;
  rgb_[k] = c.r;
  rgb_[k + 1] = c.g;
  rgb_[k + 2] = c.b;
}

void Canvas::Plot(double x, double y, Rgb c) {
  const int col = static_cast<int>(std::floor((x - origin_x_) / resolution_));
  const int row = height_ - 1 - static_cast<int>(std::floor((y - origin_y_) / resolution_));
  SetPixel(col, row, c);
}

void Canvas::Line(double x0, double y0, double x1, double y1, Rgb c) {
  const double dx = x1 - x0, dy = y1 - y0;
  const int steps = 1 + static_cast<int>(std::hypot(dx, dy) / (0.5 * resolution_));
  for (int s = 0; s <= steps; ++s) {
    const double t = static_cast<double>(s) / steps;
    Plot(x0 + t * dx, y0 + t * dy, c);
  }
}

void Canvas::Path(const std::vector<Pose2>& path, Rgb c) {
  for (size_t i = 1; i < path.size(); ++i)
    Line(path[i - 1].x, path[i - 1].y, path[i].x, path[i].y, c);
}

void Canvas::Dot(double x, double y, int radius_px, Rgb c) {
  for (int dy = -radius_px; dy <= radius_px; ++dy)
    for (int dx = -radius_px; dx <= radius_px; ++dx)
      if (dx * dx + dy * dy <= radius_px * radius_px + radius_px)
        Plot(x + dx * resolution_, y + dy * resolution_, c);
}

std::string Canvas::EncodePng() const { return EncodePngRgb(width_, height_, rgb_); }

void Canvas::WritePng(const std::string& file) const { WriteFileAtomic(file, EncodePng()); }

Canvas CanvasFrom(const GridImage& image) {
  Canvas canvas(image.width, image.height, image.origin_x, image.origin_y, image.resolution);
  for (int row = 0; row < image.height; ++row)
    for (int col = 0; col < image.width; ++col) {
      const std::uint8_t v =
          image.pixels[static_cast<size_t>(row) * static_cast<size_t>(image.width) +
                       static_cast<size_t>(col)];
      const std::uint8_t g = v == 0 ? 0 : (v == 254 ? 255 : 180);
      canvas.SetPixel(col, row, {g, g, g});
    }
  return canvas;
}

void WriteMapPng(const GridImage& image, const std::vector<Pose2>& path, const std::string& file) {
  Canvas canvas = CanvasFrom(image);
  canvas.Path(path, {220, 30, 30});
  if (!path.empty()) canvas.Dot(path[0].x, path[0].y, 2, {0, 170, 0});
  canvas.WritePng(file);
}

}  // namespace rbpf::mapper
