// Fuzz target: the study file parser, which also loads every world x strategy it names the way
// rbpf-explore will (worldsDir defaults to the project's worlds/ here).
#include <sys/stat.h>

#include "fuzz_util.h"
#include "mapper/error.h"
#include "study/study.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text = rbpf::fuzz::Text(data, size);
  // The study sits in WORK/studies/, so its default worldsDir (../worlds) and "worlds/" beside
  // it are the project's worlds.
  static const bool linked = [] {
    const std::string work = rbpf::fuzz::WorkDir();
    mkdir((work + "/studies").c_str(), 0700);
    return symlink(RBPF_SOURCE_DIR "/worlds", (work + "/worlds").c_str()) == 0 &&
           symlink(RBPF_SOURCE_DIR "/worlds", (work + "/studies/worlds").c_str()) == 0;
  }();
  (void)linked;
  const std::string path = rbpf::fuzz::WriteInput("studies/study.yaml", text);
  try {
    rbpf::study::LoadStudy(path);
  } catch (const rbpf::mapper::InputError&) {
  }
  return 0;
}
