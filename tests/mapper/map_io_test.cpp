#include "mapper/map_io.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <png.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace rbpf::mapper {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

OccupancyGrid Wall() {
  GridParams p;
  OccupancyGrid g(p);
  // Beams from the origin to a wall at x = 2 m, y in [-1, 1].
  std::vector<Eigen::Vector2d> ends;
  for (int k = -20; k <= 20; ++k) ends.emplace_back(2.02, 0.05 * k);
  g.IntegrateScan({0.0, 0.0}, ends, std::vector<bool>(ends.size(), true));
  return g;
}

TEST(MapIo, MapServerPgmAndYaml) {
  const OccupancyGrid g = Wall();
  const GridImage img = RasterizeTrinary(g, 2);
  const std::string dir = ::testing::TempDir();
  WriteMapServer(img, dir, "m");
  const std::string pgm = Slurp(dir + "/m.pgm");
  const std::string header = "P5\n";
  ASSERT_EQ(pgm.compare(0, header.size(), header), 0);
  const std::string dims = std::to_string(img.width) + " " + std::to_string(img.height) + "\n255\n";
  const size_t at = pgm.find(dims);
  ASSERT_NE(at, std::string::npos);
  ASSERT_EQ(pgm.size() - (at + dims.size()), static_cast<size_t>(img.width * img.height));
  // Pixel of the wall cell (row 0 = max y) is 0, a cell on the beams is 254, a corner is 205.
  const Eigen::Array2i wall = g.WorldToCell({2.02, 0.0}), free = g.WorldToCell({1.0, 0.0});
  auto pixel = [&](const Eigen::Array2i& c) {
    const int col = c.x() - img.box.min.x(), row = img.box.max.y() - c.y();
    return static_cast<unsigned char>(
        pgm[at + dims.size() + static_cast<size_t>(row * img.width + col)]);
  };
  EXPECT_EQ(pixel(wall), 0);
  EXPECT_EQ(pixel(free), 254);
  EXPECT_EQ(pixel(img.box.min), 205);
  const std::string yaml = Slurp(dir + "/m.yaml");
  EXPECT_NE(yaml.find("image: m.pgm"), std::string::npos);
  EXPECT_NE(yaml.find("mode: trinary"), std::string::npos);
  EXPECT_NE(yaml.find("resolution: 0.05"), std::string::npos);
  EXPECT_NE(yaml.find("free_thresh: 0.196"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir + "/m.pgm.tmp"));
}

TEST(MapIo, PngHasSignature) {
  const OccupancyGrid g = Wall();
  const std::string path = ::testing::TempDir() + "/m.png";
  WriteMapPng(RasterizeTrinary(g), {Pose2{0, 0, 0}, Pose2{0.5, 0.1, 0}}, path);
  const std::string png = Slurp(path);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

// The RGB pixels a PNG decodes to (libpng's simplified reader).
std::vector<std::uint8_t> DecodePngRgb(const std::string& bytes, int* w, int* h) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()));
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> rgb(PNG_IMAGE_SIZE(image));
  EXPECT_TRUE(png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr));
  *w = static_cast<int>(image.width);
  *h = static_cast<int>(image.height);
  return rgb;
}

// A canvas of a few colours is written with a palette, one of many colours as RGB; both decode
// to the canvas's pixels.
TEST(MapIo, PngDecodesToTheCanvasPixels) {
  for (int colours : {5, 256, 257, 4000}) {
    Canvas c(37, 23, 0.0, 0.0, 1.0);
    std::vector<std::uint8_t> expected(37 * 23 * 3, 255);
    for (int k = 0; k < 37 * 23; ++k) {
      const int v = (k * 7919) % colours;  // colour number v
      const Rgb rgb{static_cast<std::uint8_t>(v % 16 * 16),
                    static_cast<std::uint8_t>(v / 16 % 16 * 16),
                    static_cast<std::uint8_t>(v / 256 * 16)};
      c.SetPixel(k % 37, k / 37, rgb);
      expected[3 * static_cast<size_t>(k)] = rgb.r;
      expected[3 * static_cast<size_t>(k) + 1] = rgb.g;
      expected[3 * static_cast<size_t>(k) + 2] = rgb.b;
    }
    const std::string png = c.EncodePng();
    int w = 0, h = 0;
    EXPECT_EQ(DecodePngRgb(png, &w, &h), expected) << colours;
    EXPECT_EQ(w, 37);
    EXPECT_EQ(h, 23);
    const std::uint8_t colour_type = static_cast<std::uint8_t>(png[25]);  // IHDR's colour type
    EXPECT_EQ(colour_type, colours <= 256 ? PNG_COLOR_TYPE_PALETTE : PNG_COLOR_TYPE_RGB) << colours;
  }
}

TEST(MapIo, OctomapRoundTrip) {
  const OccupancyGrid g = Wall();
  const std::string path = ::testing::TempDir() + "/m.bt";
  WriteOctomap(g, 1.0, path);
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(path));
  EXPECT_DOUBLE_EQ(tree.getResolution(), 0.05);
  const Eigen::Vector2d w = g.CellCenter(g.WorldToCell({2.02, 0.0}));
  for (double z : {0.025, 0.5, 0.975}) {
    const octomap::OcTreeNode* n = tree.search(w.x(), w.y(), z);
    ASSERT_NE(n, nullptr) << z;
    EXPECT_TRUE(tree.isNodeOccupied(n)) << z;
  }
  const Eigen::Vector2d f = g.CellCenter(g.WorldToCell({1.0, 0.0}));
  const octomap::OcTreeNode* n = tree.search(f.x(), f.y(), 0.025);
  ASSERT_NE(n, nullptr);
  EXPECT_FALSE(tree.isNodeOccupied(n));
  EXPECT_EQ(tree.search(f.x(), f.y(), 0.5), nullptr);  // above the free floor: unknown
}

// The reference the exporter's top-down build must equal: every voxel inserted one by one, then
// octomap's own pruning, encoded the same way.
std::string OctomapByVoxels(const OccupancyGrid& g, double height_m) {
  const double res = g.resolution();
  octomap::OcTree tree(res);
  const int layers = std::max(2, static_cast<int>(std::lround(height_m / res)));
  const CellBox box = g.KnownBounds();
  for (int j = box.min.y(); j <= box.max.y(); ++j)
    for (int i = box.min.x(); i <= box.max.x(); ++i) {
      const GridCell& c = g.At(i, j);
      if (!c.known()) continue;
      for (int k = 0; k < (c.occupied() ? layers : 2); ++k)
        tree.updateNode(octomap::point3d(static_cast<float>((i + 0.5) * res),
                                         static_cast<float>((j + 0.5) * res),
                                         static_cast<float>((k + 0.5) * res)),
                        c.occupied(), true);
    }
  tree.updateInnerOccupancy();
  tree.prune();
  std::ostringstream bytes;
  tree.writeBinaryConst(bytes);
  return bytes.str();
}

TEST(MapIo, OctomapEqualsVoxelByVoxelInsertionAndPruning) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  GridParams p;
  OccupancyGrid g(p);
  const std::string path = ::testing::TempDir() + "/v.bt";
  WriteOctomap(g, 1.0, path);  // empty grid
  EXPECT_EQ(Slurp(path), OctomapByVoxels(g, 1.0));
  // Scans from origins on both sides of the key centre, ending on walls, thick blocks (which
  // prune) and random clutter; some beams end without a hit.
  for (int s = 0; s < 12; ++s) {
    const Eigen::Vector2d o(3.0 * u(rng) - 1.0, 3.0 * u(rng) + 0.5);
    std::vector<Eigen::Vector2d> ends;
    std::vector<bool> hit;
    for (int b = 0; b < 90; ++b) {
      const double a = 2.0 * M_PI * b / 90.0, r = 2.5 + 1.5 * u(rng);
      ends.emplace_back(o.x() + r * std::cos(a), o.y() + r * std::sin(a));
      hit.push_back(b % 7 != 0);
    }
    g.IntegrateScan(o, ends, hit);
  }
  for (int k = 0; k < 8; ++k) {  // 4x4-cell occupied blocks
    const Eigen::Vector2d c(4.0 * u(rng), 4.0 * u(rng));
    std::vector<Eigen::Vector2d> ends;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) ends.push_back(c + Eigen::Vector2d(0.05 * a, 0.05 * b));
    for (int n = 0; n < 3; ++n) g.IntegrateScan(c, ends, std::vector<bool>(ends.size(), true));
  }
  for (double height : {1.0, 0.35, 0.02, 3.2}) {
    WriteOctomap(g, height, path);
    EXPECT_EQ(Slurp(path), OctomapByVoxels(g, height)) << height;
  }
}

}  // namespace
}  // namespace rbpf::mapper
