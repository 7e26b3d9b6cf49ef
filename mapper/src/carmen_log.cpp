// CARMEN log reader. Message layouts: CARMEN's logger headers and
// carmen_string_to_robot_laser_message_orig; beam geometry of FLASER lines:
// carmen_laser_guess_fov / carmen_laser_guess_angle_increment (docs/formats.md §1.1).
#include "mapper/carmen_log.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "mapper/error.h"
#include "mapper/text.h"

namespace rbpf::mapper {
namespace {

std::vector<std::string_view> Tokenize(std::string_view s) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    const size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t' && s[i] != '\r') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

double Number(std::string_view tok, const char* field) {
  double v = 0.0;
  const auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc() || p != tok.data() + tok.size())
    throw std::invalid_argument(std::string(field) + " is not a number: '" + std::string(tok) +
                                "'");
  if (!std::isfinite(v))
    throw std::invalid_argument(std::string(field) + " is not finite: '" + std::string(tok) + "'");
  return v;
}

size_t Count(std::string_view tok, const char* field) {
  long long v = 0;
  const auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc() || p != tok.data() + tok.size() || v < 0 || v > 100000)
    throw std::invalid_argument(std::string(field) + " is not a count: '" + std::string(tok) + "'");
  return static_cast<size_t>(v);
}

void ExpectTokens(size_t have, size_t want, const char* what) {
  if (have != want)
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(want) +
                                " tokens, found " + std::to_string(have));
}

std::vector<float> Ranges(const std::vector<std::string_view>& t, size_t first, size_t n) {
  std::vector<float> r(n);
  for (size_t i = 0; i < n; ++i) {
    double v = 0.0;
    const std::string_view tok = t[first + i];
    const auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (ec != std::errc() || p != tok.data() + tok.size())
      throw std::invalid_argument("range " + std::to_string(i) + " is not a number: '" +
                                  std::string(tok) + "'");
    if (!std::isfinite(v) || v < 0.0 || v > kMaxPlausibleRange)
      throw std::invalid_argument("range " + std::to_string(i) + " is " + std::string(tok) +
                                  " (must be finite and in [0, 1e5] m)");
    r[i] = static_cast<float>(v);
  }
  return r;
}

Pose2 PoseAt(const std::vector<std::string_view>& t, size_t i, const char* what) {
  const Pose2 p{Number(t[i], what), Number(t[i + 1], what), NormalizeAngle(Number(t[i + 2], what))};
  if (std::abs(p.x) > kMaxPlausibleCoordinate || std::abs(p.y) > kMaxPlausibleCoordinate)
    throw std::invalid_argument(std::string(what) + " (" + std::string(t[i]) + ", " +
                                std::string(t[i + 1]) + ") is farther than 1e6 m from the origin");
  return p;
}

// A number in [lo, hi], or invalid_argument naming the field and the interval.
double Bounded(std::string_view tok, const char* field, double lo, double hi) {
  const double v = Number(tok, field);
  if (v < lo || v > hi)
    throw std::invalid_argument(std::string(field) + " is " + std::string(tok) + ", outside [" +
                                JsonNumber(lo) + ", " + JsonNumber(hi) + "]");
  return v;
}

}  // namespace

std::vector<float> DefaultBeamAngles(size_t n, BeamAngles convention) {
  double step = 0.0;
  if (n == 180 || n == 181) {
    step = M_PI / 180.0;
  } else if (n == 360 || n == 361) {
    step = M_PI / 360.0;
  } else if (n == 400 || n == 401) {
    step = M_PI / 720.0;
  } else {
    step = n > 1 ? M_PI / static_cast<double>(n - 1) : 0.0;
  }
  std::vector<float> a(n);
  for (size_t i = 0; i < n; ++i) {
    double angle = 0.0;
    if (convention == BeamAngles::kCarmen) {
      angle = -M_PI / 2.0 + static_cast<double>(i) * step;
    } else if (n % 2 == 1) {
      angle = (static_cast<double>(i) - static_cast<double>(n - 1) / 2.0) * step;
    } else {
      const double k = static_cast<double>(i) - static_cast<double>(n / 2);  // -n/2 .. n/2-1
      angle = (k < 0 ? k : k + 1.0) * step;
    }
    a[i] = static_cast<float>(angle);
  }
  return a;
}

CarmenReader::CarmenReader(const std::string& path, const CarmenReaderOptions& options)
    : path_(path), options_(options), in_(path), jumps_(options.max_odometry_step_m) {
  if (!in_) throw InputError(path + ": cannot open log file");
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a directory, not a log");
  if (!ec && size > 0) file_size_ = static_cast<double>(size);
}

double CarmenReader::Fraction() {
  const auto pos = in_.tellg();
  return pos < 0 ? 1.0 : static_cast<double>(pos) / file_size_;
}

std::optional<LaserScan> CarmenReader::ParseLine(const std::string& line) {
  const std::vector<std::string_view> t = Tokenize(line);
  if (t.empty() || t[0].front() == '#') return std::nullopt;
  const std::string_view name = t[0];
  if (name == "PARAM") {
    // The same bounds as the config's laserOffset and maxRange.
    if (t.size() >= 3 && t[1] == "robot_frontlaser_offset")
      param_laser_offset_m_ = Bounded(t[2], "robot_frontlaser_offset", -10.0, 10.0);
    if (t.size() >= 3 && t[1] == "robot_front_laser_max")
      param_laser_max_m_ = Bounded(t[2], "robot_front_laser_max", 0.0, kMaxPlausibleRange);
    return std::nullopt;
  }
  if (name == "ODOM") {
    ExpectTokens(t.size(), 10, "ODOM");
    for (size_t i = 1; i <= 7; ++i) Number(t[i], "ODOM field");
    ++odom_read_;
    return std::nullopt;
  }
  LaserScan scan;
  if (name == "FLASER") {
    if (t.size() < 2) throw std::invalid_argument("FLASER: missing beam count");
    const size_t n = Count(t[1], "FLASER beam count");
    ExpectTokens(t.size(), n + 11, "FLASER (beam count + 11)");
    scan.ranges_m = Ranges(t, 2, n);
    scan.odom = PoseAt(t, n + 5, "FLASER odometry pose");
    PoseAt(t, n + 2, "FLASER laser pose");
    scan.angles_rad = DefaultBeamAngles(n, options_.beam_angles);
    scan.robot_T_laser = {options_.laser_offset_m.value_or(param_laser_offset_m_), 0.0, 0.0};
    scan.max_range_m = param_laser_max_m_;
    scan.timestamp_text = std::string(t[n + 8]);
  } else if (name == "ROBOTLASER1") {
    if (t.size() < 10) throw std::invalid_argument("ROBOTLASER1: too few tokens");
    const double start = Bounded(t[2], "ROBOTLASER1 start_angle", -2.0 * M_PI, 2.0 * M_PI);
    Number(t[3], "ROBOTLASER1 field_of_view");
    const double res = Bounded(t[4], "ROBOTLASER1 angular_resolution", -M_PI, M_PI);
    scan.max_range_m =
        std::max(0.0, Bounded(t[5], "ROBOTLASER1 maximum_range", -1e9, kMaxPlausibleRange));
    const size_t n = Count(t[8], "ROBOTLASER1 beam count");
    if (t.size() < n + 10) throw std::invalid_argument("ROBOTLASER1: fewer ranges than its count");
    const size_t m = Count(t[9 + n], "ROBOTLASER1 remission count");
    ExpectTokens(t.size(), n + m + 24, "ROBOTLASER1 (beams + remissions + 24)");
    scan.ranges_m = Ranges(t, 9, n);
    const size_t p = 10 + n + m;
    const Pose2 laser = PoseAt(t, p, "ROBOTLASER1 laser pose");
    scan.odom = PoseAt(t, p + 3, "ROBOTLASER1 robot pose");
    scan.robot_T_laser = Between(scan.odom, laser);
    scan.angles_rad.resize(n);
    for (size_t i = 0; i < n; ++i)
      scan.angles_rad[i] = static_cast<float>(start + static_cast<double>(i) * res);
    scan.timestamp_text = std::string(t[p + 11]);
  } else {
    return std::nullopt;  // other messages (RLASER, TRUEPOS, SYNC, RAWLASER...) are not used
  }
  scan.timestamp_s = Number(scan.timestamp_text, "ipc_timestamp");
  jumps_.Check(&scan);
  return scan;
}

std::optional<LaserScan> CarmenReader::Next() {
  std::string line;
  while (ReadBoundedLine(in_, &line, path_, line_no_ + 1)) {
    ++line_no_;
    try {
      std::optional<LaserScan> scan = ParseLine(line);
      if (scan) {
        scan->line = line_no_;
        ++scans_read_;
        return scan;
      }
    } catch (const std::invalid_argument& e) {
      const std::string where = path_ + ":" + std::to_string(line_no_) + ": " + e.what();
      if (options_.strict) throw InputError(where);
      if (malformed_++ == 0) first_malformed_ = where;
    }
  }
  if (in_.bad()) throw InputError(path_ + ": read error after line " + std::to_string(line_no_));
  return std::nullopt;
}

}  // namespace rbpf::mapper
