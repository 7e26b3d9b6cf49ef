// The map in OctoMap's binary octree format (Hornung et al., "OctoMap: an efficient probabilistic
// 3D mapping framework based on octrees", Autonomous Robots 2013), for 3-D consumers.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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

// Encodes the pruned octree of the extruded map top-down, straight into OctoMap's binary (.bt)
// stream: a node whose cube is all occupied or all free is a leaf, a cube with no known voxel has
// no node, any other is split. This is the tree that inserting every voxel into an octomap::OcTree
// and pruning it gives, and the bytes are those of its writeBinary (tests/mapper/map_io_test.cpp
// compares them, and reads the file back with OctoMap). Encoding without building the tree keeps
// the export's memory at the pyramid and the output bytes: OctoMap's own writer needs the whole
// tree in memory (Intel's map: 1.57 M nodes, about 60 MB), more than the filter itself.
//
// The stream (OccupancyOcTreeBase::writeBinaryNode): per inner node, depth first, two bytes of
// two bits per child (children 0-3, then 4-7; child i at bits 2(i mod 4)): the value 0 no node,
// 1 free leaf, 2 occupied leaf, 3 inner; then the inner children's own streams in child order.
class ExtrudedOctreeEncoder {
 public:
  static constexpr int kTreeDepth = 16;                              // octomap's key depth
  static constexpr std::int64_t kKeyCenter = std::int64_t{1} << 15;  // key of cell index 0

  ExtrudedOctreeEncoder(const BlockPyramid& blocks, int layers) : blocks_(blocks), layers_(layers) {
    if (Encode(0, 0, 0, 0)) ++nodes_;  // the root, when it has any child
  }

  const std::string& data() const { return data_; }
  std::size_t nodes() const { return nodes_; }

 private:
  enum Content : unsigned { kUnknown = 0, kFree = 1, kOccupied = 2, kMixed = 3 };

  // The content of the cube of keys [kx, kx + 2^level) x [ky, ...) x [kz, ...) (cell index i
  // has key i + kKeyCenter, and so has layer k).
  Content Classify(std::int64_t kx, std::int64_t ky, std::int64_t kz, int level) const {
    const std::uint8_t bits =
        blocks_.At(level, (kx - kKeyCenter) >> level, (ky - kKeyCenter) >> level);
    const bool occ = bits & BlockPyramid::kOccupied, free = bits & BlockPyramid::kFree;
    const std::int64_t z0 = kz - kKeyCenter, z1 = z0 + (std::int64_t{1} << level);
    const bool occ_voxels = occ && z0 < layers_ && z1 > 0;
    const bool free_voxels = free && z0 < kFreeLayers && z1 > 0;
    if (!occ_voxels && !free_voxels) return kUnknown;
    const bool unknown_voxels = !(bits & BlockPyramid::kAllKnown) ||
                                (occ && (z0 < 0 || z1 > layers_)) ||
                                (free && (z0 < 0 || z1 > kFreeLayers));
    if (unknown_voxels || (occ_voxels && free_voxels)) return kMixed;
    return occ_voxels ? kOccupied : kFree;
  }

  // Appends the stream of the node at `depth` with cube corner key (kx, ky, kz) and counts its
  // descendants; false (and nothing appended) when it has no child. Child index bits as
  // octomap::computeChildIdx: x 1, y 2, z 4.
  bool Encode(int depth, std::int64_t kx, std::int64_t ky, std::int64_t kz) {
    const int level = kTreeDepth - depth - 1;  // of the children
    const std::int64_t s = std::int64_t{1} << level;
    Content content[8];
    unsigned code = 0;
    for (unsigned idx = 0; idx < 8; ++idx) {
      content[idx] = Classify(kx + ((idx & 1) ? s : 0), ky + ((idx & 2) ? s : 0),
                              kz + ((idx & 4) ? s : 0), level);
      code |= static_cast<unsigned>(content[idx]) << (2 * idx);
      if (content[idx] != kUnknown) ++nodes_;
    }
    if (code == 0) return false;
    data_.push_back(static_cast<char>(code & 0xff));
    data_.push_back(static_cast<char>(code >> 8));
    for (unsigned idx = 0; idx < 8; ++idx)
      if (content[idx] == kMixed)
        Encode(depth + 1, kx + ((idx & 1) ? s : 0), ky + ((idx & 2) ? s : 0),
               kz + ((idx & 4) ? s : 0));
    return true;
  }

  const BlockPyramid& blocks_;
  int layers_;
  std::string data_;
  std::size_t nodes_ = 0;
};

}  // namespace

void WriteOctomap(const OccupancyGrid& grid, double height_m, const std::string& file) {
  const int layers =
      std::max(kFreeLayers, static_cast<int>(std::lround(height_m / grid.resolution())));
  const ExtrudedOctreeEncoder tree(BlockPyramid(grid), layers);
  // The header of AbstractOccupancyOcTree::writeBinaryConst, resolution in the stream's default
  // format as OctoMap writes it.
  std::ostringstream bytes;
  bytes << "# Octomap OcTree binary file\n"
        << "# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
        << "id OcTree\n"
        << "size " << tree.nodes() << "\n"
        << "res " << grid.resolution() << "\n"
        << "data\n"
        << tree.data();
  WriteFileAtomic(file, bytes.str());
}

}  // namespace rbpf::mapper
