// Selective resampling (Grisetti, Stachniss, Burgard, IEEE T-RO 2007, Sec. IV-B, eq. 20) with
// low-variance resampling (Thrun, Burgard, Fox, Probabilistic Robotics, 2005, Table 4.4).
#include "mapper/resampling.h"

#include <algorithm>
#include <cmath>

namespace rbpf::mapper {

std::vector<double> NormalizeLogWeights(const std::vector<double>& log_weights) {
  const double m = *std::max_element(log_weights.begin(), log_weights.end());
  std::vector<double> w(log_weights.size());
  double sum = 0.0;
  for (size_t i = 0; i < w.size(); ++i) sum += (w[i] = std::exp(log_weights[i] - m));
  for (double& x : w) x /= sum;
  return w;
}

double EffectiveSampleSize(const std::vector<double>& weights) {
  double s = 0.0;
  for (double w : weights) s += w * w;
  return 1.0 / s;
}

std::vector<int> LowVarianceResample(const std::vector<double>& weights, double u0) {
  const size_t n = weights.size();
  std::vector<int> out(n);
  const double step = 1.0 / static_cast<double>(n);
  double c = weights[0];
  size_t i = 0;
  for (size_t m = 0; m < n; ++m) {
    const double u = (u0 + static_cast<double>(m)) * step;
    while (u > c && i + 1 < n) c += weights[++i];
    out[m] = static_cast<int>(i);
  }
  return out;
}

}  // namespace rbpf::mapper
