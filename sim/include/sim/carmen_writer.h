#pragma once

#include <string>

#include "sim/simulator.h"

namespace rbpf::sim {

// Writes simulator output as a CARMEN log (docs/formats.md §2.3): a header, PARAM lines for the
// laser offset and maximum range, ODOM lines, and per scan a FLASER line (when the beams follow
// CARMEN's FLASER convention for their count, e.g. 181 beams over 180 deg) or a ROBOTLASER1 line
// carrying the beam geometry, each followed by TRUEPOS with the true pose. Every number is
// printed with a fixed format, so equal input gives byte-identical text.
class CarmenLogWriter {
 public:
  // `header`: comment lines to add (world, seed, ...), without '#'.
  CarmenLogWriter(const LaserOptions& laser, const std::vector<std::string>& header);

  void Odometry(const OdometrySample& odom);
  void Scan(const SimScan& scan);

  const std::string& text() const { return text_; }
  // truth.txt: "timestamp x y theta" per scan, timestamps as in the log.
  const std::string& truth_text() const { return truth_; }
  // The beam angles a reader of the log gets (FLASER's convention, or ROBOTLASER1's start and
  // resolution as printed): what another recording of the same run (a ROS bag) must carry to
  // be read as the same scans.
  const std::vector<float>& logged_angles() const { return logged_angles_; }

 private:
  LaserOptions laser_;
  bool flaser_;
  std::vector<float> logged_angles_;
  std::string text_, truth_;
};

}  // namespace rbpf::sim
