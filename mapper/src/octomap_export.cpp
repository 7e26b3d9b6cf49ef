// Adapter to OctoMap (Hornung et al., "OctoMap: an efficient probabilistic 3D mapping framework
// based on octrees", Autonomous Robots 2013): the only file that includes it.
#include <fcntl.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "mapper/error.h"
#include "mapper/map_io.h"

namespace rbpf::mapper {

// Occupied cells become columns of occupied voxels from the floor to height_m; free cells become
// two free voxels at the floor (a full 2x2x2 block under 2x2 free cells, so OctoMap prunes free
// space into large nodes). The tree is pruned every 64 rows to bound memory while it is built.
void WriteOctomap(const OccupancyGrid& grid, double height_m, const std::string& file) {
  const double res = grid.resolution();
  octomap::OcTree tree(res);
  const CellBox box = grid.KnownBounds();
  const int layers = std::max(2, static_cast<int>(std::lround(height_m / res)));
  auto z = [&](int k) { return static_cast<float>((k + 0.5) * res); };
  if (!box.empty()) {
    for (int j = box.min.y(); j <= box.max.y(); ++j) {
      for (int i = box.min.x(); i <= box.max.x(); ++i) {
        const GridCell& c = grid.At(i, j);
        if (!c.known()) continue;
        const float x = static_cast<float>((i + 0.5) * res),
                    y = static_cast<float>((j + 0.5) * res);
        if (c.occupied()) {
          for (int k = 0; k < layers; ++k)
            tree.updateNode(octomap::point3d(x, y, z(k)), true, true);
        } else {
          tree.updateNode(octomap::point3d(x, y, z(0)), false, true);
          tree.updateNode(octomap::point3d(x, y, z(1)), false, true);
        }
      }
      if ((j - box.min.y()) % 64 == 63) tree.prune();
    }
  }
  tree.updateInnerOccupancy();
  tree.prune();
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
