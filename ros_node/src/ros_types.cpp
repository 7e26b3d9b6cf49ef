#include "ros_types.h"

#include <cmath>
#include <cstdio>

#include "mapper/map_io.h"

namespace rbpf::ros_node {

exploration::MapMessage MapMessageOf(const nav_msgs::OccupancyGrid& m) {
  exploration::MapMessage out;
  out.width = static_cast<int>(m.info.width);
  out.height = static_cast<int>(m.info.height);
  out.resolution = m.info.resolution;
  out.origin = PoseOf(m.info.origin);
  out.data.assign(m.data.begin(), m.data.end());
  return out;
}

nav_msgs::OccupancyGrid OccupancyGridOf(const mapper::OccupancyGrid& grid) {
  const mapper::GridImage img = mapper::RasterizeTrinary(grid, 2);
  nav_msgs::OccupancyGrid m;
  m.info.width = static_cast<std::uint32_t>(img.width);
  m.info.height = static_cast<std::uint32_t>(img.height);
  m.info.resolution = static_cast<float>(img.resolution);
  m.info.origin = PoseMsg({img.origin_x, img.origin_y, 0.0});
  m.data.assign(static_cast<size_t>(img.width) * static_cast<size_t>(img.height), -1);
  for (int row = 0; row < img.height;
       ++row)  // the image's row 0 is the top, the message's the bottom
    for (int col = 0; col < img.width; ++col) {
      const std::uint8_t v =
          img.pixels[static_cast<size_t>(img.height - 1 - row) * static_cast<size_t>(img.width) +
                     static_cast<size_t>(col)];
      m.data[static_cast<size_t>(row) * static_cast<size_t>(img.width) + static_cast<size_t>(col)] =
          v == 0     ? 100
          : v == 254 ? 0
                     : -1;
    }
  return m;
}

}  // namespace rbpf::ros_node
