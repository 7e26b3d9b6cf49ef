#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "mapper/pose2.h"

namespace rbpf::mapper {

// A reference relation of Kümmerle et al. 2009: the pose of the robot at t2 in its frame at t1.
struct Relation {
  double t1 = 0.0, t2 = 0.0;
  Pose2 delta;
};

struct TimedPose {
  double t = 0.0;
  Pose2 pose;
};

// Reads "t1 t2 x y z roll pitch yaw" lines ('#' comments allowed). Throws InputError naming
// the file and line of a malformed line, or when the file cannot be read.
std::vector<Relation> ReadRelations(const std::string& path);

// Reads "timestamp x y theta" lines ('#' comments allowed). Throws InputError likewise.
std::vector<TimedPose> ReadTrajectory(const std::string& path);

// Poses looked up by timestamp: the pose within `tolerance_s` of t, or null; IndexOf gives its
// index in the vector the index was made from (-1 if none).
class TrajectoryIndex {
 public:
  explicit TrajectoryIndex(const std::vector<TimedPose>& poses);
  const TimedPose* Find(double t, double tolerance_s = 1e-6) const;
  long IndexOf(double t, double tolerance_s = 1e-6) const;

 private:
  long Position(double t, double tolerance_s) const;  // in sorted_, or -1
  std::vector<TimedPose> sorted_;
  std::vector<std::size_t> order_;  // order_[k]: the input index of sorted_[k]
};

struct ErrorStats {
  double mean = 0.0, stddev = 0.0, max = 0.0;
};

struct RelationReport {
  std::size_t relations = 0;  // in the file
  std::size_t used = 0;       // both timestamps found in the trajectory
  std::size_t missing = 0;    // relations - used
  ErrorStats translation_m;
  ErrorStats rotation_deg;
};

// The metric of Kümmerle et al., "On measuring the accuracy of SLAM algorithms", Autonomous
// Robots 27(4), 2009, eq. (1)-(2): for each relation, e = δ*⁻¹ ⊕ (x(t1)⁻¹ ⊕ x(t2)); reports
// |e_xy| (m) and |e_θ| (deg). A timestamp matches a trajectory pose within `tolerance_s`.
RelationReport EvaluateRelations(const std::vector<Relation>& relations,
                                 const std::vector<TimedPose>& trajectory,
                                 double tolerance_s = 1e-6);

}  // namespace rbpf::mapper
