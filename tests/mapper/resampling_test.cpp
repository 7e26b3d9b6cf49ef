#include "mapper/resampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace rbpf::mapper {
namespace {

TEST(Resampling, NeffClosedForms) {
  EXPECT_DOUBLE_EQ(EffectiveSampleSize(std::vector<double>(30, 1.0 / 30)), 30.0);
  std::vector<double> one_hot(10, 0.0);
  one_hot[3] = 1.0;
  EXPECT_DOUBLE_EQ(EffectiveSampleSize(one_hot), 1.0);
  EXPECT_NEAR(EffectiveSampleSize({0.5, 0.25, 0.25}), 1.0 / (0.25 + 0.0625 + 0.0625), 1e-12);
}

TEST(Resampling, NormalizeLogWeightsIsStable) {
  const auto w = NormalizeLogWeights({-1000.0, -1000.0 + std::log(3.0)});
  EXPECT_NEAR(w[0], 0.25, 1e-12);
  EXPECT_NEAR(w[1], 0.75, 1e-12);
}

TEST(Resampling, LowVarianceCountsAreFloorOrCeil) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 40;
    std::vector<double> lw(static_cast<size_t>(n));
    for (double& x : lw) x = 5.0 * u(rng);
    const auto w = NormalizeLogWeights(lw);
    const auto pick = LowVarianceResample(w, u(rng));
    ASSERT_EQ(pick.size(), w.size());
    std::vector<int> count(w.size(), 0);
    for (int i : pick) ++count[static_cast<size_t>(i)];
    for (size_t i = 0; i < w.size(); ++i) {
      const double expected = n * w[i];
      EXPECT_GE(count[i], std::floor(expected - 1e-9));
      EXPECT_LE(count[i], std::ceil(expected + 1e-9));
    }
  }
}

TEST(Resampling, EqualWeightsKeepEveryParticle) {
  const auto pick = LowVarianceResample(std::vector<double>(8, 0.125), 0.5);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(pick[static_cast<size_t>(i)], i);
}

}  // namespace
}  // namespace rbpf::mapper
