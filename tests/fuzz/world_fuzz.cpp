// Fuzz target: the world loader (world YAML over sim/config/world_default.yaml, its map, the
// start pose check). The map beside it is the tiny world's (map.yaml + map.png).
#include <filesystem>

#include "fuzz_util.h"
#include "mapper/error.h"
#include "sim/world.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool copied = [] {
    namespace fs = std::filesystem;
    for (const char* f : {"map.yaml", "map.png"})
      fs::copy_file(fs::path(RBPF_SOURCE_DIR) / "worlds/tiny" / f,
                    fs::path(rbpf::fuzz::WorkDir()) / f, fs::copy_options::overwrite_existing);
    return true;
  }();
  (void)copied;
  const std::string path = rbpf::fuzz::WriteInput("world.yaml", rbpf::fuzz::Text(data, size));
  try {
    rbpf::sim::LoadWorld(path, {});
  } catch (const rbpf::mapper::InputError&) {
  }
  return 0;
}
