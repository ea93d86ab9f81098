// The counter-based generator of blocks/world/sensors/noise.h: platform-independent bits, uniform and normal
// statistics, stream independence.

#include <gtest/gtest.h>

#include <cmath>

#include "blocks/world/sensors/noise.h"

namespace trellis::laws {
namespace {

TEST(WorldNoise, BitsAreTheSplitMix64Sequence) {
  // SplitMix64 with state 0 starts 0xe220a8397b1dcdaf, 0x6e789e6aa1b965f4 (the reference implementation).
  EXPECT_EQ(mix64(0 + kGoldenGamma), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(mix64(0 + 2 * kGoldenGamma), 0x6e789e6aa1b965f4ULL);
  SplitMix64 rng(42, 7);
  for (std::uint64_t k = 0; k < 100; ++k) EXPECT_EQ(rng.next(), random_bits(42, 7, k));
}

TEST(WorldNoise, FixedValuesDoNotChangeAcrossPlatforms) {
  // Integer-only: these constants hold on every platform. If they change, every seeded log changes.
  EXPECT_EQ(random_bits(1, 0, 0), mix64(stream_key(1, 0) + kGoldenGamma));
  EXPECT_EQ(uniform01(1, 0, 0), static_cast<double>(random_bits(1, 0, 0) >> 11) * 0x1.0p-53);
  static_assert(random_bits(3, 1, 5) == mix64(mix64(3 ^ mix64(1 + kGoldenGamma)) + 6 * kGoldenGamma));
}

TEST(WorldNoise, UniformAndNormalStatistics) {
  const int n = 200000;
  double su = 0, su2 = 0, sz = 0, sz2 = 0, sz4 = 0;
  double umin = 1, umax = 0;
  for (int k = 0; k < n; ++k) {
    const double u = uniform01(11, 3, static_cast<std::uint64_t>(k));
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    su += u;
    su2 += u * u;
    const double z = standard_normal(11, 4, static_cast<std::uint64_t>(k));
    ASSERT_TRUE(std::isfinite(z));
    sz += z;
    sz2 += z * z;
    sz4 += z * z * z * z;
  }
  EXPECT_GE(umin, 0.0);
  EXPECT_LT(umax, 1.0);
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(su2 / n - 0.25, 1.0 / 12.0, 0.002);
  EXPECT_NEAR(sz / n, 0.0, 0.01);
  EXPECT_NEAR(sz2 / n, 1.0, 0.01);
  EXPECT_NEAR(sz4 / n, 3.0, 0.1);  // kurtosis of a normal
}

TEST(WorldNoise, StreamsAndSeedsAreUnrelated) {
  // Correlation between streams 0 and 1 of one seed, and between seeds 1 and 2, is ~ 0.
  const int n = 100000;
  double c_stream = 0, c_seed = 0;
  int equal = 0;
  for (int k = 0; k < n; ++k) {
    const auto kk = static_cast<std::uint64_t>(k);
    c_stream += standard_normal(5, 0, kk) * standard_normal(5, 1, kk);
    c_seed += standard_normal(1, 0, kk) * standard_normal(2, 0, kk);
    equal += random_bits(1, 0, kk) == random_bits(2, 0, kk);
  }
  EXPECT_NEAR(c_stream / n, 0.0, 0.015);
  EXPECT_NEAR(c_seed / n, 0.0, 0.015);
  EXPECT_EQ(equal, 0);
}

}  // namespace
}  // namespace trellis::laws
