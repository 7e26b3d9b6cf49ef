#include <gtest/gtest.h>

#include "mapper/error.h"
#include "mapper/map_io.h"
#include "sim/map_builder.h"
#include "sim/truth_map.h"
#include "sim_test_util.h"

namespace rbpf::sim {
namespace {

using mapper::InputError;
using testing::TempDir;
using testing::WriteText;

// A 4 x 1 PGM with grey values 0, 100, 205, 254 (row 0 = top).
std::string GreyStrip() {
  std::string s = "P5\n# a comment\n4 1\n255\n";
  for (int v : {0, 100, 205, 254}) s += static_cast<char>(v);
  return s;
}

TruthMap LoadWith(const std::string& dir, const std::string& yaml_body) {
  WriteText(dir + "/strip.pgm", GreyStrip());
  WriteText(dir + "/m.yaml",
            "image: strip.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\n" + yaml_body);
  return LoadMapServer(dir + "/m.yaml");
}

TEST(MapServer, TrinaryModeAsNav2) {
  const std::string dir = TempDir("t");
  const TruthMap m =
      LoadWith(dir, "mode: trinary\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  ASSERT_EQ(m.width, 4);
  ASSERT_EQ(m.height, 1);
  // p = (255 - x) / 255: 1.0, 0.61, 0.196, 0.004.
  EXPECT_EQ(m.At(0, 0), 100);
  EXPECT_EQ(m.At(1, 0), -1);
  EXPECT_EQ(m.At(2, 0), -1);  // p = 50/255 = 0.19608 > 0.196: unknown, as in nav2
  EXPECT_EQ(m.At(3, 0), 0);
  EXPECT_DOUBLE_EQ(m.resolution, 0.1);
  EXPECT_DOUBLE_EQ(m.origin.x, 1.0);
  EXPECT_DOUBLE_EQ(m.origin.y, 2.0);
}

TEST(MapServer, ScaleRawAndNegate) {
  const std::string dir = TempDir("s");
  const TruthMap scale = LoadWith(dir, "mode: scale\noccupied_thresh: 0.65\nfree_thresh: 0.25\n");
  EXPECT_EQ(scale.At(0, 0), 100);
  // x = 100: p = 155/255 = 0.6078 -> round(100 (0.6078 - 0.25) / 0.4) = 89.
  EXPECT_EQ(scale.At(1, 0), 89);
  EXPECT_EQ(scale.At(3, 0), 0);
  const TruthMap raw = LoadWith(dir, "mode: raw\n");
  EXPECT_EQ(raw.At(0, 0), 0);
  EXPECT_EQ(raw.At(1, 0), 100);
  EXPECT_EQ(raw.At(2, 0), -1);
  const TruthMap neg = LoadWith(dir, "negate: 1\n");
  EXPECT_EQ(neg.At(0, 0), 0);    // p = 0
  EXPECT_EQ(neg.At(3, 0), 100);  // p = 254/255
}

TEST(MapServer, RowZeroIsTheBottomOfTheImage) {
  const std::string dir = TempDir("rows");
  WriteText(dir + "/tall.pgm",
            std::string("P5 1 2 255\n") + static_cast<char>(0) + static_cast<char>(254));
  WriteText(dir + "/m.yaml", "image: tall.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  const TruthMap m = LoadMapServer(dir + "/m.yaml");
  EXPECT_EQ(m.At(0, 0), 0);    // image bottom row: free
  EXPECT_EQ(m.At(0, 1), 100);  // image top row: occupied
}

TEST(MapServer, PngAndAsciiPgmLoadLikeBinaryPgm) {
  const std::string dir = TempDir("png");
  MapBuilder b(1.0, 0.5, 0.05);
  b.Rect(0.0, 0.0, 0.5, 0.5, MapBuilder::kOccupied);
  b.Rect(0.5, 0.0, 0.8, 0.5, MapBuilder::kFree);
  b.WritePng(dir, "a");
  b.WritePgm(dir, "b");
  const TruthMap a = LoadMapServer(dir + "/a.yaml");
  const TruthMap p = LoadMapServer(dir + "/b.yaml");
  EXPECT_EQ(a.cells, p.cells);
  std::string ascii = "P2\n2 1\n255\n0 254\n";
  WriteText(dir + "/c.pgm", ascii);
  WriteText(dir + "/c.yaml", "image: c.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  const TruthMap c = LoadMapServer(dir + "/c.yaml");
  EXPECT_EQ(c.At(0, 0), 100);
  EXPECT_EQ(c.At(1, 0), 0);
}

void ExpectError(const std::string& yaml_path, const std::string& fragment) {
  try {
    LoadMapServer(yaml_path);
    FAIL() << "no error for " << yaml_path;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(MapServer, BadInputNamesFileAndKey) {
  const std::string dir = TempDir("bad");
  WriteText(dir + "/ok.pgm", GreyStrip());
  ExpectError(dir + "/none.yaml", "none.yaml: cannot open map YAML");
  WriteText(dir + "/a.yaml", "image: missing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  ExpectError(dir + "/a.yaml", "missing.pgm: cannot open map image");
  WriteText(dir + "/b.yaml", "image: ok.pgm\norigin: [0, 0, 0]\n");
  ExpectError(dir + "/b.yaml", "b.yaml: missing key 'resolution'");
  WriteText(dir + "/c.yaml", "image: ok.pgm\nresolution: -1\norigin: [0, 0, 0]\n");
  ExpectError(dir + "/c.yaml", "c.yaml:2: key 'resolution'");
  WriteText(dir + "/d.yaml", "image: ok.pgm\nresolution: 0.05\norigin: [0, 0]\n");
  ExpectError(dir + "/d.yaml", "key 'origin' must be [x, y, yaw]");
  WriteText(dir + "/e.yaml", "image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmode: fancy\n");
  ExpectError(dir + "/e.yaml", "e.yaml:4: key 'mode'");
  WriteText(dir + "/f.yaml", "image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\ncolour: 3\n");
  ExpectError(dir + "/f.yaml", "f.yaml:4: unknown key 'colour'");
  WriteText(dir + "/g.yaml",
            "image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nfree_thresh: 0.9\n");
  ExpectError(dir + "/g.yaml", "free_thresh < occupied_thresh");
  WriteText(dir + "/h.yaml", "image: [oops\n");
  ExpectError(dir + "/h.yaml", "h.yaml:");
  // Malformed images.
  WriteText(dir + "/p1.pgm", "P5\n4\n255\n");
  WriteText(dir + "/p1.yaml", "image: p1.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  ExpectError(dir + "/p1.yaml", "p1.pgm: malformed PGM header");
  WriteText(dir + "/p2.pgm", "P5\n4 4\n255\nab");
  WriteText(dir + "/p2.yaml", "image: p2.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  ExpectError(dir + "/p2.yaml", "p2.pgm: truncated PGM");
  WriteText(dir + "/p3.pgm", "P6\n1 1\n255\nabc");
  WriteText(dir + "/p3.yaml", "image: p3.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  ExpectError(dir + "/p3.yaml", "p3.pgm: malformed PGM header: magic 'P6'");
  WriteText(dir + "/p4.png", std::string("\x89PNG\r\n\x1a\n garbage", 17));
  WriteText(dir + "/p4.yaml", "image: p4.png\nresolution: 0.05\norigin: [0, 0, 0]\n");
  ExpectError(dir + "/p4.yaml", "p4.png: unreadable PNG");
  WriteText(dir + "/p5.bmp", "BM....");
  WriteText(dir + "/p5.yaml", "image: p5.bmp\nresolution: 0.05\norigin: [0, 0, 0]\n");
  ExpectError(dir + "/p5.yaml", "neither PGM");
}

TEST(MapServer, SharedFloorPlansLoadAsTheyAre) {
  const std::string root = std::string(RBPF_SHARED_DIR) + "/datasets/floorplans";
  if (!std::filesystem::exists(root)) GTEST_SKIP() << "shared datasets not present";
  for (const char* f :
       {"willow_garage_office/willow-full-0.05.yaml", "nav2_depot/depot.yaml",
        "stage_cave/cave_filled.yaml", "houseexpo_1451/house_expo_room_1451.yaml"}) {
    const TruthMap m = LoadMapServer(root + "/" + f);
    EXPECT_GT(m.width, 100) << f;
    long occ = 0, fr = 0;
    for (auto v : m.cells) occ += v == 100, fr += v == 0;
    EXPECT_GT(occ, 100) << f;
    EXPECT_GT(fr, 1000) << f;
  }
}

}  // namespace
}  // namespace rbpf::sim
