// world.disturbance: the bound (10) over 10^5 samples, determinism per seed, smoothness.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "blocks/world/disturbance/disturbance.h"
#include "runtime/block_harness.h"
#include "runtime/diagnostics.h"

namespace trellis {
namespace {

using laws::BoundedDisturbance;
using laws::DisturbanceParams;

TEST(WorldDisturbance, BoundNeverExceededOver1e5Samples) {
  for (const int m : {1, 2, 4, 16}) {
    DisturbanceParams p;
    p.C_d = 0.1;
    p.surge_share = 0.3;
    p.components = m;
    const BoundedDisturbance d(p, 7);
    double peak2 = 0.0, peak_x = 0.0, peak_psi = 0.0;
    for (int k = 0; k < 100000; ++k) {
      const auto v = d.at(0.01 * k);
      peak2 = std::max(peak2, v[0] * v[0] + v[1] * v[1]);
      peak_x = std::max(peak_x, std::abs(v[0]));
      peak_psi = std::max(peak_psi, std::abs(v[1]));
    }
    EXPECT_LE(peak2, p.C_d * (1 + 1e-14)) << "M = " << m;
    EXPECT_LE(peak_x, std::sqrt(0.3 * 0.1));
    EXPECT_LE(peak_psi, std::sqrt(0.7 * 0.1));
    // Not trivially small: with one sine per channel each channel reaches its bound.
    if (m == 1) {
      EXPECT_GT(peak_x, 0.999 * std::sqrt(0.3 * 0.1));
      EXPECT_GT(peak_psi, 0.999 * std::sqrt(0.7 * 0.1));
    } else {
      EXPECT_GT(peak2, 0.1 * p.C_d);
    }
  }
}

TEST(WorldDisturbance, SameSeedSameSignalOtherSeedOtherSignal) {
  const DisturbanceParams p;
  const BoundedDisturbance a(p, 1), b(p, 1), c(p, 2);
  int differ = 0;
  for (int k = 0; k < 1000; ++k) {
    const double t = 0.1 * k;
    EXPECT_EQ(a.at(t), b.at(t));
    differ += a.at(t) != c.at(t);
  }
  EXPECT_GT(differ, 990);
  EXPECT_NE(a.phases(0), c.phases(0));
  // Surge and yaw channels are drawn from different streams.
  EXPECT_NE(a.phases(0), a.phases(1));
}

TEST(WorldDisturbance, SmoothWithTheDocumentedDerivativeBoundAndBand) {
  DisturbanceParams p;
  p.min_frequency = 0.05;
  p.max_frequency = 0.4;
  const BoundedDisturbance d(p, 3);
  for (int c = 0; c < 2; ++c) {
    for (const double f : d.frequencies(c)) {
      EXPECT_GE(f, 0.05);
      EXPECT_LE(f, 0.4);
    }
  }
  const double h = 1e-4;
  for (int k = 0; k < 5000; ++k) {
    const double t = 0.037 * k;
    const auto lo = d.at(t - h), hi = d.at(t + h);
    for (int c = 0; c < 2; ++c) {
      const double rate = (hi[c] - lo[c]) / (2 * h);
      EXPECT_LE(std::abs(rate), 2 * std::numbers::pi * 0.4 * d.amplitude(c) * (1 + 1e-6));
    }
  }
}

TEST(WorldDisturbance, ZeroBoundIsZeroAndNonFiniteTimeIsSafe) {
  DisturbanceParams p;
  p.C_d = 0.0;
  const BoundedDisturbance d(p, 1);
  EXPECT_EQ(d.at(12.3)[0], 0.0);
  EXPECT_EQ(d.at(12.3)[1], 0.0);
  const BoundedDisturbance e(DisturbanceParams{}, 1);
  EXPECT_EQ(e.at(std::numeric_limits<double>::quiet_NaN())[0], 0.0);
  EXPECT_EQ(e.at(std::numeric_limits<double>::infinity())[1], 0.0);
}

TEST(WorldDisturbance, BlockUsesItsSeedAndIsContinuous) {
  const std::string params = "{C_d: 0.04, surge_share: 1.0}";
  BlockHarness a("world.disturbance", params, {.input_widths = {}, .seed = 10});
  BlockHarness b("world.disturbance", params, {.input_widths = {}, .seed = 10});
  BlockHarness c("world.disturbance", params, {.input_widths = {}, .seed = 11});
  EXPECT_EQ(a.declarations().sample_time().kind, SampleTime::Kind::Continuous);
  a.initialize();
  b.initialize();
  c.initialize();
  for (const double t : {0.0, 1.5, 30.0}) {
    a.step(t);
    b.step(t);
    c.step(t);
    EXPECT_EQ(a.output("d")[0], b.output("d")[0]);
    EXPECT_NE(a.output("d")[0], c.output("d")[0]);
    EXPECT_LE(std::abs(a.output("d")[0]), 0.2);
    EXPECT_EQ(a.output("d")[1], 0.0);  // all of C_d in the surge channel
  }
}

TEST(WorldDisturbance, RejectsInvertedBand) {
  try {
    BlockHarness b("world.disturbance", "{min_frequency: 1.0, max_frequency: 0.5}");
    FAIL();
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("max_frequency"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace trellis
