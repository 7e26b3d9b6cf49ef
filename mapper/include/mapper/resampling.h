#pragma once

#include <vector>

namespace rbpf::mapper {

// Normalized weights from log weights (max-shifted, so no overflow).
std::vector<double> NormalizeLogWeights(const std::vector<double>& log_weights);

// Effective sample size N_eff = 1 / Σ w_i² of normalized weights (Grisetti et al. 2007, eq. 20;
// Liu 1996).
double EffectiveSampleSize(const std::vector<double>& weights);

// Low-variance (systematic) resampling (Thrun, Burgard, Fox 2005, Table 4.4): N indices drawn
// with one uniform `u0` in [0, 1); index i appears floor(N w_i) or ceil(N w_i) times.
std::vector<int> LowVarianceResample(const std::vector<double>& weights, double u0);

}  // namespace rbpf::mapper
