// sensors.gnss, sensors.imu_heading, estimation.pose_assembly through BlockHarness, and their pure models.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "blocks/controller/estimation/pose_assembly.h"
#include "blocks/world/sensors/sensor_models.h"
#include "runtime/block_harness.h"

namespace trellis {
namespace {

constexpr double kPi = std::numbers::pi;

struct Stats {
  double mean = 0, std = 0;
};
Stats stats(const std::vector<double>& v) {
  double s = 0, s2 = 0;
  for (double x : v) s += x;
  const double m = s / static_cast<double>(v.size());
  for (double x : v) s2 += (x - m) * (x - m);
  return {m, std::sqrt(s2 / static_cast<double>(v.size() - 1))};
}

// ---- GNSS ----

TEST(WorldGnss, NoiseHasZeroMeanAndTheConfiguredStd) {
  BlockHarness b("sensors.gnss", "{}", {.period = 0.1, .input_widths = {}, .seed = 123});
  b.initialize();
  b.set_input("pose", {3.0, 4.0, 0.5});
  std::vector<double> ex, ey;
  double cross = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    b.step(0.1 * k, k);
    ex.push_back(b.output("position")[0] - 3.0);
    ey.push_back(b.output("position")[1] - 4.0);
    cross += ex.back() * ey.back();
    ASSERT_EQ(b.output("valid")[0], 1.0);
    ASSERT_EQ(b.output("quality")[0], 4.0);  // RTK fixed
  }
  const Stats sx = stats(ex), sy = stats(ey);
  EXPECT_NEAR(sx.mean, 0.0, 0.0006);  // 4 sigma / sqrt(n)
  EXPECT_NEAR(sy.mean, 0.0, 0.0006);
  EXPECT_NEAR(sx.std, 0.02, 0.0004);
  EXPECT_NEAR(sy.std, 0.02, 0.0004);
  EXPECT_NEAR(cross / n, 0.0, 4 * 0.02 * 0.02 / std::sqrt(n));  // x and y independent
}

TEST(WorldGnss, SameSeedSameNoiseOtherSeedOtherNoise) {
  BlockHarness a("sensors.gnss", "{}", {.period = 0.1, .input_widths = {}, .seed = 5});
  BlockHarness b("sensors.gnss", "{}", {.period = 0.1, .input_widths = {}, .seed = 5});
  BlockHarness c("sensors.gnss", "{}", {.period = 0.1, .input_widths = {}, .seed = 6});
  for (auto* h : {&a, &b, &c}) {
    h->initialize();
    h->set_input("pose", {1.0, 1.0, 0.0});
  }
  for (int k = 0; k < 50; ++k) {
    for (auto* h : {&a, &b, &c}) h->step(0.1 * k, k);
    EXPECT_EQ(a.output("position"), b.output("position"));
    EXPECT_NE(a.output("position")[0], c.output("position")[0]);
  }
}

TEST(WorldGnss, DefaultRateIs10HzAndLeverArmMovesTheAntenna) {
  BlockHarness b("sensors.gnss", "{noise_std: 0, lever_arm: [0.3, 0.1]}", {.period = 0.1, .input_widths = {}});
  const SampleTime st = b.declarations().sample_time();
  ASSERT_TRUE(st.is_periodic());
  EXPECT_EQ(st.period, Rational::make(1, 10));
  b.initialize();
  b.set_input("pose", {1.0, 2.0, kPi / 2});
  b.step(0.0);
  EXPECT_NEAR(b.output("position")[0], 1.0 - 0.1, 1e-15);
  EXPECT_NEAR(b.output("position")[1], 2.0 + 0.3, 1e-15);
  EXPECT_EQ(b.output("stamp")[0], 0.0);
  EXPECT_EQ(b.output("age")[0], 0.0);
}

TEST(WorldGnss, LatencyDelaysByWholePeriodsAndStampsTheEpoch) {
  BlockHarness b("sensors.gnss", "{noise_std: 0, latency: 0.3}", {.period = 0.1, .input_widths = {}});
  EXPECT_EQ(b.declarations().inputs()[0].feedthrough, Feedthrough::None);
  b.initialize();
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.1 * k;
    b.set_input("pose", {t, -t, 0.0});  // x = t
    b.step(t, k);
    if (k < 3) {
      EXPECT_EQ(b.output("valid")[0], 0.0) << k;  // the first epoch is still in flight
      EXPECT_EQ(b.output("quality")[0], 0.0);
      EXPECT_TRUE(std::isnan(b.output("stamp")[0]));
      EXPECT_TRUE(std::isinf(b.output("age")[0]));
    } else {
      EXPECT_EQ(b.output("valid")[0], 1.0) << k;
      EXPECT_NEAR(b.output("position")[0], 0.1 * (k - 3), 1e-12) << k;
      EXPECT_NEAR(b.output("stamp")[0], 0.1 * (k - 3), 1e-12);
      EXPECT_NEAR(b.output("age")[0], 0.3, 1e-12);
    }
  }
}

TEST(WorldGnss, OutageHoldsTheLastFixAndAgeGrows) {
  BlockHarness b("sensors.gnss", "{noise_std: 0, outages: [[1.0, 1.5]]}", {.period = 0.1, .input_widths = {}});
  b.initialize();
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.1 * k;
    b.set_input("pose", {t, 0.0, 0.0});
    b.step(t, k);
    const bool out = k >= 10 && k < 15;
    EXPECT_EQ(b.output("valid")[0], out ? 0.0 : 1.0) << k;
    EXPECT_EQ(b.output("quality")[0], out ? 0.0 : 4.0) << k;
    const double last = out ? 0.9 : t;
    EXPECT_NEAR(b.output("position")[0], last, 1e-12) << k;
    EXPECT_NEAR(b.output("stamp")[0], last, 1e-12) << k;
    EXPECT_NEAR(b.output("age")[0], t - last, 1e-12) << k;
  }
}

TEST(WorldGnss, FloatWindowsUseTheFloatNoise) {
  BlockHarness b("sensors.gnss", "{float_windows: [[0, 1.0e6]], float_noise_std: 0.1}", {.period = 0.1, .input_widths = {}, .seed = 9});
  b.initialize();
  b.set_input("pose", {0.0, 0.0, 0.0});
  std::vector<double> ex;
  for (int k = 0; k < 10000; ++k) {
    b.step(0.1 * k, k);
    EXPECT_EQ(b.output("quality")[0], 5.0);
    ex.push_back(b.output("position")[0]);
  }
  EXPECT_NEAR(stats(ex).std, 0.1, 0.003);
}

TEST(WorldGnss, NonFinitePoseIsNoFixNotACrash) {
  BlockHarness b("sensors.gnss", "{noise_std: 0}", {.period = 0.1, .input_widths = {}});
  b.initialize();
  b.set_input("pose", {2.0, 3.0, 0.0});
  b.step(0.0);
  b.set_input("pose", {std::nan(""), 3.0, 0.0});
  b.step(0.1, 1);
  EXPECT_EQ(b.output("valid")[0], 0.0);
  EXPECT_EQ(b.output("position")[0], 2.0);
  EXPECT_NEAR(b.output("age")[0], 0.1, 1e-15);
}

// ---- IMU ----

TEST(WorldImu, HeadingIsWrappedWithBias) {
  BlockHarness b("sensors.imu_heading", "{noise_std: 0, bias: 0.2}", {.period = 0.005, .input_widths = {}});
  EXPECT_EQ(b.declarations().sample_time().period, Rational::make(1, 200));
  b.initialize();
  b.set_input("pose", {0.0, 0.0, 3.0});
  b.step(0.0);
  EXPECT_NEAR(b.output("heading")[0], 3.2 - 2 * kPi, 1e-12);
  b.set_input("pose", {0.0, 0.0, -3.1});
  b.step(0.005, 1);
  EXPECT_NEAR(b.output("heading")[0], -2.9, 1e-12);
  b.set_input("pose", {0.0, 0.0, kPi - 0.2});  // exactly pi: the wrap keeps +pi
  b.step(0.010, 2);
  EXPECT_LE(b.output("heading")[0], kPi);
  EXPECT_GT(b.output("heading")[0], -kPi);
  EXPECT_EQ(b.output("stamp")[0], 0.010);
}

TEST(WorldImu, NoiseStatisticsAndWrapNearPi) {
  BlockHarness b("sensors.imu_heading", "{noise_std: 0.01}", {.period = 0.005, .input_widths = {}, .seed = 4});
  b.initialize();
  b.set_input("pose", {0.0, 0.0, kPi});  // noise pushes it across +-pi half the time
  std::vector<double> e;
  for (int k = 0; k < 20000; ++k) {
    b.step(0.005 * k, k);
    const double h = b.output("heading")[0];
    ASSERT_GT(h, -kPi);
    ASSERT_LE(h, kPi);
    e.push_back(std::remainder(h - kPi, 2 * kPi));
  }
  EXPECT_NEAR(stats(e).mean, 0.0, 0.0003);
  EXPECT_NEAR(stats(e).std, 0.01, 0.0002);
}

TEST(WorldImu, OutageAndNonFiniteHoldTheLastHeading) {
  BlockHarness b("sensors.imu_heading", "{noise_std: 0, outages: [[0.01, 0.02]]}", {.period = 0.005, .input_widths = {}});
  b.initialize();
  b.set_input("pose", {0.0, 0.0, 1.0});
  b.step(0.005, 1);
  b.set_input("pose", {0.0, 0.0, 2.0});
  b.step(0.010, 2);
  EXPECT_EQ(b.output("valid")[0], 0.0);
  EXPECT_EQ(b.output("heading")[0], 1.0);
  EXPECT_EQ(b.output("stamp")[0], 0.005);
  b.step(0.020, 4);
  EXPECT_EQ(b.output("heading")[0], 2.0);
  b.set_input("pose", {0.0, 0.0, std::numeric_limits<double>::infinity()});
  b.step(0.025, 5);
  EXPECT_EQ(b.output("valid")[0], 0.0);
  EXPECT_EQ(b.output("heading")[0], 2.0);
}

// ---- pose assembly ----

void feed(BlockHarness& b, std::vector<double> gnss, double gnss_stamp, double gnss_valid, double heading,
          double imu_stamp, double imu_valid) {
  b.set_input("gnss_position", gnss);
  b.set_input("gnss_stamp", {gnss_stamp});
  b.set_input("gnss_valid", {gnss_valid});
  b.set_input("heading", {heading});
  b.set_input("imu_stamp", {imu_stamp});
  b.set_input("imu_valid", {imu_valid});
}

TEST(WorldPoseAssembly, LeverArmIsRemovedWithTheImuHeading) {
  BlockHarness b("estimation.pose_assembly", "{lever_arm: [0.3, 0.1]}", {.period = 0.1, .input_widths = {}});
  b.initialize();
  // Antenna of a robot at (1, 2) heading +Y: (1 - 0.1, 2 + 0.3).
  feed(b, {0.9, 2.3}, 0.0, 1, kPi / 2, 0.0, 1);
  b.step(0.0);
  EXPECT_NEAR(b.output("pose")[0], 1.0, 1e-15);
  EXPECT_NEAR(b.output("pose")[1], 2.0, 1e-15);
  EXPECT_NEAR(b.output("pose")[2], kPi / 2, 1e-15);
  EXPECT_EQ(b.output("stale")[0], 0.0);
  // Round trip with the GNSS model for random poses.
  const Eigen::Vector2d lever(0.45, -0.2);
  for (int i = 0; i < 100; ++i) {
    const laws::Pose2 p{0.3 * i - 10, 5 - 0.1 * i, -3.1 + 0.062 * i};
    const laws::Pose2 q = laws::assemble_pose(laws::antenna_position(p, lever), p.psi, 0.0, lever);
    EXPECT_NEAR(q.x, p.x, 1e-12);
    EXPECT_NEAR(q.y, p.y, 1e-12);
    EXPECT_NEAR(q.psi, p.psi, 1e-15);
  }
}

TEST(WorldPoseAssembly, HeadingOffsetIsAddedAndWrapped) {
  BlockHarness b("estimation.pose_assembly", "{heading_offset: 0.5}", {.period = 0.1, .input_widths = {}});
  b.initialize();
  feed(b, {0.0, 0.0}, 0.0, 1, 3.0, 0.0, 1);
  b.step(0.0);
  EXPECT_NEAR(b.output("pose")[2], 3.5 - 2 * kPi, 1e-12);
}

TEST(WorldPoseAssembly, StaleWhenGnssIsOlderThanItsDeadline) {
  BlockHarness b("estimation.pose_assembly", "{gnss_deadline: 0.25, imu_deadline: 0.05}", {.period = 0.1, .input_widths = {}});
  b.initialize();
  EXPECT_EQ(b.output("stale")[0], 1.0);
  // GNSS delivers at t = 0 then stops (its stamp stays 0); the IMU keeps delivering.
  for (int k = 0; k <= 3; ++k) {
    const double t = 0.1 * k;
    feed(b, {1.0, 1.0}, 0.0, 1, 0.1, t, 1);
    b.step(t, k);
    EXPECT_NEAR(b.output("gnss_age")[0], t, 1e-15);
    EXPECT_EQ(b.output("imu_age")[0], 0.0);
    EXPECT_EQ(b.output("stale")[0], k == 3 ? 1.0 : 0.0) << "t = " << t;  // 0.3 > 0.25
  }
  // A new fix: fresh again, and the pose moves.
  feed(b, {2.0, 1.0}, 0.4, 1, 0.1, 0.4, 1);
  b.step(0.4, 4);
  EXPECT_EQ(b.output("stale")[0], 0.0);
  EXPECT_EQ(b.output("pose")[0], 2.0);
}

TEST(WorldPoseAssembly, InvalidImuSamplesAreIgnoredAndGoStale) {
  BlockHarness b("estimation.pose_assembly", "{imu_deadline: 0.05}", {.period = 0.1, .input_widths = {}});
  b.initialize();
  feed(b, {0.0, 0.0}, 0.0, 1, 0.7, 0.0, 1);
  b.step(0.0);
  EXPECT_EQ(b.output("stale")[0], 0.0);
  feed(b, {0.0, 0.0}, 0.1, 1, -2.0, 0.1, 0);  // the IMU says: not valid
  b.step(0.1, 1);
  EXPECT_EQ(b.output("pose")[2], 0.7);  // held
  EXPECT_NEAR(b.output("imu_age")[0], 0.1, 1e-15);
  EXPECT_EQ(b.output("stale")[0], 1.0);
}

TEST(WorldPoseAssembly, OlderStampsAndNonFiniteValuesAreRejected) {
  BlockHarness b("estimation.pose_assembly", "{}", {.period = 0.1, .input_widths = {}});
  b.initialize();
  feed(b, {5.0, 5.0}, 0.5, 1, 0.0, 0.5, 1);
  b.step(0.5, 5);
  feed(b, {9.0, 9.0}, 0.3, 1, 1.0, 0.3, 1);  // out of order: older than the held samples
  b.step(0.6, 6);
  EXPECT_EQ(b.output("pose")[0], 5.0);
  EXPECT_EQ(b.output("pose")[2], 0.0);
  feed(b, {std::nan(""), 9.0}, 0.6, 1, std::nan(""), 0.6, 1);
  b.step(0.6, 6);
  EXPECT_EQ(b.output("pose")[0], 5.0);
  EXPECT_EQ(b.output("pose")[2], 0.0);
  feed(b, {6.0, 5.0}, std::numeric_limits<double>::infinity(), 1, 0.0, 0.6, 1);
  b.step(0.7, 7);
  EXPECT_EQ(b.output("pose")[0], 5.0);
}

TEST(WorldPoseAssembly, InitialPoseUntilBothSourcesDelivered) {
  BlockHarness b("estimation.pose_assembly", "{initial_pose: [1, 2, 3]}", {.period = 0.1, .input_widths = {}});
  b.initialize();
  feed(b, {7.0, 7.0}, 0.0, 1, 0.0, std::nan(""), 0);  // no IMU yet
  b.step(0.0);
  EXPECT_EQ(b.output("pose")[0], 1.0);
  EXPECT_EQ(b.output("pose")[2], 3.0);
  EXPECT_EQ(b.output("stale")[0], 1.0);
  EXPECT_TRUE(std::isinf(b.output("imu_age")[0]));
  EXPECT_EQ(b.output("gnss_age")[0], 0.0);
}

TEST(WorldPoseAssembly, StalenessLogicIsExplicit) {
  // The verdict itself, case by case.
  EXPECT_FALSE(laws::pose_is_stale(0.25, 0.25, 0.05, 0.05));  // at the deadline: still fresh
  EXPECT_TRUE(laws::pose_is_stale(0.2501, 0.25, 0.0, 0.05));
  EXPECT_TRUE(laws::pose_is_stale(0.0, 0.25, 0.051, 0.05));
  EXPECT_TRUE(laws::pose_is_stale(std::numeric_limits<double>::infinity(), 0.25, 0.0, 0.05));
  EXPECT_TRUE(laws::pose_is_stale(std::nan(""), 0.25, 0.0, 0.05));
  EXPECT_FALSE(laws::pose_is_stale(-0.01, 0.25, 0.0, 0.05));  // a stamp slightly in the future
  laws::HeldSource held{true, 1.0};
  EXPECT_TRUE(laws::accepts_sample(held, true, true, 1.0));    // the same sample again
  EXPECT_FALSE(laws::accepts_sample(held, true, true, 0.9));   // older
  EXPECT_FALSE(laws::accepts_sample(held, false, true, 2.0));  // flagged invalid
  EXPECT_FALSE(laws::accepts_sample(held, true, false, 2.0));  // non-finite values
  EXPECT_TRUE(laws::accepts_sample({}, true, true, -5.0));     // the first one
}

}  // namespace
}  // namespace trellis
