// Order statistics, ranks, Spearman's correlation and the Wilcoxon signed-rank test.
// References in stats/statistics.h.
#include "stats/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rbpf::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

double Quantile(std::vector<double> values, double q) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1.0) * std::clamp(q, 0.0, 1.0);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  const double frac = h - static_cast<double>(lo);
  if (frac == 0.0 || values[lo] == values[hi]) return values[lo];
  if (std::isinf(values[hi])) return values[hi];  // interpolating towards +inf is +inf
  return values[lo] + frac * (values[hi] - values[lo]);
}

Spread SpreadOf(const std::vector<double>& values) {
  Spread s{Quantile(values, 0.5), Quantile(values, 0.25), Quantile(values, 0.75), 0};
  s.n = static_cast<size_t>(
      std::count_if(values.begin(), values.end(), [](double v) { return !std::isnan(v); }));
  return s;
}

std::vector<double> MeanRanks(const std::vector<double>& v) {
  std::vector<size_t> order(v.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    for (size_t k = i; k <= j; ++k) rank[order[k]] = 0.5 * static_cast<double>(i + j);
    i = j + 1;
  }
  return rank;
}

double SpearmanCorrelation(const std::vector<std::pair<double, double>>& pairs) {
  if (pairs.size() < 3) return kNaN;
  std::vector<double> a, b;
  for (const auto& [x, y] : pairs) a.push_back(x), b.push_back(y);
  const std::vector<double> ra = MeanRanks(a), rb = MeanRanks(b);
  const double n = static_cast<double>(pairs.size()), mean = 0.5 * (n - 1.0);
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - mean) * (rb[i] - mean);
    saa += (ra[i] - mean) * (ra[i] - mean);
    sbb += (rb[i] - mean) * (rb[i] - mean);
  }
  return saa > 0.0 && sbb > 0.0 ? sab / std::sqrt(saa * sbb) : kNaN;
}

WilcoxonResult WilcoxonSignedRank(const std::vector<double>& differences) {
  std::vector<double> d;
  for (double v : differences)
    if (std::isfinite(v) && v != 0.0) d.push_back(v);
  WilcoxonResult r;
  r.n = d.size();
  if (d.empty()) {
    r.p = kNaN;
    return r;
  }
  std::sort(d.begin(), d.end(), [](double a, double b) { return std::fabs(a) < std::fabs(b); });
  // Mean ranks of tied |d|; the tie term sum (t^3 - t) for the variance.
  double tie_term = 0.0;
  for (size_t i = 0; i < d.size();) {
    size_t j = i;
    while (j + 1 < d.size() && std::fabs(d[j + 1]) == std::fabs(d[i])) ++j;
    const double rank = 0.5 * static_cast<double>(i + j) + 1.0;
    const double t = static_cast<double>(j - i + 1);
    tie_term += t * t * t - t;
    for (size_t k = i; k <= j; ++k) (d[k] > 0 ? r.w_plus : r.w_minus) += rank;
    i = j + 1;
  }
  const size_t n = d.size();
  const double nd = static_cast<double>(n);
  if (tie_term == 0.0 && n <= 50) {
    // Null distribution of W+: count[s] = number of subsets of {1..n} with rank sum s.
    const size_t max_sum = n * (n + 1) / 2;
    std::vector<double> count(max_sum + 1, 0.0);
    count[0] = 1.0;
    for (size_t k = 1; k <= n; ++k)
      for (size_t s = max_sum; s >= k; --s) count[s] += count[s - k];
    const double total = std::ldexp(1.0, static_cast<int>(n));
    const size_t w = static_cast<size_t>(std::lround(r.w_plus));
    double below = 0.0, above = 0.0;  // P(W+ <= w), P(W+ >= w) (times 2^n)
    for (size_t s = 0; s <= max_sum; ++s) {
      if (s <= w) below += count[s];
      if (s >= w) above += count[s];
    }
    r.p = std::min(1.0, 2.0 * std::min(below, above) / total);
    r.exact = true;
    return r;
  }
  const double mean = nd * (nd + 1.0) / 4.0;
  const double var = nd * (nd + 1.0) * (2.0 * nd + 1.0) / 24.0 - tie_term / 48.0;
  if (var <= 0.0) {
    r.p = 1.0;
    return r;
  }
  const double z = (r.w_plus - mean) / std::sqrt(var);
  r.p = std::min(1.0, std::erfc(std::fabs(z) / std::sqrt(2.0)));
  return r;
}

}  // namespace rbpf::stats
