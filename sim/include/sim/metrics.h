#pragma once

#include <cstdint>
#include <vector>

#include "mapper/occupancy_grid.h"
#include "mapper/relations.h"
#include "sim/world.h"

namespace rbpf::sim {

// The free area the robot can physically reach: a 4-connected flood fill from the start over
// the cells whose centre the robot disc can occupy (the map inflated by the radius), then
// grown by the radius over free cells, i.e. every free cell the robot's disc can cover.
// The mask is over the world's cells (row 0 = bottom); 1 = reachable free.
struct ReachableArea {
  std::vector<std::uint8_t> mask;
  std::vector<std::uint8_t> centres;  // cells the robot centre can reach
  long cells = 0;
  double area_m2 = 0.0;
};
ReachableArea ComputeReachable(const World& world, const Pose2& start);

// A cell of an estimated map counts as known by mapper::kKnownThreshold.
// world_T_map: the estimated map's frame in the world; the exploration loop uses the
// least-squares rigid alignment of the best particle's path to the true one, the alignment of
// its ATE (AlignRigid), so that a map that drifted as a whole is scored where it fits best.
// A reachable cell counts as known when the estimate's cell under its centre is known or,
// failing that, one of that cell's 8 neighbours is (the two grids are not aligned: a free cell
// beside a wall falls onto the estimate's wall or unknown cell about half the time).
struct MapScore {
  double coverage = 0.0;  // known reachable cells / reachable cells
  double accuracy = 0.0;  // correct / known among evaluated cells (reachable free + their walls)
  long reachable = 0, known = 0;
  long walls = 0, walls_known = 0, walls_correct = 0;
  long free_known = 0, free_correct = 0;
};

// Coverage and accuracy of an estimated map against the world. Evaluated cells: the reachable
// free cells and the walls next to them (obstacle cells 8-adjacent to a reachable cell). A free
// cell is correct when the estimate at its centre is free (p < 0.5); a wall cell is correct when
// the estimate is occupied within one cell of its centre (walls are thin: a one-cell offset is
// quantization, not a mapping error).
MapScore ScoreMap(const World& world, const ReachableArea& reachable,
                  const mapper::OccupancyGrid& estimate, const Pose2& world_T_map);

// Coverage only (cheaper: no walls).
double Coverage(const World& world, const ReachableArea& reachable,
                const mapper::OccupancyGrid& estimate, const Pose2& world_T_map);

struct TrajectoryError {
  size_t poses = 0;
  double ate_rmse_m = 0.0;             // after the least-squares rigid alignment (Horn 1987)
  double ate_first_pose_rmse_m = 0.0;  // after aligning the first poses
  double ate_max_m = 0.0;              // max position error, least-squares alignment
  double rpe_trans_per_m = 0.0;        // mean |relative translation error| per metre travelled
  double rpe_rot_deg_per_m = 0.0;      // mean |relative rotation error| (deg) per metre
  double rpe_segment_m = 1.0;          // the segment length the RPE used
  Pose2 world_T_estimate;              // the least-squares alignment (AlignRigid)
};

// ATE (Sturm et al., IROS 2012) and RPE over poses paired by index. The RPE uses, from each
// pose, the segment to the first later pose at least `segment_m` further along the true path
// (Geiger et al., CVPR 2012, per-metre form).
TrajectoryError EvaluateTrajectory(const std::vector<Pose2>& truth,
                                   const std::vector<Pose2>& estimate, double segment_m = 1.0);

// Pairs two timestamped trajectories by timestamp (within `tolerance_s`); returns how many
// estimate poses had no truth.
size_t PairByTime(const std::vector<mapper::TimedPose>& truth,
                  const std::vector<mapper::TimedPose>& estimate, std::vector<Pose2>* truth_out,
                  std::vector<Pose2>* estimate_out, double tolerance_s = 1e-6);

// The least-squares rigid transform T minimizing sum |truth_i - T * estimate_i|^2 (positions).
Pose2 AlignRigid(const std::vector<Pose2>& truth, const std::vector<Pose2>& estimate);

// How well several runs of one log agree where there is no ground truth (real logs without
// relations): the runs' poses at the timestamps they all have, each run aligned rigidly onto a
// consensus (AlignRigid), the consensus being the per-timestamp median of the aligned positions
// (coordinate-wise, so that one broken run out of three or more does not move it); alignment and
// consensus alternate until the consensus moves less than 1e-9 m (generalized Procrustes
// analysis, Gower 1975, with a median for the mean). A run's figure is the RMSE of its aligned
// positions against the consensus.
struct Agreement {
  size_t poses = 0;            // timestamps every run has
  std::vector<double> rmse_m;  // per run, in input order
  double worst_rmse_m = 0.0;   // the largest of them
  size_t worst = 0;            // its index
};
Agreement SeedAgreement(const std::vector<std::vector<mapper::TimedPose>>& runs,
                        double tolerance_s = 1e-6);

}  // namespace rbpf::sim
