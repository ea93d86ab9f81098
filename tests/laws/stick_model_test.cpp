// Force-feedback side stick model (Sec. IV-C, Table IV).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "blocks/world/hmi/force_feedback_stick.h"

namespace trellis::laws {
namespace {

StickAxisState rk4(const StickAxisState& s, double target, const OperatorHand& hand, const StickAxisParams& p,
                   double dt) {
  auto add = [](const StickAxisState& a, const StickAxisState& b, double k) {
    return StickAxisState{a.q + k * b.q, a.dq + k * b.dq};
  };
  const StickAxisState k1 = stick_axis_derivative(s, target, hand, p);
  const StickAxisState k2 = stick_axis_derivative(add(s, k1, dt / 2), target, hand, p);
  const StickAxisState k3 = stick_axis_derivative(add(s, k2, dt / 2), target, hand, p);
  const StickAxisState k4 = stick_axis_derivative(add(s, k3, dt), target, hand, p);
  return StickAxisState{s.q + dt / 6 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q),
                        s.dq + dt / 6 * (k1.dq + 2 * k2.dq + 2 * k3.dq + k4.dq)};
}

TEST(StickModelLaw, ReleasedStickConvergesToTarget) {
  const StickAxisParams p;
  for (double target : {-0.8, 0.0, 0.47, 1.0}) {
    StickAxisState s{-0.3, 0.0};
    double peak = -1.0;
    for (int k = 0; k < 1000; ++k) {  // 1 s at 1 kHz
      s = rk4(s, target, OperatorHand{}, p, 1e-3);
      peak = std::max(peak, stick_axis_position(s));
      ASSERT_LE(std::abs(stick_axis_position(s)), 1.0);
    }
    EXPECT_NEAR(stick_axis_position(s), target, 1e-3) << target;
    EXPECT_LE(peak, 1.0);
  }
}

// A firm hand at rest holds the stick near rest against the feedback pulling to 0.97 (the lambda-bounded
// automatic surge mapped by (34)): offset k_f / (k_f + k_h) * 0.97 = 0.046.
TEST(StickModelLaw, HoldingHandKeepsStickAgainstSpring) {
  const StickAxisParams p;
  const OperatorHand hand{1.0, 0.0};
  StickAxisState s{0.97, 0.0};
  for (int k = 0; k < 1000; ++k) {
    s = rk4(s, 0.97, hand, p, 1e-3);
  }
  const double eq = stick_axis_equilibrium(0.97, hand, p);
  EXPECT_NEAR(eq, 0.97 * 1000.0 / 21000.0, 1e-12);
  EXPECT_NEAR(stick_axis_position(s), eq, 1e-4);
  EXPECT_LT(std::abs(stick_axis_position(s)), 0.05);
  const StickAxisState at_eq = stick_axis_derivative(StickAxisState{eq, 0.0}, 0.97, hand, p);
  EXPECT_NEAR(at_eq.dq, 0.0, 1e-9);
}

TEST(StickModelLaw, EndStopsLimitTheMeasuredPosition) {
  const StickAxisParams p;
  StickAxisState s{0.9, 20.0};  // flicked toward the stop at 20 /s
  double peak_q = 0.0;
  for (int k = 0; k < 20000; ++k) {  // 1 s at 20 kHz (the stop is stiff)
    s = rk4(s, 1.0, OperatorHand{}, p, 5e-5);
    peak_q = std::max(peak_q, s.q);
    ASSERT_LE(stick_axis_position(s), 1.0);
  }
  EXPECT_LT(peak_q, 1.07);  // the stop lets the internal deflection pass 1 only a little
  EXPECT_NEAR(stick_axis_position(s), 1.0, 1e-3);
}

TEST(StickModelLaw, NaturalFrequencyOfTableIVStiffness) {
  // Released, lightly damped: the first peak of a small step comes at half the damped period 2 pi / (omega_n sqrt(1 - zeta^2)).
  StickAxisParams p;
  p.damping_ratio = 0.05;
  StickAxisState s{0.0, 0.0};
  double t_first_peak = -1;
  double prev = 0.0;
  bool rising = true;
  for (int k = 1; k < 20000 && t_first_peak < 0; ++k) {
    s = rk4(s, 0.1, OperatorHand{}, p, 1e-5);
    if (rising && s.q < prev) {
      t_first_peak = (k - 1) * 1e-5;
      rising = false;
    }
    prev = s.q;
  }
  const double wd = std::sqrt(1000.0) * std::sqrt(1 - 0.05 * 0.05);
  EXPECT_NEAR(t_first_peak, std::numbers::pi / wd, 2e-5);
}

}  // namespace
}  // namespace trellis::laws
