#include "mapper/laser_scan.h"

#include <cmath>

namespace rbpf::mapper {

const BeamDirections& DirectionsOf(const LaserScan& scan) {
  thread_local BeamDirections last;
  if (last.angles_rad != scan.angles_rad) {
    last.angles_rad = scan.angles_rad;
    last.cos.resize(scan.angles_rad.size());
    last.sin.resize(scan.angles_rad.size());
    for (size_t i = 0; i < scan.angles_rad.size(); ++i) {
      const double a = scan.angles_rad[i];
      last.cos[i] = std::cos(a);
      last.sin[i] = std::sin(a);
    }
  }
  return last;
}

}  // namespace rbpf::mapper
