#pragma once

#include <cstddef>
#include <fstream>
#include <optional>
#include <string>

#include "mapper/laser_scan.h"
#include "mapper/options.h"
#include "mapper/scan_source.h"

namespace rbpf::mapper {

struct CarmenReaderOptions {
  BeamAngles beam_angles = BeamAngles::kCarmen;
  std::optional<double> laser_offset_m;  // overrides PARAM robot_frontlaser_offset for FLASER
  bool strict = false;                   // the first malformed line is an InputError
  // A laser line whose odometry moved more than this from the previous one is malformed, and the
  // odometry after it is re-based to continue from before the jump [m].
  double max_odometry_step_m = 5.0;
};

// Coordinates and ranges beyond these are malformed (no robot's odometry leaves a 1000 km box;
// no laser reads 100 km): they keep every cell index and map size far from overflow.
inline constexpr double kMaxPlausibleCoordinate = 1e6;
inline constexpr double kMaxPlausibleRange = 1e5;

// Streaming reader of CARMEN logs (docs/formats.md §1.1): FLASER and ROBOTLASER1 scans, ODOM lines
// (validated and counted), PARAM robot_frontlaser_offset and robot_front_laser_max; comments, blank
// lines and other messages are skipped. Lines are delivered in file order (real logs are not in
// time order). A malformed line (wrong token count, count that disagrees with the tokens,
// non-numbers, NaN/inf/negative or implausible values, an odometry jump) is skipped and counted;
// in strict mode it throws InputError. A line longer than kMaxLineBytes is an InputError.
class CarmenReader : public ScanSource {
 public:
  // Throws InputError when the file cannot be opened.
  CarmenReader(const std::string& path, const CarmenReaderOptions& options);

  // The next scan in file order; nullopt at end of file.
  std::optional<LaserScan> Next() override;

  std::size_t scans_read() const override { return scans_read_; }
  // Fraction of the file consumed so far, for progress display.
  double Fraction() override;
  std::size_t odom_read() const { return odom_read_; }
  std::size_t malformed() const override { return malformed_; }
  // "file:line: reason" of the first malformed line, empty if none.
  const std::string& first_malformed() const override { return first_malformed_; }

  // Parses one line (no trailing newline). Returns a scan for laser lines; nullopt for other
  // lines. Throws std::invalid_argument with the reason for a malformed line. Exposed for tests.
  std::optional<LaserScan> ParseLine(const std::string& line);

 private:
  std::string path_;
  CarmenReaderOptions options_;
  std::ifstream in_;
  std::size_t line_no_ = 0;
  double file_size_ = 1.0;
  double param_laser_offset_m_ = 0.0;
  double param_laser_max_m_ = 0.0;  // PARAM robot_front_laser_max, 0 if absent
  std::size_t scans_read_ = 0, odom_read_ = 0, malformed_ = 0;
  std::string first_malformed_;
  OdometryJumps jumps_;
};

// Beam angles for an n-beam scan without geometry (FLASER), per `convention` (docs/formats.md
// §1.1).
std::vector<float> DefaultBeamAngles(std::size_t n, BeamAngles convention);

}  // namespace rbpf::mapper
