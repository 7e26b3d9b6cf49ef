#include "stats/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace rbpf::stats {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Quantile, Definition7KnownValues) {
  // numpy.quantile([1, 2, 3, 4], [0.25, 0.5, 0.75]) = [1.75, 2.5, 3.25]
  EXPECT_DOUBLE_EQ(Quantile({4, 1, 3, 2}, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(Quantile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile({4, 1, 3, 2}, 0.75), 3.25);
  EXPECT_DOUBLE_EQ(Quantile({7}, 0.25), 7.0);
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4, 5}, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4, 5}, 1.0), 5.0);
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
}

TEST(Quantile, NaNDroppedInfinitySortsLast) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_DOUBLE_EQ(Quantile({nan, 3, 1, nan, 2}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(Quantile({1, 2, kInf}, 0.5), 2.0);
  EXPECT_TRUE(std::isinf(Quantile({1, 2, kInf}, 0.75)));
  EXPECT_TRUE(std::isinf(Quantile({1, kInf, kInf}, 0.5)));
  const Spread s = SpreadOf({nan, 10, 20, 30, 40});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.median, 25.0);
  EXPECT_DOUBLE_EQ(s.q1, 17.5);
  EXPECT_DOUBLE_EQ(s.q3, 32.5);
}

TEST(Wilcoxon, ScipyDocumentationExample) {
  // scipy.stats.wilcoxon docs (Fisher's paired corn heights): statistic 24, p 0.041259765625.
  const WilcoxonResult r =
      WilcoxonSignedRank({6, 8, 14, 16, 23, 24, 28, 29, 41, -48, 49, 56, 60, -67, 75});
  EXPECT_EQ(r.n, 15u);
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.w_minus, 24.0);
  EXPECT_DOUBLE_EQ(r.w_plus, 120.0 - 24.0);
  EXPECT_DOUBLE_EQ(r.p, 0.041259765625);
}

TEST(Wilcoxon, HollanderWolfeDepressionExample) {
  // Hollander & Wolfe (1973), p. 29: R's wilcox.test(x, y, paired = TRUE) gives V = 40,
  // p-value = 0.03906 (exact: 2 * 10 / 512).
  const double x[] = {1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const double y[] = {0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  std::vector<double> d;
  for (int i = 0; i < 9; ++i) d.push_back(x[i] - y[i]);
  const WilcoxonResult r = WilcoxonSignedRank(d);
  EXPECT_DOUBLE_EQ(r.w_plus, 40.0);
  EXPECT_DOUBLE_EQ(r.p, 20.0 / 512.0);
}

TEST(Wilcoxon, ClosedFormsAndDegenerateInputs) {
  // All ten differences positive: only one of 2^10 sign patterns is as extreme on each side.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRank({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}).p, 2.0 / 1024.0);
  EXPECT_DOUBLE_EQ(WilcoxonSignedRank({-1, -2, -3, -4, -5, -6, -7, -8, -9, -10}).p, 2.0 / 1024.0);
  // Zeros are dropped; one difference: p = 1.
  const WilcoxonResult one = WilcoxonSignedRank({0, 0, 3});
  EXPECT_EQ(one.n, 1u);
  EXPECT_DOUBLE_EQ(one.p, 1.0);
  EXPECT_TRUE(std::isnan(WilcoxonSignedRank({0, 0}).p));
  EXPECT_TRUE(std::isnan(WilcoxonSignedRank({}).p));
  // Non-finite differences (a milestone not reached) are not pairs.
  EXPECT_EQ(WilcoxonSignedRank({1, kInf, 2}).n, 2u);
}

// Brute force: the null distribution of W+ by enumerating all 2^n sign patterns of the ranks.
double BruteForceP(const std::vector<double>& ranks, double w_plus) {
  const size_t n = ranks.size();
  double below = 0, above = 0;
  for (unsigned long mask = 0; mask < (1ul << n); ++mask) {
    double w = 0;
    for (size_t i = 0; i < n; ++i)
      if (mask & (1ul << i)) w += ranks[i];
    if (w <= w_plus + 1e-9) below += 1;
    if (w >= w_plus - 1e-9) above += 1;
  }
  return std::min(1.0, 2.0 * std::min(below, above) / static_cast<double>(1ul << n));
}

TEST(Wilcoxon, ExactDistributionMatchesEnumeration) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.3, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const size_t n = 3 + trial % 12;
    std::vector<double> d;
    for (size_t i = 0; i < n; ++i) d.push_back(g(rng));
    const WilcoxonResult r = WilcoxonSignedRank(d);
    ASSERT_TRUE(r.exact);
    std::vector<double> ranks;
    for (size_t i = 1; i <= n; ++i) ranks.push_back(static_cast<double>(i));
    EXPECT_NEAR(r.p, BruteForceP(ranks, r.w_plus), 1e-12) << "n " << n;
    EXPECT_DOUBLE_EQ(r.w_plus + r.w_minus, static_cast<double>(n * (n + 1) / 2));
  }
}

TEST(Wilcoxon, TiesUseTheNormalApproximationWithTheExactNullVariance) {
  // With mid-ranks r_i the null variance of W+ is sum r_i^2 / 4, which the tie-corrected formula
  // must reproduce; the p-value is then the normal tail of (W+ - E) / sd.
  const std::vector<double> d = {1, 1, -1, 2, 2, 3, -4, 4, 4, 4, 5, 6, -6, 7, 8, 9};
  const WilcoxonResult r = WilcoxonSignedRank(d);
  EXPECT_FALSE(r.exact);
  // Mid-ranks of |d|: 1,1,1 -> 2; 2,2 -> 4.5; 3 -> 6; 4 x4 -> 8.5; 5 -> 11; 6 x2 -> 12.5; ...
  const std::vector<double> ranks = {2,   2,   2,  4.5,  4.5,  6,  8.5, 8.5,
                                     8.5, 8.5, 11, 12.5, 12.5, 14, 15,  16};
  double var = 0, w_plus = 0;
  for (size_t i = 0; i < d.size(); ++i) {
    var += ranks[i] * ranks[i] / 4.0;
    if (d[i] > 0) w_plus += ranks[i];
  }
  EXPECT_DOUBLE_EQ(r.w_plus, w_plus);
  const double z = (w_plus - 16.0 * 17.0 / 4.0) / std::sqrt(var);
  EXPECT_NEAR(r.p, std::erfc(std::fabs(z) / std::sqrt(2.0)), 1e-12);
  // ... and close to the exact permutation p-value.
  EXPECT_NEAR(r.p, BruteForceP(ranks, w_plus), 0.01);
}

// Spearman's rho against values computed by hand (and scipy.stats.spearmanr).
TEST(Spearman, MatchesKnownValues) {
  EXPECT_NEAR(SpearmanCorrelation({{1, 2}, {2, 4}, {3, 9}, {4, 16}}), 1.0, 1e-12);
  EXPECT_NEAR(SpearmanCorrelation({{1, 4}, {2, 3}, {3, 2}, {4, 1}}), -1.0, 1e-12);
  // x = 1..5, y = 2 1 4 3 5: d^2 = 1+1+1+1+0 = 4, rho = 1 - 6*4/(5*24) = 0.8.
  EXPECT_NEAR(SpearmanCorrelation({{1, 2}, {2, 1}, {3, 4}, {4, 3}, {5, 5}}), 0.8, 1e-12);
  // Ties: x = 1 2 2 3, y = 1 3 2 4 -> spearmanr = 0.9486832980505138.
  EXPECT_NEAR(SpearmanCorrelation({{1, 1}, {2, 3}, {2, 2}, {3, 4}}), 0.9486832980505138, 1e-12);
  EXPECT_TRUE(std::isnan(SpearmanCorrelation({{1, 1}, {2, 2}})));
}

}  // namespace
}  // namespace rbpf::stats
