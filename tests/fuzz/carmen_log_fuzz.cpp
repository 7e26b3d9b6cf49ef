// Fuzz target: the CARMEN log reader (FLASER, ROBOTLASER1, ODOM, PARAM lines, odometry jumps,
// line bounds) on whole logs, streamed as rbpf-slam reads them.
#include "fuzz_util.h"
#include "mapper/carmen_log.h"
#include "mapper/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = rbpf::fuzz::WriteInput("log.clf", rbpf::fuzz::Text(data, size));
  try {
    rbpf::mapper::CarmenReader reader(path, {});
    while (auto scan = reader.Next()) {
      if (scan->ranges_m.size() != scan->angles_rad.size()) __builtin_trap();
    }
  } catch (const rbpf::mapper::InputError&) {
  }
  return 0;
}
