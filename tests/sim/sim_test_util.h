#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sim/map_builder.h"
#include "sim/world.h"

namespace rbpf::sim::testing {

// A fresh directory for one test's files.
inline std::string TempDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "rbpf_sim_tests" /
      (std::string(info->test_suite_name()) + "." + info->name() + "." + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A square room: free inside [1, 1 + side]^2, walls of `wall` m around, unknown outside.
inline MapBuilder SquareRoom(double side, double wall = 0.2, double res = 0.05) {
  MapBuilder m(side + 2.0, side + 2.0, res);
  m.Rect(1.0 - wall, 1.0 - wall, 1.0 + side + wall, 1.0 + side + wall, MapBuilder::kOccupied);
  m.Rect(1.0, 1.0, 1.0 + side, 1.0 + side, MapBuilder::kFree);
  return m;
}

// Writes map + world files into `dir` and loads the world. `extra`: more world.yaml lines.
inline World MakeWorld(const std::string& dir, const MapBuilder& map, const std::string& extra) {
  map.WritePgm(dir, "map");
  WriteText(dir + "/world.yaml", "map: map.yaml\n" + extra);
  return LoadWorld(dir + "/world.yaml", {});
}

}  // namespace rbpf::sim::testing
