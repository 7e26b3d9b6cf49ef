#pragma once
// Statistics shared by the exploration loop (decision times, predicted against realized gain)
// and the study reports: order statistics, ranks, Spearman's correlation, Wilcoxon's test.

#include <cstddef>
#include <utility>
#include <vector>

namespace rbpf::stats {

// Quantile q in [0, 1] of the values by linear interpolation between order statistics
// (Hyndman & Fan 1996, definition 7: numpy's and R's default). NaN values are dropped; an
// empty input gives NaN. +inf is a valid value (a milestone never reached sorts last).
double Quantile(std::vector<double> values, double q);

// Median and interquartile range (both definition 7) of the values, NaN dropped.
struct Spread {
  double median, q1, q3;
  size_t n;  // values counted
};
Spread SpreadOf(const std::vector<double>& values);

// The rank of each value among them, 0-based, tied values getting their mean rank.
std::vector<double> MeanRanks(const std::vector<double>& values);

// Spearman's rank correlation of (x, y) pairs: Pearson's correlation of their mean ranks
// (Spearman 1904). NaN for fewer than three pairs or a constant variable.
double SpearmanCorrelation(const std::vector<std::pair<double, double>>& pairs);

// Wilcoxon signed-rank test of paired differences d_i = a_i - b_i against a median of zero,
// two-sided (Wilcoxon 1945; Hollander & Wolfe, Nonparametric Statistical Methods, 3rd ed.,
// sec. 3.1). Zero differences are dropped (Wilcoxon's method) and tied |d| get their mean rank.
// Without ties and with n <= 50, p is exact: the null distribution of W+ (each rank's sign
// equally likely, independent) counted by dynamic programming over rank sums. Otherwise p uses
// the normal approximation with the tie correction of the variance,
//   E[W+] = n(n+1)/4,  Var[W+] = n(n+1)(2n+1)/24 - sum_t (t^3 - t)/48,
// without continuity correction (the conventions of scipy.stats.wilcoxon's defaults).
// Non-finite differences are dropped. Fewer than one non-zero difference: p is NaN.
struct WilcoxonResult {
  size_t n = 0;          // non-zero differences used
  double w_plus = 0.0;   // sum of the ranks of the positive differences
  double w_minus = 0.0;  // ... of the negative ones
  double p = 0.0;        // two-sided p-value
  bool exact = false;    // exact null distribution (else normal approximation)
};
WilcoxonResult WilcoxonSignedRank(const std::vector<double>& differences);

}  // namespace rbpf::stats
