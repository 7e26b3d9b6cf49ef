#pragma once

#include <cstdint>
#include <vector>

namespace rbpf::mapper {

// Exact 1-D squared Euclidean distance transform of `f` (0 at sites, +inf elsewhere; n values,
// `stride` apart), written to `d` with the same stride. Felzenszwalb & Huttenlocher, "Distance
// Transforms of Sampled Functions", Theory of Computing 8, 2012, algorithm 1. v, z, tmp are
// scratch buffers.
void DistanceTransform1D(const float* f, int n, int stride, float* d, std::vector<int>& v,
                         std::vector<float>& z, std::vector<float>& tmp);

// Squared distance, in cells², from every cell centre of a width x height grid (row-major) to the
// nearest cell with site[i] != 0 (+inf if there is none): the 1-D transform over columns, then
// over rows.
std::vector<float> SquaredDistanceTransform(const std::vector<std::uint8_t>& site, int width,
                                            int height);

}  // namespace rbpf::mapper
