// Scan matcher of the RBPF: the score and likelihood of Grisetti, Stachniss, Burgard, IEEE T-RO
// 2007, Sec. IV (GMapping scanmatcher.cpp: score = Σ exp(-d²/σ), likelihood = Σ -d²/σ_l with a
// "null" value for beams that find no occupied cell within the kernel), evaluated on a likelihood
// field (Thrun, Burgard, Fox, Probabilistic Robotics 2005, Sec. 6.4) that the grid maintains.
#include "mapper/scan_matcher.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "tile.h"

namespace rbpf::mapper {

namespace {
constexpr float kNullLikelihood = static_cast<float>(ScanMatcher::kMinBeamLogLikelihood);
}

ScanMatcher::ScanMatcher(const MapperOptions& options)
    : options_(options),
      unknown_score_(static_cast<float>(options.unknown_score)),
      unknown_ll_(static_cast<float>((1.0 - options.unknown_score) * kNullLikelihood)) {
  const double r2 = options.delta_m * options.delta_m;
  for (int byte = 0; byte < 256; ++byte) {  // indexed by GridCell::field (known bit ignored)
    const int code = byte & 0x7f;
    if (code == GridCell::kFar && !(byte & GridCell::kKnownBit)) {
      score_lut_[static_cast<size_t>(byte)] = unknown_score_;
      ll_lut_[static_cast<size_t>(byte)] = unknown_ll_;
    } else if (code == GridCell::kFar) {
      score_lut_[static_cast<size_t>(byte)] = 0.0f;
      ll_lut_[static_cast<size_t>(byte)] = kNullLikelihood;
    } else {
      const double d2 = code * r2;
      score_lut_[static_cast<size_t>(byte)] = static_cast<float>(std::exp(-d2 / options.sigma));
      // Never below the no-hit value: a far hit must not score worse than no hit.
      ll_lut_[static_cast<size_t>(byte)] =
          std::max(kNullLikelihood, static_cast<float>(-d2 / options.lsigma));
    }
  }
}

std::vector<Eigen::Vector2f> ScanMatcher::MatchPoints(const LaserScan& scan, int skip) const {
  std::vector<Eigen::Vector2f> pts;
  const size_t stride = static_cast<size_t>(skip < 0 ? options_.lskip : skip) + 1;
  pts.reserve(scan.ranges_m.size() / stride + 1);
  // Beams in the outer rangeMargin of a sensor whose maximum range the log states are not
  // matched: the previous scans' map ends about there, and an endpoint just beyond the mapped
  // area can only gain by moving into it, which drags the match back toward what is mapped
  // (a steady lag along a corridor seen lengthwise).
  double cutoff = std::min(options_.max_usable_range_m, NoReturnRange(scan, options_.max_range_m));
  if (scan.max_range_m > 0.0 && scan.max_range_m - options_.range_margin_m < cutoff)
    cutoff = scan.max_range_m - options_.range_margin_m;
  const BeamDirections& dir = DirectionsOf(scan);
  const PointTransform robot_T_laser(scan.robot_T_laser);
  for (size_t i = 0; i < scan.ranges_m.size(); i += stride) {
    const double r = scan.ranges_m[i];
    if (r >= cutoff || r <= 0.0) continue;
    const Eigen::Vector2d p = robot_T_laser(Eigen::Vector2d(r * dir.cos[i], r * dir.sin[i]));
    pts.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  }
  return pts;
}

namespace {

// floor() without a libm call (baseline x86-64 has no SSE4.1 rounding instruction).
inline int FastFloor(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i));
}

}  // namespace

template <bool kWithScore, bool kWithLikelihood, bool kWithValid>
MatchScore ScanMatcher::EvaluateImpl(const OccupancyGrid& grid, const Pose2& pose,
                                     const std::vector<Eigen::Vector2f>& points) const {
  const float inv = static_cast<float>(1.0 / grid.resolution());
  // Four of a climb's six moves keep the heading: the last one's cosine and sine are kept.
  thread_local double last_theta = std::numeric_limits<double>::quiet_NaN();
  thread_local float last_c = 1.0f, last_s = 0.0f;
  if (!(pose.theta == last_theta)) {
    last_theta = pose.theta;
    last_c = static_cast<float>(std::cos(pose.theta));
    last_s = static_cast<float>(std::sin(pose.theta));
  }
  const float c = last_c, s = last_s;
  // Grid coordinates with cell centres at integers: g = world / res - 0.5.
  const float ox = static_cast<float>(pose.x) * inv - 0.5f;
  const float oy = static_cast<float>(pose.y) * inv - 0.5f;
  const float cs = c * inv, ss = s * inv;
  float score = 0.0f, ll = 0.0f;
  int valid = 0;
  // The beams go in chunks through three passes: the arithmetic of the first and the last has no
  // memory lookups and compiles to SIMD; the middle one does the cell and table reads. Each
  // beam's value is computed by the same operations in the same order as one scalar loop would,
  // and the sums are taken in beam order, so the result is bit for bit that loop's.
  constexpr int kChunk = 64;
  alignas(16) int ci[kChunk], cj[kChunk], unknown[kChunk];
  alignas(16) int corners[kChunk];  // the four corners' fields and-ed: kFar if none is near a hit
  alignas(16) int cell_index[kChunk];  // of corner (i, j) in its tile
  // Bit 0: corner (i, j) is in another tile than the last beam's; bit 1: the corners straddle a
  // tile edge. Mostly 0: then the beam's four corners are read from the last tile's cells.
  alignas(16) int lookup[kChunk];
  alignas(16) float fx[kChunk], fy[kChunk];
  alignas(16) float sv[4][kChunk], lv[4][kChunk], value[kChunk];
  const Eigen::Vector2f* pts = points.data();
  // Neighbouring beams mostly end in the same tile: the last tile looked up is kept.
  int last_ti = std::numeric_limits<int>::min(), last_tj = 0;
  const Tile* last_tile = nullptr;
  for (size_t base = 0; base < points.size(); base += kChunk) {
    const int m = static_cast<int>(std::min<size_t>(kChunk, points.size() - base));
    for (int k = 0; k < m; ++k) {  // world -> grid; vectorized
      const float px = pts[base + k].x(), py = pts[base + k].y();
      const float gx = ox + cs * px - ss * py;
      const float gy = oy + ss * px + cs * py;
      const int i = FastFloor(gx), j = FastFloor(gy);
      ci[k] = i;
      cj[k] = j;
      fx[k] = gx - static_cast<float>(i);
      fy[k] = gy - static_cast<float>(j);
      cell_index[k] = Tile::Index(i, j);
      lookup[k] = (((i & kTileMask) == kTileMask) | ((j & kTileMask) == kTileMask)) << 1;
    }
    lookup[0] |= ((ci[0] >> kTileBits) != last_ti) | ((cj[0] >> kTileBits) != last_tj);
    for (int k = 1; k < m; ++k)  // vectorized
      lookup[k] |= ((ci[k] >> kTileBits) != (ci[k - 1] >> kTileBits)) |
                   ((cj[k] >> kTileBits) != (cj[k - 1] >> kTileBits));
    last_ti = ci[m - 1] >> kTileBits;
    last_tj = cj[m - 1] >> kTileBits;
    for (int k = 0; k < m; ++k) {  // the four field values around each endpoint
      std::uint8_t d00, d10, d01, d11;
      const int how = lookup[k];
      if (how & 1) last_tile = GridStorage::TileAt(grid, ci[k], cj[k]);
      const Tile* t = last_tile;           // the tile of corner (i, j)
      if (__builtin_expect(how < 2, 1)) {  // all four corners in this tile
        if (!t) {                          // nothing mapped here
          unknown[k] = -1;
          d00 = d10 = d01 = d11 = GridCell::kFar;
        } else {
          unknown[k] = 0;
          const GridCell* cell = &t->cells[static_cast<size_t>(cell_index[k])];
          d00 = cell[0].field;
          d10 = cell[1].field;
          d01 = cell[kTileSize].field;
          d11 = cell[kTileSize + 1].field;
        }
      } else {  // the corners straddle a tile edge: the neighbouring tiles are looked up
        unknown[k] = 0;
        const int i = ci[k], j = cj[k];
        const bool edge_x = (i & kTileMask) == kTileMask, edge_y = (j & kTileMask) == kTileMask;
        const Tile* t10 = edge_x ? GridStorage::TileAt(grid, i + 1, j) : t;
        const Tile* t01 = edge_y ? GridStorage::TileAt(grid, i, j + 1) : t;
        const Tile* t11 = edge_x ? (edge_y ? GridStorage::TileAt(grid, i + 1, j + 1) : t10) : t01;
        // As OccupancyGrid::At: a cell of no tile reads as kUnknown, whose field is kFar.
        const auto field = [](const Tile* tile, int x, int y) {
          return tile ? tile->At(x, y).field : OccupancyGrid::kUnknown.field;
        };
        d00 = field(t, i, j);
        d10 = field(t10, i + 1, j);
        d01 = field(t01, i, j + 1);
        d11 = field(t11, i + 1, j + 1);
      }
      if (kWithScore) {
        sv[0][k] = score_lut_[d00];
        sv[1][k] = score_lut_[d10];
        sv[2][k] = score_lut_[d01];
        sv[3][k] = score_lut_[d11];
      }
      if (kWithLikelihood) {
        lv[0][k] = ll_lut_[d00];
        lv[1][k] = ll_lut_[d10];
        lv[2][k] = ll_lut_[d01];
        lv[3][k] = ll_lut_[d11];
      }
      if (kWithValid) corners[k] = d00 & d10 & d01 & d11;
    }
    // Bilinear interpolation (vectorized), then the sums in beam order.
    // The fill is chosen by a bit mask, not a branch: the loop then vectorizes.
    const auto interpolate = [&](const float(*v)[kChunk], float fill, float& sum) {
      std::uint32_t fill_bits;
      std::memcpy(&fill_bits, &fill, sizeof fill);
      for (int k = 0; k < m; ++k) {
        const float w00 = (1 - fx[k]) * (1 - fy[k]), w10 = fx[k] * (1 - fy[k]);
        const float w01 = (1 - fx[k]) * fy[k], w11 = fx[k] * fy[k];
        const float x = w00 * v[0][k] + w10 * v[1][k] + w01 * v[2][k] + w11 * v[3][k];
        std::uint32_t bits;
        std::memcpy(&bits, &x, sizeof x);
        const auto mask = static_cast<std::uint32_t>(unknown[k]);  // 0 or all ones
        bits = (bits & ~mask) | (fill_bits & mask);
        std::memcpy(&value[k], &bits, sizeof bits);
      }
      for (int k = 0; k < m; ++k) sum += value[k];
    };
    if (kWithScore) interpolate(sv, unknown_score_, score);
    if (kWithLikelihood) interpolate(lv, unknown_ll_, ll);
    if (kWithValid) {
      // A beam is valid when mapped and some corner has an occupied cell within reach.
      for (int k = 0; k < m; ++k)
        valid += (unknown[k] == 0) & ((corners[k] & 0x7f) != GridCell::kFar);
    }
  }
  return {score, ll, valid};
}

MatchScore ScanMatcher::Evaluate(const OccupancyGrid& grid, const Pose2& pose,
                                 const std::vector<Eigen::Vector2f>& points) const {
  return EvaluateImpl<true, true, true>(grid, pose, points);
}

double ScanMatcher::LogLikelihood(const OccupancyGrid& grid, const Pose2& pose,
                                  const std::vector<Eigen::Vector2f>& points) const {
  return EvaluateImpl<false, true, false>(grid, pose, points).log_likelihood;
}

double ScanMatcher::Score(const OccupancyGrid& grid, const Pose2& pose,
                          const std::vector<Eigen::Vector2f>& points) const {
  return EvaluateImpl<true, false, false>(grid, pose, points).score;
}

Pose2 ScanMatcher::Optimize(const OccupancyGrid& grid, const Pose2& start,
                            const std::vector<Eigen::Vector2f>& points, MatchScore* at_mode) const {
  const Pose2 mode = Climb(start, [&](const Pose2& x) { return Score(grid, x, points); });
  if (at_mode) *at_mode = Evaluate(grid, mode, points);
  return mode;
}

}  // namespace rbpf::mapper
