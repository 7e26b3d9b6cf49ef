// Fuzz target: the layered YAML configuration with --set overrides, through the mapper's and
// the exploration loop's loaders (types, ranges, unknown, empty and duplicate keys). The input
// is a YAML file, a line "--set--", then one KEY=VALUE override a line.
#include <sstream>

#include "exploration/options.h"
#include "fuzz_util.h"
#include "mapper/error.h"
#include "mapper/options.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [yaml, set_text] = rbpf::fuzz::Split(rbpf::fuzz::Text(data, size), "\n--set--\n");
  const std::string path = rbpf::fuzz::WriteInput("config.yaml", yaml);
  std::vector<std::string> sets;
  std::istringstream lines(set_text);
  for (std::string line; std::getline(lines, line);) sets.push_back(line);
  try {
    rbpf::mapper::LoadMapperOptions(path, sets).Validate();
  } catch (const rbpf::mapper::InputError&) {
  }
  try {
    rbpf::exploration::LoadExplorerOptions(path, sets);
  } catch (const rbpf::mapper::InputError&) {
  }
  return 0;
}
