// Eqs. (34)-(35) joystick mapping; Eqs. (36)-(41) human command, intent and exponential blend (open point 4).
#include <gtest/gtest.h>

#include <cmath>

#include "blocks/world/hmi/force_feedback_stick.h"
#include "blocks/controller/shared/joystick_map.h"
#include "blocks/controller/shared/blend.h"
#include "test_util.h"

namespace trellis::laws {
namespace {

using testing::Rng;

constexpr HumanInputMode kAllModes[] = {HumanInputMode::stick_velocity, HumanInputMode::stick_velocity_human_gains,
                                        HumanInputMode::printed_error};

TEST(JoystickMapLaw, MapsAndClamps) {
  const JoystickMapParams p;  // Table IV: 1.5 m/s, 2 rad/s
  const MappedCommand m = map_to_joystick(VelocityCommand{0.75, -1.0}, p);
  EXPECT_DOUBLE_EQ(m.target.pitch, 0.5);
  EXPECT_DOUBLE_EQ(m.target.roll, -0.5);
  EXPECT_FALSE(m.saturated);
  const MappedCommand s = map_to_joystick(VelocityCommand{3.0, -5.0}, p);
  EXPECT_EQ(s.target.pitch, 1.0);
  EXPECT_EQ(s.target.roll, -1.0);
  EXPECT_TRUE(s.saturated);
  JoystickMapParams raw = p;
  raw.clamp = false;
  const MappedCommand r = map_to_joystick(VelocityCommand{3.0, -5.0}, raw);
  EXPECT_DOUBLE_EQ(r.target.pitch, 2.0);
  EXPECT_DOUBLE_EQ(r.target.roll, -2.5);
  const VelocityCommand back = stick_to_velocity(m.target, p);
  EXPECT_DOUBLE_EQ(back.u, 0.75);
  EXPECT_DOUBLE_EQ(back.r, -1.0);
}

// Why (34)-(35) clamp by default: the stick cannot go past +-1, so an unclamped target beyond the range leaves
// a gap u_m - u_joy that the blend reads as human intent although nobody touches the stick.
TEST(JoystickMapLaw, ClampAvoidsSpuriousIntentAtStickLimit) {
  const VelocityCommand u_a{1.95, 0.0};  // 1.3 x full pitch
  const HumanInputParams hp;
  for (bool clamp : {true, false}) {
    JoystickMapParams map;
    map.clamp = clamp;
    const StickPosition target = map_to_joystick(u_a, map).target;
    // The released stick model driven toward the target settles against the end stop (measured <= 1).
    StickAxisState s{0.0, 0.0};
    for (int k = 0; k < 40000; ++k) {  // 2 s, explicit Euler at 20 kHz (enough here)
      const StickAxisState d = stick_axis_derivative(s, target.pitch, OperatorHand{}, StickAxisParams{});
      s = StickAxisState{s.q + 5e-5 * d.q, s.dq + 5e-5 * d.dq};
    }
    const StickPosition stick{stick_axis_position(s), 0.0};
    const SharedControlOutput out = shared_control(u_a, target, stick, hp, map);
    if (clamp) {
      EXPECT_NEAR(out.u.u, u_a.u, 1e-3);
      EXPECT_LT(out.intent.V_hx, 1e-6);
    } else {
      EXPECT_GT(out.intent.V_hx, 0.1);  // spurious intent
      EXPECT_LT(out.u.u, u_a.u - 0.05);
    }
  }
}

// No human: the stick sits where the feedback puts it (u_joy = u_m), so V_h = 0 and u = u_a exactly, in every
// mode, also when u_a is beyond the stick's range (the clamped target is still reached exactly).
TEST(BlendLaw, NoHumanGivesAutomaticInputExactly) {
  Rng rng(31);
  const JoystickMapParams map;
  for (HumanInputMode mode : kAllModes) {
    HumanInputParams hp;
    hp.mode = mode;
    for (int i = 0; i < 2000; ++i) {
      const VelocityCommand u_a{rng.uniform(-3, 3), rng.uniform(-4, 4)};
      const StickPosition target = map_to_joystick(u_a, map).target;
      const SharedControlOutput out = shared_control(u_a, target, target, hp, map);
      ASSERT_EQ(out.u.u, u_a.u);
      ASSERT_EQ(out.u.r, u_a.r);
      ASSERT_EQ(out.intent.V_hx, 0.0);
      ASSERT_EQ(out.weights.K_hx, 0.0);
    }
  }
}

// Large intent: u -> u_h. Stick held at the opposite end: V = k_s * 4 / 2 = 10, K_c = e^-10.
TEST(BlendLaw, LargeIntentGivesHumanInput) {
  const JoystickMapParams map;
  const HumanInputParams hp;
  const VelocityCommand u_a{1.5, 2.0};
  const StickPosition target = map_to_joystick(u_a, map).target;  // (1, 1)
  const StickPosition stick{-1.0, -1.0};
  const SharedControlOutput out = shared_control(u_a, target, stick, hp, map);
  EXPECT_DOUBLE_EQ(out.intent.V_hx, 10.0);
  EXPECT_DOUBLE_EQ(out.u_h.u, -1.5);
  EXPECT_DOUBLE_EQ(out.u_h.r, -2.0);
  EXPECT_NEAR(out.u.u, out.u_h.u, 1e-4 * std::abs(u_a.u - out.u_h.u));
  EXPECT_NEAR(out.u.r, out.u_h.r, 1e-4 * std::abs(u_a.r - out.u_h.r));
  EXPECT_NEAR(out.weights.K_hx + out.weights.K_cx, 1.0, 1e-15);
}

// u is continuous (Lipschitz) in the stick position in every mode: sweep each axis across [-1, 1].
TEST(BlendLaw, ContinuousInStickPosition) {
  const JoystickMapParams map;
  const VelocityCommand u_a{0.9, -0.4};
  const StickPosition target = map_to_joystick(u_a, map).target;
  for (HumanInputMode mode : kAllModes) {
    HumanInputParams hp;
    hp.mode = mode;
    const double step = 1e-4;
    double prev_u = 0, prev_r = 0;
    for (int k = 0; k <= 20000; ++k) {
      const double q = -1.0 + step * k;
      const SharedControlOutput out = shared_control(u_a, target, StickPosition{q, q}, hp, map);
      if (k > 0) {
        ASSERT_LT(std::abs(out.u.u - prev_u), 20 * step) << static_cast<int>(mode);  // |du/dq| < 20 m/s
        ASSERT_LT(std::abs(out.u.r - prev_r), 20 * step);
      }
      prev_u = out.u.u;
      prev_r = out.u.r;
    }
  }
}

// Open point 4. The operator holds the stick at rest (u_joy = 0) while u_a asks to move.
// Chosen mode: u_h = 0, so u = e^{-V_hx} u_a, which falls as the automatic input (and so the intent) grows:
// with the robot held and the reference receding, u_a rises to the lambda bound u_d + k_x sqrt(2c) = 1.46 m/s
// (Table III) and u drops to 0.14 m/s. The printed (36) gives u_h = k_hx u_m > 0: the robot drives on at
// > 2/3 of u_a, faster than u_d when held (1.02 m/s). The held robot does not stop under (36) as printed.
TEST(BlendLaw, StickHeldAtRestStopsTheRobotOnlyWithTheChosenMode) {
  const JoystickMapParams map;
  HumanInputParams chosen;
  HumanInputParams printed;
  printed.mode = HumanInputMode::printed_error;
  const double u_bound = 0.7 + 0.6 * std::sqrt(2 * 0.8);
  const StickPosition rest{0.0, 0.0};
  for (double ua : {0.2, 0.7, 1.0, u_bound}) {
    const VelocityCommand u_a{ua, 0.0};
    const StickPosition target = map_to_joystick(u_a, map).target;
    const SharedControlOutput c = shared_control(u_a, target, rest, chosen, map);
    const SharedControlOutput p = shared_control(u_a, target, rest, printed, map);
    EXPECT_EQ(c.u_h.u, 0.0);
    EXPECT_DOUBLE_EQ(c.u.u, std::exp(-c.intent.V_hx) * ua);
    EXPECT_GT(p.u.u, c.u.u);
    EXPECT_GE(p.u.u, (printed.k_hx / map.k_jx) * ua * (1 - 1e-12));  // printed: at least 2/3 of u_a
  }
  const VelocityCommand held{u_bound, 0.0};
  const StickPosition target = map_to_joystick(held, map).target;
  const double u_chosen = shared_control(held, target, rest, chosen, map).u.u;
  const double u_printed = shared_control(held, target, rest, printed, map).u.u;
  EXPECT_LT(u_chosen, 0.15);
  EXPECT_GT(u_printed, 1.0);  // faster than u_d = 0.7 m/s although the operator holds the stick at rest
}

// Open point 4, steering: the CBF turns left (r_a > 0, r_m > 0) and the operator rolls the stick right.
// Chosen mode: the robot turns right as the operator asks. Printed (36): r_h = k_hpsi (r_m - r_joy) > 0, the
// harder the operator pushes right the harder the robot turns left.
TEST(BlendLaw, OperatorCanOverrideTheTurnSide) {
  const JoystickMapParams map;
  HumanInputParams chosen;
  HumanInputParams printed;
  printed.mode = HumanInputMode::printed_error;
  const VelocityCommand u_a{0.5, 0.6};
  const StickPosition target = map_to_joystick(u_a, map).target;
  const StickPosition right{target.pitch, -0.6};
  EXPECT_LT(shared_control(u_a, target, right, chosen, map).u.r, -0.8);
  EXPECT_GT(shared_control(u_a, target, right, printed, map).u.r, 0.0);
}

TEST(BlendLaw, HumanGainsModeUsesTableIII) {
  const JoystickMapParams map;
  HumanInputParams hp;
  hp.mode = HumanInputMode::stick_velocity_human_gains;
  const VelocityCommand u_h = human_command(StickPosition{0.3, 0.3}, StickPosition{0.5, -0.5}, hp, map);
  EXPECT_DOUBLE_EQ(u_h.u, 0.5 * 1.0);
  EXPECT_DOUBLE_EQ(u_h.r, -0.5 * 0.5);
  const HumanIntent in = human_intent(StickPosition{0.3, 0.3}, StickPosition{0.5, -0.5}, 5.0);
  EXPECT_DOUBLE_EQ(in.x_h, 0.3 - 0.5);
  EXPECT_DOUBLE_EQ(in.V_hpsi, 0.5 * 5.0 * 0.8 * 0.8);
}

}  // namespace
}  // namespace trellis::laws
