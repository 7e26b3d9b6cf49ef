#include "mapper/distance_transform.h"

#include <cstddef>
#include <limits>

namespace rbpf::mapper {

void DistanceTransform1D(const float* f, int n, int stride, float* d, std::vector<int>& v,
                         std::vector<float>& z, std::vector<float>& tmp) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  v.resize(static_cast<std::size_t>(n));
  z.resize(static_cast<std::size_t>(n) + 1);
  tmp.resize(static_cast<std::size_t>(n));
  for (int q = 0; q < n; ++q) tmp[q] = f[static_cast<std::size_t>(q) * stride];
  // Lower envelope of the parabolas rooted at the sites (finite f); +inf entries never win.
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (tmp[q] == kInf) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    auto intersect = [&](int p) {
      return ((tmp[q] + static_cast<float>(q) * q) - (tmp[p] + static_cast<float>(p) * p)) /
             (2.0f * static_cast<float>(q - p));
    };
    float s = intersect(v[k]);
    while (s <= z[k]) s = intersect(v[--k]);  // z[0] = -inf stops it
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) d[static_cast<std::size_t>(q) * stride] = kInf;
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < static_cast<float>(q)) ++j;
    const float dq = static_cast<float>(q - v[j]);
    d[static_cast<std::size_t>(q) * stride] = dq * dq + tmp[v[j]];
  }
}

std::vector<float> SquaredDistanceTransform(const std::vector<std::uint8_t>& site, int width,
                                            int height) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::vector<float> f(n), cols(n), out(n);
  for (std::size_t i = 0; i < n; ++i) f[i] = site[i] ? 0.0f : kInf;
  std::vector<int> v;
  std::vector<float> z, tmp;
  for (int c = 0; c < width; ++c)
    DistanceTransform1D(&f[static_cast<std::size_t>(c)], height, width,
                        &cols[static_cast<std::size_t>(c)], v, z, tmp);
  for (int r = 0; r < height; ++r)
    DistanceTransform1D(&cols[static_cast<std::size_t>(r) * width], width, 1,
                        &out[static_cast<std::size_t>(r) * width], v, z, tmp);
  return out;
}

}  // namespace rbpf::mapper
