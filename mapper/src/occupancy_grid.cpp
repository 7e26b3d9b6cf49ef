// Tiled copy-on-write log-odds occupancy grid.
// Log-odds update with clamping: Moravec & Elfes 1985; clamping as in Hornung et al., "OctoMap",
// Autonomous Robots 2013, eq. (2)-(3). Copy-on-write sharing of map patches between particles:
// Grisetti, Stachniss, Burgard, "Improved Techniques for Grid Mapping with Rao-Blackwellized
// Particle Filters", IEEE T-RO 23(1), 2007, Sec. V (GMapping shares 32x32 patches but copies every
// patch it writes; here a tile is cloned only when another grid still holds it).
// Beam traversal: Bresenham, "Algorithm for computer control of a digital plotter", 1965.
#include "mapper/occupancy_grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include "tile.h"

namespace rbpf::mapper {

const GridCell OccupancyGrid::kUnknown{};

namespace {

int QuantizedLogit(double p) {
  return static_cast<int>(std::lround(std::log(p / (1.0 - p)) * kLogOddsScale));
}

// Bresenham's line along its major axis (x if kXMajor) from (x, y), `steps` cells: f(x, y) per
// cell. (IntegrateScan walks the same cells with ClearRun, tile by tile.)
template <bool kXMajor, class F>
void WalkLine(int x, int y, int sx, int sy, int d_major, int d_minor, int steps, F& f) {
  int err = 2 * d_minor - d_major;
  for (int k = 0; k < steps; ++k) {
    f(x, y);
    if (err > 0) {
      (kXMajor ? y : x) += kXMajor ? sy : sx;
      err -= 2 * d_major;
    }
    err += 2 * d_minor;
    (kXMajor ? x : y) += kXMajor ? sx : sy;
  }
}

// Calls f(i, j) for each cell of the 8-connected digital line from a to b, both included.
template <class F>
void ForEachLineCell(int x0, int y0, int x1, int y1, F&& f) {
  const int dx = std::abs(x1 - x0), dy = std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  if (dx >= dy)
    WalkLine<true>(x0, y0, sx, sy, dx, dy, dx + 1, f);
  else
    WalkLine<false>(x0, y0, sx, sy, dy, dx, dy + 1, f);
}

// The clamped log-odds update of a beam endpoint; true if the cell became occupied.
bool ApplyHit(GridCell& c, int hit, int max) {
  const int before = c.log_odds;
  c.log_odds = static_cast<std::int8_t>(std::min(before + hit, max));
  c.field |= GridCell::kKnownBit;
  return before <= 0 && c.log_odds > 0;
}

}  // namespace

// Reads and writes cells through one cached tile pointer; re-resolves only when the traversal
// enters another tile, and clones a shared tile only when a cell of it is written (a read leaves
// it shared). Reads see this grid's current cells, own or shared. The grid must already cover
// every cell written, and must not be copied while the cursor is in use: the tiles the cursor
// made the grid own are kept in a small direct-mapped cache (every beam of a scan starts at the
// laser, so the tiles near it are entered by every beam), and a tile once owned stays owned.
class TileCursor {
 public:
  explicit TileCursor(OccupancyGrid& g) : g_(g) {}
  // Moves the cursor to the tile of cell (i, j).
  void Enter(int i, int j) {
    ti_ = i >> kTileBits;
    tj_ = j >> kTileBits;
    own_ = FindOwned(ti_, tj_);
    read_ = own_ ? own_ : GridStorage::TileAt(g_, i, j);
  }
  const GridCell& Read(int i, int j) {
    if (!InTile(i, j)) Enter(i, j);
    return ReadHere(i, j);
  }
  GridCell& At(int i, int j) {
    if (!InTile(i, j)) Enter(i, j);
    return AtHere(i, j);
  }
  // Read and At for a cell of the tile the cursor is in (after Enter, Read or At there).
  const GridCell& ReadHere(int i, int j) const {
    return read_ ? read_->At(i, j) : OccupancyGrid::kUnknown;
  }
  GridCell& AtHere(int i, int j) { return OwnedHere().At(i, j); }
  // The tile the cursor is in: as the grid sees it (nullptr: none), owned by the grid if it
  // already is (else nullptr), and made owned.
  const Tile* ReadTile() const { return read_; }
  Tile* OwnTileIfAny() const { return own_; }
  Tile& OwnedHere() {
    if (!own_) read_ = own_ = Own(ti_, tj_);
    return *own_;
  }

 private:
  struct Owned {
    int ti = std::numeric_limits<int>::min(), tj = 0;
    Tile* tile = nullptr;
  };
  static constexpr int kCacheBits = 4;  // 16 x 16 slots
  static size_t Slot(int ti, int tj) {
    constexpr int mask = (1 << kCacheBits) - 1;
    return static_cast<size_t>(((tj & mask) << kCacheBits) | (ti & mask));
  }
  bool InTile(int i, int j) const { return (i >> kTileBits) == ti_ && (j >> kTileBits) == tj_; }
  Tile* FindOwned(int ti, int tj) const {
    const Owned& e = owned_[Slot(ti, tj)];
    return e.ti == ti && e.tj == tj ? e.tile : nullptr;
  }
  Tile* Own(int ti, int tj) {
    Owned& e = owned_[Slot(ti, tj)];
    if (e.ti != ti || e.tj != tj) e = {ti, tj, g_.OwnTile(ti, tj)};
    return e.tile;
  }

  OccupancyGrid& g_;
  int ti_ = std::numeric_limits<int>::min(), tj_ = 0;
  const Tile* read_ = nullptr;  // the tile (ti_, tj_) as this grid sees it (nullptr: none)
  Tile* own_ = nullptr;         // the same tile once this grid owns it, else nullptr
  std::array<Owned, 1 << (2 * kCacheBits)> owned_{};
};

namespace {

// The miss update of every cell of the line from (x, y) (Bresenham along the major axis, the
// cells WalkLine visits, in its order), tile by tile: one tile lookup per tile, then a cell
// index stepped along with the line. A cell already observed free at the lower bound is read,
// not written, so its tile stays shared if nothing else in it changes.
template <bool kXMajor>
void ClearRun(TileCursor& cursor, int x, int y, int sx, int sy, int d_major, int d_minor, int steps,
              int miss, int min, std::vector<Eigen::Array2i>* flipped) {
  int err = 2 * d_minor - d_major;
  // Cell index steps within a tile (cells are stored row by row), and the local coordinate a
  // minor step into the next tile wraps to.
  const int major_step = kXMajor ? sx : sy * kTileSize, minor_step = kXMajor ? sy * kTileSize : sx;
  const int s_major = kXMajor ? sx : sy, s_minor = kXMajor ? sy : sx;
  const int minor_wrap = s_minor > 0 ? 0 : kTileMask;
  int& major = kXMajor ? x : y;
  int& minor = kXMajor ? y : x;
  // A cell at the lower bound is known: only writes change a cell, every write marks it known,
  // and an unknown cell holds 0, which is not the bound unless the bound rounds to 0
  // (occupancy.min just below 0.5).
  const bool check_known = min >= 0;
  int k = 0;
  while (k < steps) {
    cursor.Enter(x, y);
    const Tile* read = cursor.ReadTile();
    Tile* own = cursor.OwnTileIfAny();
    int idx = Tile::Index(x, y);
    // The cells left in this tile along the major axis, this one included; the line leaves the
    // tile after n of them, or earlier through a minor step.
    const int local_major = major & kTileMask;
    const int to_edge = s_major > 0 ? kTileSize - local_major : local_major + 1;
    const int n = std::min(steps - k, to_edge);
    const int major0 = major;
    for (int t = 1;; ++t) {
      const GridCell& seen = read ? read->cells[static_cast<size_t>(idx)] : OccupancyGrid::kUnknown;
      if (seen.log_odds != min || (check_known && !seen.known())) {
        if (!own) read = own = &cursor.OwnedHere();
        GridCell& c = own->cells[static_cast<size_t>(idx)];
        const int before = c.log_odds;
        c.log_odds = static_cast<std::int8_t>(std::max(before + miss, min));
        c.field |= GridCell::kKnownBit;
        if (before > 0 && c.log_odds <= 0) {
          major = major0 + (t - 1) * s_major;
          flipped->emplace_back(x, y);
        }
      }
      if (t == n && k + t == steps) return;
      bool left = t == n;  // into the next tile along the major axis
      if (err > 0) {
        minor += s_minor;
        idx += minor_step;
        err -= 2 * d_major;
        left |= (minor & kTileMask) == minor_wrap;
      }
      err += 2 * d_minor;
      idx += major_step;
      if (left) {  // into another tile
        k += t;
        major = major0 + t * s_major;
        break;
      }
    }
  }
}

// The free-space update along one beam, from a to b (b left out if skip_last); miss and min as
// OccupancyGrid::miss_step() and min_log_odds(). Not inlined: inlined into IntegrateScan's beam
// loop, IntegrateScan executes 7% more instructions (callgrind).
[[gnu::noinline]] void ClearLine(TileCursor& cursor, const Eigen::Array2i& a,
                                 const Eigen::Array2i& b, bool skip_last, int miss, int min,
                                 std::vector<Eigen::Array2i>* flipped) {
  const int dx = std::abs(b.x() - a.x()), dy = std::abs(b.y() - a.y());
  const int sx = a.x() < b.x() ? 1 : -1, sy = a.y() < b.y() ? 1 : -1;
  const int end = skip_last ? 0 : 1;  // b is the line's last cell
  if (dx >= dy)
    ClearRun<true>(cursor, a.x(), a.y(), sx, sy, dx, dy, dx + end, miss, min, flipped);
  else
    ClearRun<false>(cursor, a.x(), a.y(), sx, sy, dy, dx, dy + end, miss, min, flipped);
}

}  // namespace

OccupancyGrid::OccupancyGrid(const GridParams& params)
    : params_(params),
      resolution_(params.resolution_m),
      inv_resolution_(1.0 / params.resolution_m),
      hit_(QuantizedLogit(params.p_hit)),
      miss_(QuantizedLogit(params.p_miss)),
      min_(QuantizedLogit(params.p_min)),
      max_(QuantizedLogit(params.p_max)) {
  if (params.field_radius < 0 || params.field_radius > kMaxFieldRadius)
    throw std::invalid_argument("OccupancyGrid: field_radius must be in [0, " +
                                std::to_string(kMaxFieldRadius) + "]");
}

const GridCell& OccupancyGrid::At(int i, int j) const {
  const Tile* t = GridStorage::TileAt(*this, i, j);
  return t ? t->At(i, j) : kUnknown;
}

const GridCell* OccupancyGrid::BlockCells(int i, int j) const {
  const Tile* t = GridStorage::TileAt(*this, i, j);
  return t ? t->cells.data() : nullptr;
}

double OccupancyGrid::Probability(int i, int j) const {
  const double l = At(i, j).log_odds / kLogOddsScale;
  return 1.0 - 1.0 / (1.0 + std::exp(l));
}

Tile* OccupancyGrid::OwnTile(int ti, int tj) {
  const int cx = (ti >> kChunkBits) - chunk_x0_, cy = (tj >> kChunkBits) - chunk_y0_;
  std::shared_ptr<TileChunk>& c = chunks_[static_cast<size_t>(cy * chunks_w_ + cx)];
  if (!c) {
    c = std::make_shared<TileChunk>();
  } else if (c.use_count() > 1) {
    c = std::make_shared<TileChunk>(*c);  // shares every tile with the original
  }
  std::shared_ptr<Tile>& t = c->tiles[TileChunk::Slot(ti, tj)];
  if (!t) {
    t = std::make_shared<Tile>();
  } else if (t.use_count() > 1) {
    t = std::make_shared<Tile>(*t);
  }
  return t.get();
}

void OccupancyGrid::EnsureCovers(const Eigen::Array2i& min_cell, const Eigen::Array2i& max_cell) {
  constexpr int kShift = kTileBits + kChunkBits;
  const int cx0 = min_cell.x() >> kShift, cy0 = min_cell.y() >> kShift;
  const int cx1 = max_cell.x() >> kShift, cy1 = max_cell.y() >> kShift;
  if (chunks_w_ > 0 && cx0 >= chunk_x0_ && cy0 >= chunk_y0_ && cx1 < chunk_x0_ + chunks_w_ &&
      cy1 < chunk_y0_ + chunks_h_)
    return;
  int nx0 = cx0, ny0 = cy0, nx1 = cx1, ny1 = cy1;
  if (chunks_w_ > 0) {
    // Grow by one more chunk on each side that grows, so repeated growth is rare.
    nx0 = std::min(nx0, chunk_x0_);
    ny0 = std::min(ny0, chunk_y0_);
    nx1 = std::max(nx1, chunk_x0_ + chunks_w_ - 1);
    ny1 = std::max(ny1, chunk_y0_ + chunks_h_ - 1);
    if (cx0 < chunk_x0_) --nx0;
    if (cy0 < chunk_y0_) --ny0;
    if (cx1 >= chunk_x0_ + chunks_w_) ++nx1;
    if (cy1 >= chunk_y0_ + chunks_h_) ++ny1;
  }
  const int nw = nx1 - nx0 + 1, nh = ny1 - ny0 + 1;
  std::vector<std::shared_ptr<TileChunk>> grown(static_cast<size_t>(nw) * static_cast<size_t>(nh));
  for (int y = 0; y < chunks_h_; ++y)
    for (int x = 0; x < chunks_w_; ++x)
      grown[static_cast<size_t>((y + chunk_y0_ - ny0) * nw + (x + chunk_x0_ - nx0))] =
          std::move(chunks_[static_cast<size_t>(y * chunks_w_ + x)]);
  chunks_ = std::move(grown);
  chunk_x0_ = nx0;
  chunk_y0_ = ny0;
  chunks_w_ = nw;
  chunks_h_ = nh;
}

void OccupancyGrid::IntegrateScan(const Eigen::Vector2d& origin,
                                  const std::vector<Eigen::Vector2d>& endpoints,
                                  const std::vector<bool>& hit) {
  const Eigen::Array2i o = WorldToCell(origin);
  Eigen::Array2i lo = o, hi = o;
  std::vector<Eigen::Array2i> ends(endpoints.size());
  for (size_t k = 0; k < endpoints.size(); ++k) {
    ends[k] = WorldToCell(endpoints[k]);
    lo = lo.min(ends[k]);
    hi = hi.max(ends[k]);
  }
  const int r = params_.field_radius;
  EnsureCovers(lo - r, hi + r);

  std::vector<Eigen::Array2i> flipped;
  {
    TileCursor cursor(*this);
    for (size_t k = 0; k < ends.size(); ++k) {
      const Eigen::Array2i& e = ends[k];
      const bool is_hit = hit[k];
      ClearLine(cursor, o, e, /*skip_last=*/is_hit, miss_, min_, &flipped);  // hit's end: below
      if (is_hit && ApplyHit(cursor.At(e.x(), e.y()), hit_, max_)) flipped.push_back(e);
    }
  }
  RepairField(flipped);
}

void OccupancyGrid::IntegrateHits(const std::vector<Eigen::Vector2d>& endpoints) {
  if (endpoints.empty()) return;
  std::vector<Eigen::Array2i> cells(endpoints.size());
  Eigen::Array2i lo = WorldToCell(endpoints[0]), hi = lo;
  for (size_t k = 0; k < endpoints.size(); ++k) {
    cells[k] = WorldToCell(endpoints[k]);
    lo = lo.min(cells[k]);
    hi = hi.max(cells[k]);
  }
  EnsureCovers(lo - params_.field_radius, hi + params_.field_radius);
  std::vector<Eigen::Array2i> flipped;
  TileCursor cursor(*this);
  for (const Eigen::Array2i& e : cells)
    if (ApplyHit(cursor.At(e.x(), e.y()), hit_, max_)) flipped.push_back(e);
  RepairField(flipped);
}

void OccupancyGrid::SetProbabilities(const Eigen::Array2i& corner, int width, int height,
                                     const std::vector<float>& probabilities) {
  if (width <= 0 || height <= 0) return;
  if (probabilities.size() != static_cast<size_t>(width) * static_cast<size_t>(height))
    throw std::invalid_argument("SetProbabilities: width x height cells expected");
  EnsureCovers(corner - params_.field_radius,
               corner + Eigen::Array2i(width - 1, height - 1) + params_.field_radius);
  std::vector<Eigen::Array2i> flipped;
  TileCursor cursor(*this);
  for (int row = 0; row < height; ++row)
    for (int col = 0; col < width; ++col) {
      const float p = probabilities[static_cast<size_t>(row) * static_cast<size_t>(width) +
                                    static_cast<size_t>(col)];
      if (std::isnan(p)) continue;
      const double q = std::clamp(static_cast<double>(p), 1e-6, 1.0 - 1e-6);
      const long l = std::lround(std::log(q / (1.0 - q)) * kLogOddsScale);
      const int i = corner.x() + col, j = corner.y() + row;
      GridCell& c = cursor.At(i, j);
      const bool was = c.occupied();
      c.log_odds = static_cast<std::int8_t>(std::clamp<long>(l, min_, max_));
      c.field |= GridCell::kKnownBit;
      if (was != c.occupied()) flipped.push_back({i, j});
    }
  RepairField(flipped);
}

void OccupancyGrid::RepairField(const std::vector<Eigen::Array2i>& changed) {
  if (changed.empty()) return;
  const int r = params_.field_radius;
  Eigen::Array2i lo = changed.front(), hi = changed.front();
  for (const auto& c : changed) {
    lo = lo.min(c);
    hi = hi.max(c);
  }
  EnsureCovers(lo - r, hi + r);
  TileCursor cursor(*this);
  // A cell that became free can raise its neighbours' distances: recompute each cell of its
  // window from the (final) occupancy of the (4r+1)² patch around it, read once into row bit
  // masks. A cell's distance is the minimum over the window's rows of (the squared distance along
  // that row to its nearest occupied cell within r) + (the row's offset)², the rows' terms taken
  // from masks by bit scans. A cell in the windows of two freed cells is recomputed twice, to
  // the same value. A cell that became occupied can only lower them: push the new minimum.
  constexpr int kMaxPatch = 4 * kMaxFieldRadius + 1;
  static_assert(kMaxPatch <= 32, "a patch row fits a 32-bit mask");
  constexpr int kNone = 1 << 20;  // no occupied cell within r along the row
  const int patch = 4 * r + 1, span = 2 * r + 1;
  const std::uint32_t span_mask = (std::uint32_t{1} << span) - 1,
                      left_mask = (std::uint32_t{2} << r) - 1;
  std::array<std::array<int, 2 * kMaxFieldRadius + 1>, kMaxPatch> along;
  for (const auto& c : changed) {
    if (cursor.Read(c.x(), c.y()).occupied()) continue;
    for (int v = 0; v < patch; ++v) {
      std::uint32_t m = 0;  // bit u: cell c + (u - 2r, v - 2r) is occupied
      for (int u = 0; u < patch; ++u)
        if (cursor.Read(c.x() + u - 2 * r, c.y() + v - 2 * r).occupied())
          m |= std::uint32_t{1} << u;
      for (int di = 0; di < span; ++di) {  // column di - r of the window; bit k: offset k - r
        const std::uint32_t w = (m >> di) & span_mask;
        int nearest = kNone;
        if (const std::uint32_t left = w & left_mask) nearest = r - (31 - __builtin_clz(left));
        if (const std::uint32_t right = w >> r) nearest = std::min(nearest, __builtin_ctz(right));
        along[static_cast<size_t>(v)][static_cast<size_t>(di)] =
            nearest == kNone ? kNone : nearest * nearest;
      }
    }
    for (int dj = -r; dj <= r; ++dj)
      for (int di = -r; di <= r; ++di) {
        int best = GridCell::kFar;
        for (int ej = -r; ej <= r; ++ej)
          best = std::min(
              best,
              along[static_cast<size_t>(dj + ej + 2 * r)][static_cast<size_t>(di + r)] + ej * ej);
        const int i = c.x() + di, j = c.y() + dj;
        if (cursor.Read(i, j).dist2() != best) cursor.At(i, j).set_dist2(best);
      }
  }
  for (const auto& c : changed) {
    if (!cursor.Read(c.x(), c.y()).occupied()) continue;
    for (int dj = -r; dj <= r; ++dj)
      for (int di = -r; di <= r; ++di) {
        const int d2 = di * di + dj * dj;
        if (cursor.Read(c.x() + di, c.y() + dj).dist2() > d2)
          cursor.At(c.x() + di, c.y() + dj).set_dist2(d2);
      }
  }
}

CellBox OccupancyGrid::KnownBounds() const {
  CellBox box;
  bool any = false;
  GridStorage::ForEachTileAt(*this, [&](const Tile* t, int x0, int y0) {
    for (int k = 0; k < kTileSize * kTileSize; ++k) {
      if (!t->cells[static_cast<size_t>(k)].known()) continue;
      const Eigen::Array2i c(x0 + (k & kTileMask), y0 + (k >> kTileBits));
      if (!any) {
        box.min = box.max = c;
        any = true;
      } else {
        box.min = box.min.min(c);
        box.max = box.max.max(c);
      }
    }
  });
  return box;
}

size_t OccupancyGrid::BlockCount() const {
  size_t n = 0;
  GridStorage::ForEachTileAt(*this, [&](const Tile*, int, int) { ++n; });
  return n;
}

void OccupancyGrid::ForEachBlock(const std::function<void(const CellBlock&)>& f) const {
  GridStorage::ForEachTileAt(
      *this, [&](const Tile* t, int x0, int y0) { f(CellBlock(t->cells.data(), x0, y0)); });
}

void OccupancyGrid::TraceLine(const Eigen::Array2i& a, const Eigen::Array2i& b,
                              std::vector<Eigen::Array2i>* cells) {
  cells->clear();
  ForEachLineCell(a.x(), a.y(), b.x(), b.y(), [&](int i, int j) { cells->emplace_back(i, j); });
}

}  // namespace rbpf::mapper
