// The cells a ray crosses in a grid, in order: Amanatides & Woo, "A fast voxel traversal
// algorithm for ray tracing", Eurographics 1987. The one ray traversal of the project: the
// planner's simulated scans (OccupancyGrid::WalkRay), its straight-segment check and the
// simulator's laser use it. (Beams integrated into a map follow the 8-connected Bresenham line
// of OccupancyGrid::TraceLine instead, as GMapping's do.)
#pragma once

#include <cmath>
#include <limits>

namespace rbpf::mapper {

// A ray from (ox, oy) along (dx, dy), both in cell units: cell (i, j) covers [i, i+1) x [j, j+1).
// The ray parameter t measures the distance along it in units of |(dx, dy)|.
class GridRay {
 public:
  GridRay(double ox, double oy, double dx, double dy)
      : i_(static_cast<int>(std::floor(ox))),
        j_(static_cast<int>(std::floor(oy))),
        si_(dx > 0 ? 1 : -1),
        sj_(dy > 0 ? 1 : -1),
        dtx_(dx != 0.0 ? std::abs(1.0 / dx) : kInf),
        dty_(dy != 0.0 ? std::abs(1.0 / dy) : kInf),
        tx_(dx > 0   ? (i_ + 1 - ox) * dtx_
            : dx < 0 ? (ox - i_) * dtx_
                     : kInf),
        ty_(dy > 0   ? (j_ + 1 - oy) * dty_
            : dy < 0 ? (oy - j_) * dty_
                     : kInf) {}

  // The cell the ray is in.
  int i() const { return i_; }
  int j() const { return j_; }
  int step_i() const { return si_; }
  int step_j() const { return sj_; }
  // The parameter at which the ray leaves the cell (and enters the next); infinite for a ray of
  // zero direction.
  double exit_t() const { return tx_ < ty_ ? tx_ : ty_; }
  // Whether it leaves through a corner exactly (both neighbours beside the corner are touched).
  bool at_corner() const { return tx_ == ty_; }
  // Into the next cell: across the vertical edge if the ray reaches it first, else (also at a
  // corner) across the horizontal one.
  void Step() {
    if (tx_ < ty_) {
      i_ += si_;
      tx_ += dtx_;
    } else {
      j_ += sj_;
      ty_ += dty_;
    }
  }
  // Through the corner (at_corner()) into the diagonal cell.
  void StepDiagonal() {
    i_ += si_;
    j_ += sj_;
    tx_ += dtx_;
    ty_ += dty_;
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  int i_, j_;
  int si_, sj_;
  double dtx_, dty_;  // t across one cell along x, along y
  double tx_, ty_;    // t of the next vertical, horizontal edge
};

}  // namespace rbpf::mapper
