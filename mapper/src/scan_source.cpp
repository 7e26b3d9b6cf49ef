#include "mapper/scan_source.h"

#include <cstdio>
#include <stdexcept>

namespace rbpf::mapper {

void OdometryJumps::Check(LaserScan* scan) {
  const Pose2 raw = scan->odom;
  const double step = previous_raw_ ? Between(*previous_raw_, raw).translation().norm() : 0.0;
  const bool jump = step > max_step_m_;
  if (jump) {
    rebase_ = rebase_ * *previous_raw_ * raw.inverse();
    rebased_ = true;
  }
  previous_raw_ = raw;
  if (jump) {
    char b[160];
    std::snprintf(b, sizeof b,
                  "odometry jumps %.6g m from the previous scan (maxOdometryStep %.6g m)", step,
                  max_step_m_);
    throw std::invalid_argument(b);
  }
  if (rebased_) scan->odom = rebase_ * raw;
}

}  // namespace rbpf::mapper
