// ROS map_server / nav2 map loading (docs/formats.md §1.3; nav2_map_server/src/map_io.cpp).
#include <png.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mapper/error.h"
#include "mapper/text.h"
#include "sim/truth_map.h"
#include "sim/world.h"

namespace rbpf::sim {

using mapper::InputError;

namespace {

std::string Dirname(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::string Resolve(const std::string& base_file, const std::string& path) {
  if (!path.empty() && path[0] == '/') return path;
  return Dirname(base_file) + "/" + path;
}

// Next header token of a PGM, skipping whitespace and '#' comments.
bool PgmToken(std::istream& in, std::string* token) {
  token->clear();
  int c;
  while ((c = in.get()) != EOF) {
    if (c == '#') {
      while ((c = in.get()) != EOF && c != '\n') {
      }
      continue;
    }
    if (std::isspace(c)) {
      if (!token->empty()) return true;
      continue;
    }
    if (token->size() >= 32) return false;  // no PGM token is this long (a map at /dev/zero)
    token->push_back(static_cast<char>(c));
  }
  return !token->empty();
}

int PgmNumber(std::istream& in, const std::string& path, const char* what) {
  std::string t;
  if (!PgmToken(in, &t)) throw InputError(path + ": malformed PGM header: missing " + what);
  char* end = nullptr;
  const long v = std::strtol(t.c_str(), &end, 10);
  if (*end != '\0' || v <= 0 || v > 1000000)
    throw InputError(path + ": malformed PGM header: bad " + what + " '" + t + "'");
  return static_cast<int>(v);
}

// A world's preprocessing and the loop's grids take about kBytesPerWorldCell bytes per cell of
// the world map (a 20,000 x 20,000 map grew rbpf-explore to 8.6 GB before its first scan), so
// the size is checked from the image's header, before anything is allocated for it.
void CheckMapSize(const std::string& path, long long width, long long height) {
  const double cells = static_cast<double>(width) * static_cast<double>(height);
  if (cells <= kMaxWorldCells) return;
  char b[200];
  std::snprintf(b, sizeof b,
                ": a %lld x %lld map is larger than a world may be (%.0f M cells; this one "
                "would need about %.1f GB): crop it or coarsen its resolution",
                width, height, kMaxWorldCells / 1e6, cells * kBytesPerWorldCell / 1e9);
  throw InputError(path + b);
}

GreyImage ReadPgm(const std::string& path, std::ifstream& in) {
  std::string magic;
  PgmToken(in, &magic);
  if (magic != "P5" && magic != "P2")
    throw InputError(path + ": malformed PGM header: magic '" + magic + "' is not P5 or P2");
  GreyImage img;
  img.width = PgmNumber(in, path, "width");
  img.height = PgmNumber(in, path, "height");
  const int maxval = PgmNumber(in, path, "maxval");
  if (maxval > 65535) throw InputError(path + ": malformed PGM header: maxval > 65535");
  CheckMapSize(path, img.width, img.height);
  const size_t n = static_cast<size_t>(img.width) * static_cast<size_t>(img.height);
  // The raster must be in the file before anything is allocated for it: a P5 raster holds n
  // pixels of 1 or 2 bytes, a P2 one at least a digit and a separator per pixel but the last.
  {
    const std::streamoff here = in.tellg();
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && here >= 0) {
      const unsigned long long left = size - static_cast<unsigned long long>(here);
      const unsigned long long need =
          magic == "P5" ? n * (maxval < 256 ? 1ull : 2ull) : (n > 0 ? 2ull * n - 1 : 0);
      if (left < need)
        throw InputError(path + ": truncated PGM: a " + std::to_string(img.width) + "x" +
                         std::to_string(img.height) + " raster needs at least " +
                         std::to_string(need) + " bytes, the file has " + std::to_string(left) +
                         " after its header");
    }
  }
  img.grey.resize(n);
  img.alpha.assign(n, 255);
  auto scale = [&](long v) {
    if (v > maxval) throw InputError(path + ": pixel value " + std::to_string(v) + " > maxval");
    return static_cast<std::uint8_t>(std::lround(255.0 * static_cast<double>(v) / maxval));
  };
  if (magic == "P5") {
    // Exactly one whitespace byte separates maxval from the raster (already consumed).
    const size_t bytes = maxval < 256 ? 1 : 2;
    std::vector<unsigned char> raw(n * bytes);
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size()));
    if (static_cast<size_t>(in.gcount()) != raw.size())
      throw InputError(path + ": truncated PGM: expected " + std::to_string(raw.size()) +
                       " raster bytes, got " + std::to_string(in.gcount()));
    for (size_t i = 0; i < n; ++i)
      img.grey[i] = scale(bytes == 1 ? raw[i] : (raw[2 * i] << 8 | raw[2 * i + 1]));
  } else {
    std::string t;
    for (size_t i = 0; i < n; ++i) {
      if (!PgmToken(in, &t))
        throw InputError(path + ": truncated PGM: " + std::to_string(i) + " of " +
                         std::to_string(n) + " pixels");
      char* end = nullptr;
      const long v = std::strtol(t.c_str(), &end, 10);
      if (*end != '\0' || v < 0) throw InputError(path + ": bad PGM pixel '" + t + "'");
      img.grey[i] = scale(v);
    }
  }
  return img;
}

GreyImage ReadPng(const std::string& path) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str()))
    throw InputError(path + ": unreadable PNG: " + image.message);
  image.format = PNG_FORMAT_RGBA;
  try {
    CheckMapSize(path, static_cast<long long>(image.width), static_cast<long long>(image.height));
  } catch (...) {
    png_image_free(&image);
    throw;
  }
  std::vector<png_byte> rgba(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, rgba.data(), 0, nullptr)) {
    const std::string msg = image.message;
    png_image_free(&image);
    throw InputError(path + ": unreadable PNG: " + msg);
  }
  GreyImage img;
  img.width = static_cast<int>(image.width);
  img.height = static_cast<int>(image.height);
  const size_t n = static_cast<size_t>(img.width) * static_cast<size_t>(img.height);
  img.grey.resize(n);
  img.alpha.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const int sum = rgba[4 * i] + rgba[4 * i + 1] + rgba[4 * i + 2];
    img.grey[i] = static_cast<std::uint8_t>((sum + 1) / 3);  // nav2 averages the channels
    img.alpha[i] = rgba[4 * i + 3];
  }
  return img;
}

std::string LineOf(const YAML::Node& n) {
  return n.Mark().line >= 0 ? ":" + std::to_string(n.Mark().line + 1) : std::string();
}

double YamlNumber(const YAML::Node& n, const std::string& file, const std::string& key) {
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) throw YAML::Exception(n.Mark(), "not finite");
    return v;
  } catch (const YAML::Exception&) {
    throw InputError(file + LineOf(n) + ": key '" + key + "' must be a number");
  }
}

}  // namespace

GreyImage ReadGreyImage(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open map image");
  char head[8] = {};
  in.read(head, 8);
  if (in.gcount() == 8 && png_sig_cmp(reinterpret_cast<png_const_bytep>(head), 0, 8) == 0)
    return ReadPng(path);
  in.clear();
  in.seekg(0);
  if (head[0] == 'P') return ReadPgm(path, in);
  throw InputError(path + ": map image is neither PGM (P2/P5) nor PNG");
}

MapServerParams ReadMapServerYaml(const std::string& yaml_path) {
  YAML::Node doc;
  {
    const std::string text = mapper::ReadTextFile(yaml_path, "map YAML");
    try {
      doc = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw InputError(yaml_path + ":" + std::to_string(e.mark.line + 1) +
                       ": malformed YAML: " + e.msg);
    }
  }
  if (!doc.IsMap()) throw InputError(yaml_path + ": a map YAML must be a mapping");
  static const char* const kKeys[] = {
      "image", "mode", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"};
  for (const auto& kv : doc) {
    const std::string key = kv.first.Scalar();
    bool known = false;
    for (const char* k : kKeys) known = known || key == k;
    if (!known)
      throw InputError(yaml_path + LineOf(kv.first) + ": unknown key '" + key +
                       "' (map_server keys: image, mode, resolution, origin, negate, "
                       "occupied_thresh, free_thresh)");
  }
  MapServerParams p;
  for (const char* k : {"image", "resolution", "origin"})
    if (!doc[k]) throw InputError(yaml_path + ": missing key '" + std::string(k) + "'");
  if (!doc["image"].IsScalar() || doc["image"].Scalar().empty())
    throw InputError(yaml_path + LineOf(doc["image"]) + ": key 'image' must be a file name");
  p.image = Resolve(yaml_path, doc["image"].Scalar());
  p.resolution = YamlNumber(doc["resolution"], yaml_path, "resolution");
  if (p.resolution <= 0.0 || p.resolution > 10.0)
    throw InputError(yaml_path + LineOf(doc["resolution"]) +
                     ": key 'resolution' must be in (0, 10] m per pixel");
  const YAML::Node o = doc["origin"];
  if (!o.IsSequence() || o.size() != 3)
    throw InputError(yaml_path + LineOf(o) + ": key 'origin' must be [x, y, yaw]");
  p.origin = {YamlNumber(o[0], yaml_path, "origin"), YamlNumber(o[1], yaml_path, "origin"),
              YamlNumber(o[2], yaml_path, "origin")};
  if (doc["mode"]) {
    const std::string m = doc["mode"].Scalar();
    if (m == "trinary")
      p.mode = MapMode::kTrinary;
    else if (m == "scale")
      p.mode = MapMode::kScale;
    else if (m == "raw")
      p.mode = MapMode::kRaw;
    else
      throw InputError(yaml_path + LineOf(doc["mode"]) +
                       ": key 'mode' must be trinary, scale or "
                       "raw, got '" +
                       m + "'");
  }
  if (doc["negate"]) {
    const double v = YamlNumber(doc["negate"], yaml_path, "negate");
    if (v != 0.0 && v != 1.0)
      throw InputError(yaml_path + LineOf(doc["negate"]) + ": key 'negate' must be 0 or 1");
    p.negate = v == 1.0;
  }
  if (doc["occupied_thresh"])
    p.occupied_thresh = YamlNumber(doc["occupied_thresh"], yaml_path, "occupied_thresh");
  if (doc["free_thresh"]) p.free_thresh = YamlNumber(doc["free_thresh"], yaml_path, "free_thresh");
  if (!(p.free_thresh >= 0.0 && p.free_thresh < p.occupied_thresh && p.occupied_thresh <= 1.0))
    throw InputError(yaml_path + ": need 0 <= free_thresh < occupied_thresh <= 1, got " +
                     std::to_string(p.free_thresh) + " and " + std::to_string(p.occupied_thresh));
  return p;
}

TruthMap CellsFromImage(const GreyImage& image, const MapServerParams& params) {
  TruthMap map;
  map.width = image.width;
  map.height = image.height;
  map.resolution = params.resolution;
  map.origin = params.origin;
  map.cells.resize(image.grey.size());
  for (int row = 0; row < image.height; ++row)
    for (int col = 0; col < image.width; ++col) {
      const size_t k =
          static_cast<size_t>(image.height - 1 - row) * image.width + col;  // top row 0
      const int x = image.grey[k];
      const double p = params.negate ? x / 255.0 : (255.0 - x) / 255.0;
      int v = -1;
      switch (params.mode) {
        case MapMode::kTrinary:
          v = p >= params.occupied_thresh ? 100 : (p <= params.free_thresh ? 0 : -1);
          break;
        case MapMode::kScale:
          if (image.alpha[k] < 255)
            v = -1;
          else if (p >= params.occupied_thresh)
            v = 100;
          else if (p <= params.free_thresh)
            v = 0;
          else
            v = static_cast<int>(std::lround(100.0 * (p - params.free_thresh) /
                                             (params.occupied_thresh - params.free_thresh)));
          break;
        case MapMode::kRaw:
          v = x <= 100 ? x : -1;
          break;
      }
      map.cells[static_cast<size_t>(row) * image.width + col] = static_cast<std::int8_t>(v);
    }
  return map;
}

TruthMap LoadMapServer(const std::string& yaml_path) {
  const MapServerParams params = ReadMapServerYaml(yaml_path);
  TruthMap map = CellsFromImage(ReadGreyImage(params.image), params);
  map.source = yaml_path;
  return map;
}

}  // namespace rbpf::sim
