#include "mapper/map_io.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>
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

}  // namespace
}  // namespace rbpf::mapper
