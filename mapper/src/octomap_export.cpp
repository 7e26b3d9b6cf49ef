// Adapter to OctoMap (Hornung et al., "OctoMap: an efficient probabilistic 3D mapping framework
// based on octrees", Autonomous Robots 2013): the only file that includes it.
#include <fcntl.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <utility>
#include <vector>

#include "mapper/error.h"
#include "mapper/map_io.h"

namespace rbpf::mapper {

namespace {

// Voxel (i, j, k) of the extruded map: cell (i, j) of the grid, layer k above the floor. Occupied
// cells are occupied in layers [0, layers); free cells are free in layers 0 and 1 (a full 2x2x2
// block under 2x2 free cells, so free space prunes into large nodes); everything else unknown.
constexpr int kFreeLayers = 2;

// What each aligned block of 2^L x 2^L cells holds, for L = 0..16: bit 0 some occupied cell,
// bit 1 some free cell, bit 2 every cell known. Octree nodes cover exactly such blocks (cell
// index i has key i + 2^15), so a node's footprint is one entry here.
class BlockPyramid {
 public:
  static constexpr std::uint8_t kOccupied = 1, kFree = 2, kAllKnown = 4;

  explicit BlockPyramid(const OccupancyGrid& grid) {
    const CellBox box = grid.KnownBounds();
    if (box.empty()) return;
    Level base{
        box.min.x(), box.min.y(), box.max.x() - box.min.x() + 1, box.max.y() - box.min.y() + 1, {}};
    base.bits.resize(static_cast<size_t>(base.w) * static_cast<size_t>(base.h));
    for (int y = 0; y < base.h; ++y)
      for (int x = 0; x < base.w; ++x) {
        const GridCell& c = grid.At(base.i0 + x, base.j0 + y);
        base.bits[base.Index(x, y)] =
            c.known() ? static_cast<std::uint8_t>((c.occupied() ? kOccupied : kFree) | kAllKnown)
                      : std::uint8_t{0};
      }
    levels_.push_back(std::move(base));
    for (int level = 1; level <= 16; ++level) {
      const Level& fine = levels_.back();
      Level coarse{fine.i0 >> 1, fine.j0 >> 1, 0, 0, {}};
      coarse.w = ((fine.i0 + fine.w - 1) >> 1) - coarse.i0 + 1;
      coarse.h = ((fine.j0 + fine.h - 1) >> 1) - coarse.j0 + 1;
      coarse.bits.resize(static_cast<size_t>(coarse.w) * static_cast<size_t>(coarse.h));
      for (int y = 0; y < coarse.h; ++y)
        for (int x = 0; x < coarse.w; ++x) {
          std::uint8_t any = 0, all = kAllKnown;
          for (int k = 0; k < 4; ++k) {
            const std::uint8_t b =
                fine.At(2 * (coarse.i0 + x) + (k & 1), 2 * (coarse.j0 + y) + (k >> 1));
            any |= b & (kOccupied | kFree);
            all &= b;
          }
          coarse.bits[coarse.Index(x, y)] = any | all;
        }
      levels_.push_back(std::move(coarse));
    }
  }

  // The bits of block (bi, bj) of level `level` (cells [bi * 2^level, (bi + 1) * 2^level) ...).
  std::uint8_t At(int level, std::int64_t bi, std::int64_t bj) const {
    if (levels_.empty()) return 0;
    return levels_[static_cast<size_t>(level)].At(bi, bj);
  }

 private:
  struct Level {
    std::int64_t i0, j0;
    int w, h;
    std::vector<std::uint8_t> bits;
    size_t Index(int x, int y) const {
      return static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x);
    }
    std::uint8_t At(std::int64_t i, std::int64_t j) const {
      if (i < i0 || j < j0 || i >= i0 + w || j >= j0 + h) return 0;
      return bits[Index(static_cast<int>(i - i0), static_cast<int>(j - j0))];
    }
  };
  std::vector<Level> levels_;
};

// Builds the pruned octree of the extruded map top-down: a node whose cube is all occupied or
// all free becomes a leaf, a cube with no known voxel gets no node, any other is split. This is
// the tree that inserting every voxel and then pruning gives (tests/mapper/map_io_test.cpp
// checks the bytes against that), in time and memory proportional to the pruned tree instead of
// the voxel count. A subclass only for access to the root; its type stays "OcTree".
class ExtrudedOcTree : public octomap::OcTree {
 public:
  ExtrudedOcTree(double resolution_m, const BlockPyramid& blocks, int layers)
      : octomap::OcTree(resolution_m), layers_(layers) {
    root = new octomap::OcTreeNode();
    ++tree_size;
    Split(blocks, root, 0, 0, 0, 0);
    if (nodeHasChildren(root))
      updateInnerOccupancy();  // inner nodes hold their children's maximum, as octomap's own
    else
      clear();
  }

 private:
  enum class Content { kUnknown, kOccupied, kFree, kMixed };

  // The content of the cube of keys [kx, kx + 2^level) x [ky, ...) x [kz, ...) (cell index i
  // has key i + tree_max_val, and so has layer k).
  Content Classify(const BlockPyramid& blocks, std::int64_t kx, std::int64_t ky, std::int64_t kz,
                   int level) const {
    const std::int64_t c = tree_max_val;
    const std::uint8_t bits = blocks.At(level, (kx - c) >> level, (ky - c) >> level);
    const bool occ = bits & BlockPyramid::kOccupied, free = bits & BlockPyramid::kFree;
    const std::int64_t z0 = kz - c, z1 = z0 + (std::int64_t{1} << level);
    const bool occ_voxels = occ && z0 < layers_ && z1 > 0;
    const bool free_voxels = free && z0 < kFreeLayers && z1 > 0;
    if (!occ_voxels && !free_voxels) return Content::kUnknown;
    const bool unknown_voxels = !(bits & BlockPyramid::kAllKnown) ||
                                (occ && (z0 < 0 || z1 > layers_)) ||
                                (free && (z0 < 0 || z1 > kFreeLayers));
    if (unknown_voxels || (occ_voxels && free_voxels)) return Content::kMixed;
    return occ_voxels ? Content::kOccupied : Content::kFree;
  }

  // Creates the children of `node` (at `depth`, cube corner key (kx, ky, kz)) that hold a known
  // voxel. Child index bits as octomap::computeChildIdx: x 1, y 2, z 4.
  void Split(const BlockPyramid& blocks, octomap::OcTreeNode* node, unsigned depth, std::int64_t kx,
             std::int64_t ky, std::int64_t kz) {
    const int level = static_cast<int>(tree_depth - depth - 1);  // of the children
    const std::int64_t s = std::int64_t{1} << level;
    for (unsigned idx = 0; idx < 8; ++idx) {
      const std::int64_t cx = kx + ((idx & 1) ? s : 0), cy = ky + ((idx & 2) ? s : 0),
                         cz = kz + ((idx & 4) ? s : 0);
      const Content content = Classify(blocks, cx, cy, cz, level);
      if (content == Content::kUnknown) continue;
      octomap::OcTreeNode* child = createNodeChild(node, idx);
      if (content == Content::kMixed) {
        Split(blocks, child, depth + 1, cx, cy, cz);
      } else {
        child->setLogOdds(content == Content::kOccupied ? prob_hit_log : prob_miss_log);
      }
    }
  }

  int layers_;
};

}  // namespace

void WriteOctomap(const OccupancyGrid& grid, double height_m, const std::string& file) {
  const int layers =
      std::max(kFreeLayers, static_cast<int>(std::lround(height_m / grid.resolution())));
  const ExtrudedOcTree tree(grid.resolution(), BlockPyramid(grid), layers);
  std::ostringstream bytes;
  // OctoMap's debug build prints progress to stderr (C stdio) while it encodes; keep it off the
  // user's terminal by pointing fd 2 at /dev/null for the call (single-threaded here).
  std::fflush(stderr);
  const int saved = dup(2);
  const int devnull = open("/dev/null", O_WRONLY);
  if (saved >= 0 && devnull >= 0) dup2(devnull, 2);
  const bool ok = tree.writeBinaryConst(bytes);
  std::fflush(stderr);
  if (saved >= 0) {
    dup2(saved, 2);
    close(saved);
  }
  if (devnull >= 0) close(devnull);
  if (!ok) throw InputError(file + ": cannot encode octree");
  WriteFileAtomic(file, bytes.str());
}

}  // namespace rbpf::mapper
