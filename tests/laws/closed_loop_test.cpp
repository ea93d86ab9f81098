// The laws chained as in Fig. 3 (no runtime): reference (h) -> body error (7) -> lambda scaling (17)-(19) ->
// scaled law (18) -> CBF (32) -> u_a (33) -> joystick map (34)-(35) -> stick model -> blend (36)-(41) ->
// unicycle (1); time scaling (42)-(43) advances h. Controller at 100 Hz (zero-order hold), stick at 1 kHz.
// Scenario of Exp 1B: the operator holds the stick at rest for 25 s, then lets go.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "blocks/controller/tracking/lambda_scaling.h"
#include "blocks/world/hmi/force_feedback_stick.h"
#include "blocks/controller/shared/joystick_map.h"
#include "blocks/controller/reference/time_scaling.h"
#include "blocks/controller/reference/waypoint_reference.h"
#include "blocks/controller/safety/cbf.h"
#include "blocks/controller/shared/blend.h"
#include "test_util.h"

namespace trellis::laws {
namespace {

struct RunResult {
  double distance_while_held = 0.0;  // [m] travelled during the hold
  double max_error = 0.0;            // [m]
  double final_error = 0.0;          // [m]
  double peak_u = 0.0;
};

RunResult run(HumanInputMode mode, bool time_scaling, double k_s = 5.0) {
  std::vector<Waypoint> wp;
  for (int i = 0; i <= 12; ++i) {
    wp.push_back(Waypoint{5.0 * i, 0.0});
  }
  const WaypointReference ref(wp, ReferencePathParams{0.7});
  const TrackingGains gains;
  const LambdaScalingParams lam;
  const CbfParams cbf;
  const ObstacleSet no_obstacles;
  const JoystickMapParams map;
  HumanInputParams human;
  human.mode = mode;
  human.k_s = k_s;
  const StickAxisParams stick_params;
  TimeScalingParams ts;
  if (!time_scaling) {
    ts.a = 1e6;  // never activates
    ts.e_max = 2e6;
  }
  const double Ts = 0.01;
  Pose2 robot{0, 0, 0};
  double h = 0.0;
  StickAxisState pitch{0, 0}, roll{0, 0};
  RunResult res;
  const double hold_from = 10.0, hold_to = 35.0, t_end = 80.0;
  for (int k = 0; k * Ts < t_end; ++k) {
    const double t = k * Ts;
    const ReferenceSample r = ref.sample(h);
    const BodyError e = body_frame_error(r.pose, robot);
    const double eps = time_scale_factor(e, ts);
    const ReferenceRates ff = time_scaled_rates(ReferenceRates{r.u_d, r.r_d}, eps);
    const LambdaScaling ls = lambda_scaling(e, lam);
    const VelocityCommand u_l = scaled_tracking_law(e, ff, gains, ls.lambda);
    const CbfOutput o = cbf_avoidance(robot, u_l, no_obstacles, cbf);
    const VelocityCommand u_a{u_l.u + o.u_o.u, u_l.r + o.u_o.r};
    const StickPosition target = map_to_joystick(u_a, map).target;
    const bool held = t >= hold_from && t < hold_to;
    const OperatorHand hand{held ? 1.0 : 0.0, 0.0};
    const StickPosition stick{stick_axis_position(pitch), stick_axis_position(roll)};
    const VelocityCommand u = shared_control(u_a, target, stick, human, map).u;
    res.peak_u = std::max(res.peak_u, std::abs(u.u));
    res.max_error = std::max(res.max_error, planar_error_norm(e));
    const Pose2 before = robot;
    robot = testing::unicycle_step(robot, u, Ts);
    if (held) {
      res.distance_while_held += std::hypot(robot.x - before.x, robot.y - before.y);
    }
    for (int j = 0; j < 10; ++j) {  // stick at 1 kHz, explicit midpoint
      auto step = [&](StickAxisState& s, double tgt) {
        const StickAxisState d1 = stick_axis_derivative(s, tgt, hand, stick_params);
        const StickAxisState mid{s.q + 0.5e-3 * d1.q, s.dq + 0.5e-3 * d1.dq};
        const StickAxisState d2 = stick_axis_derivative(mid, tgt, hand, stick_params);
        s = StickAxisState{s.q + 1e-3 * d2.q, s.dq + 1e-3 * d2.dq};
      };
      step(pitch, target.pitch);
      step(roll, target.roll);
    }
    h = advance_time_parameter(h, eps, Ts);
  }
  res.final_error = planar_error_norm(body_frame_error(ref.sample(h).pose, robot));
  return res;
}

// Open point 4 in closed loop, and Exp 1B's point (time scaling prevents the shortcut).
//  * Chosen human command (stick velocity): the held robot travels half as far as with the printed (36) at
//    Table III's k_s = 5 (measured 8.5 m against 17.2 m in 25 s): the blend keeps the automatic share
//    e^{-V_hx} u_a, and with normalised stick errors V_hx <= k_s / 2 * 1^2 = 2.5 there. With a firmer intent
//    measure (k_s = 50) the held robot stops (it moves only by the hand's compliance, about 1 m in 25 s),
//    while the printed (36) still drives on at 0.67 m/s.
//  * Time scaling holds the reference within about e_max = 4 m; without it the error grows past 10 m.
TEST(ClosedLoopLaw, OperatorHoldingStickStopsRobotAndTimeScalingBoundsTheError) {
  const RunResult chosen = run(HumanInputMode::stick_velocity, true);
  const RunResult printed = run(HumanInputMode::printed_error, true);
  const RunResult no_scaling = run(HumanInputMode::stick_velocity, false);
  const RunResult chosen_firm = run(HumanInputMode::stick_velocity, true, 50.0);
  const RunResult printed_firm = run(HumanInputMode::printed_error, true, 50.0);
  EXPECT_LT(chosen.distance_while_held, 0.6 * printed.distance_while_held);
  EXPECT_GT(printed.distance_while_held, 0.6 * 0.7 * 25.0);  // > 2/3 of the nominal speed
  EXPECT_LT(chosen_firm.distance_while_held, 1.5);
  EXPECT_GT(printed_firm.distance_while_held, 0.6 * 0.7 * 25.0);
  EXPECT_LT(chosen.max_error, 4.0);
  EXPECT_GT(no_scaling.max_error, 10.0);
  EXPECT_LT(chosen.final_error, 0.2);  // back on the reference after the release
  // lambda bound of u_lambda (Table III): u_d + k_x sqrt(2c) = 1.46 m/s.
  EXPECT_LE(chosen.peak_u, 0.7 + 0.6 * std::sqrt(1.6) + 1e-9);
  RecordProperty("held_distance_chosen_ks5", std::to_string(chosen.distance_while_held));
  RecordProperty("held_distance_printed_ks5", std::to_string(printed.distance_while_held));
  RecordProperty("held_distance_chosen_ks50", std::to_string(chosen_firm.distance_while_held));
  RecordProperty("held_distance_printed_ks50", std::to_string(printed_firm.distance_while_held));
  RecordProperty("max_error_scaled", std::to_string(chosen.max_error));
  RecordProperty("max_error_unscaled", std::to_string(no_scaling.max_error));
}

}  // namespace
}  // namespace trellis::laws
