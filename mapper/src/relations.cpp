// SLAM accuracy metric on relative poses: Kümmerle, Steder, Dornhege, Ruhnke, Grisetti,
// Stachniss, Kleiner, "On measuring the accuracy of SLAM algorithms", Autonomous Robots 27(4),
// 2009, eq. (1)-(2).
#include "mapper/relations.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mapper/carmen_log.h"
#include "mapper/error.h"
#include "mapper/text.h"

namespace rbpf::mapper {
namespace {

// Parses the whitespace-separated numbers of a line; false if any token is not a finite number.
bool Numbers(const std::string& line, std::vector<double>* out) {
  out->clear();
  std::istringstream ss(line);
  std::string tok;
  while (ss >> tok) {
    double v = 0.0;
    const auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (ec != std::errc() || p != tok.data() + tok.size() || !std::isfinite(v)) return false;
    out->push_back(v);
  }
  return true;
}

// Calls f(numbers, line number) for every data line; `what` names the file's kind in messages.
// A folder, an unreadable file, a line longer than kMaxLineBytes and a file without data lines
// are InputErrors.
template <class F>
void ForEachDataLine(const std::string& path, const char* what, F&& f) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a folder, not a file");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  std::string line;
  std::size_t no = 0, data = 0;
  std::vector<double> v;
  while (ReadBoundedLine(in, &line, path, no + 1)) {
    ++no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    if (!Numbers(line, &v))
      throw InputError(path + ":" + std::to_string(no) + ": not a number (or not finite)");
    f(v, no);
    ++data;
  }
  if (in.bad()) throw InputError(path + ": read error after line " + std::to_string(no));
  if (data == 0) throw InputError(path + ": no " + what + " in the file");
}

// A pose of a trajectory or relation file, or InputError naming the line when it is not
// plausible (the bounds of the log reader).
Pose2 PlausiblePose(double x, double y, double theta, const std::string& path, std::size_t no) {
  if (std::abs(x) > kMaxPlausibleCoordinate || std::abs(y) > kMaxPlausibleCoordinate ||
      std::abs(theta) > 1e6)
    throw InputError(path + ":" + std::to_string(no) +
                     ": pose is farther than 1e6 m from the origin (or its angle beyond 1e6 rad)");
  return {x, y, NormalizeAngle(theta)};
}

ErrorStats Stats(const std::vector<double>& e) {
  ErrorStats s;
  if (e.empty()) return s;
  for (double x : e) {
    s.mean += x;
    s.max = std::max(s.max, x);
  }
  s.mean /= static_cast<double>(e.size());
  for (double x : e) s.stddev += (x - s.mean) * (x - s.mean);
  s.stddev = std::sqrt(s.stddev / static_cast<double>(e.size()));
  return s;
}

}  // namespace

std::vector<Relation> ReadRelations(const std::string& path) {
  std::vector<Relation> out;
  ForEachDataLine(path, "relations", [&](const std::vector<double>& v, std::size_t no) {
    if (v.size() != 8)
      throw InputError(path + ":" + std::to_string(no) + ": expected 8 numbers (t1 t2 x y z roll " +
                       "pitch yaw), found " + std::to_string(v.size()));
    out.push_back({v[0], v[1], PlausiblePose(v[2], v[3], v[7], path, no)});
  });
  return out;
}

std::vector<TimedPose> ReadTrajectory(const std::string& path) {
  std::vector<TimedPose> out;
  ForEachDataLine(path, "poses", [&](const std::vector<double>& v, std::size_t no) {
    if (v.size() != 4)
      throw InputError(path + ":" + std::to_string(no) +
                       ": expected 4 numbers (timestamp x y theta), found " +
                       std::to_string(v.size()));
    out.push_back({v[0], PlausiblePose(v[1], v[2], v[3], path, no)});
  });
  return out;
}

TrajectoryIndex::TrajectoryIndex(const std::vector<TimedPose>& poses) : order_(poses.size()) {
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = i;
  std::stable_sort(order_.begin(), order_.end(),
                   [&](std::size_t a, std::size_t b) { return poses[a].t < poses[b].t; });
  sorted_.reserve(poses.size());
  for (const std::size_t i : order_) sorted_.push_back(poses[i]);
}

long TrajectoryIndex::Position(double t, double tolerance_s) const {
  auto it = std::lower_bound(sorted_.begin(), sorted_.end(), t - tolerance_s,
                             [](const TimedPose& a, double x) { return a.t < x; });
  if (it != sorted_.end() && std::abs(it->t - t) <= tolerance_s) return it - sorted_.begin();
  return -1;
}

const TimedPose* TrajectoryIndex::Find(double t, double tolerance_s) const {
  const long k = Position(t, tolerance_s);
  return k < 0 ? nullptr : &sorted_[static_cast<std::size_t>(k)];
}

long TrajectoryIndex::IndexOf(double t, double tolerance_s) const {
  const long k = Position(t, tolerance_s);
  return k < 0 ? -1 : static_cast<long>(order_[static_cast<std::size_t>(k)]);
}

RelationReport EvaluateRelations(const std::vector<Relation>& relations,
                                 const std::vector<TimedPose>& trajectory, double tolerance_s) {
  const TrajectoryIndex index(trajectory);
  auto find = [&](double t) { return index.Find(t, tolerance_s); };
  RelationReport r;
  r.relations = relations.size();
  std::vector<double> et, er;
  for (const Relation& rel : relations) {
    const TimedPose* a = find(rel.t1);
    const TimedPose* b = find(rel.t2);
    if (!a || !b) continue;
    const Pose2 e = rel.delta.inverse() * Between(a->pose, b->pose);
    et.push_back(std::hypot(e.x, e.y));
    er.push_back(std::abs(e.theta) * 180.0 / M_PI);
  }
  r.used = et.size();
  r.missing = r.relations - r.used;
  r.translation_m = Stats(et);
  r.rotation_deg = Stats(er);
  return r;
}

}  // namespace rbpf::mapper
