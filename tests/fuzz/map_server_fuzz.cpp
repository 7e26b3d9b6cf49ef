// Fuzz target: the map_server loader, YAML and image (PGM P2/P5 or PNG). The input is the YAML,
// a line "--image--", then the image's bytes.
#include "fuzz_util.h"
#include "mapper/error.h"
#include "sim/truth_map.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [yaml, image] = rbpf::fuzz::Split(rbpf::fuzz::Text(data, size), "\n--image--\n");
  rbpf::fuzz::WriteInput("map.img", image);
  const std::string path = rbpf::fuzz::WriteInput("map.yaml", yaml);
  try {
    const rbpf::sim::TruthMap map = rbpf::sim::LoadMapServer(path);
    if (map.cells.size() != static_cast<std::size_t>(map.width) * map.height) __builtin_trap();
  } catch (const rbpf::mapper::InputError&) {
  }
  return 0;
}
