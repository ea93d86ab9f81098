// Simulation model of the force-feedback side stick (Sec. IV-C, Sec. V-B, Table IV).
//
// One axis (pitch or roll) in normalised deflection q in [-1, 1] (0 = rest). The device, in autopilot mode,
// pulls the grip toward the target (u_m or r_m of Eqs. (34)-(35)) with a spring-damper of the Table IV
// stiffness; an operator's hand, when it grips, is a stiffer spring-damper toward the position the operator
// wants. Mechanical end stops at +-1 are a stiff one-sided spring-damper; the measured position is clamped.
//
// Units (interpretation; the paper gives "stiffness 1000" without unit): all forces are divided by the grip's
// effective inertia, so a stiffness is [1/s^2] per unit of normalised deflection. Table IV's 1000 therefore
// gives a natural frequency sqrt(1000) = 31.6 rad/s (5.0 Hz) for the released stick. See docs/paper.md.
//
//   q_ddot = -k_f (q - q_target) - b_f q_dot
//            + g (-k_h (q - q_hand) - b_h q_dot)          g in [0, 1]: grip of the operator's hand
//            + end-stop force (only where |q| > 1)
//   b_f = 2 zeta_f sqrt(k_f),  b_h = 2 zeta_h sqrt(k_h)
#pragma once

#include "runtime/param_table.h"

namespace trellis::laws {

struct StickAxisState {
  double q = 0.0;   // normalised deflection [-]
  double dq = 0.0;  // its rate [1/s]
};

struct StickAxisParams {
  double stiffness = 1000.0;         // k_f [1/s^2], Table IV (k_fx pitch, k_fpsi roll)
  double damping_ratio = 0.7;        // zeta_f [-]
  double hand_stiffness = 20000.0;   // k_h of a firm grip [1/s^2]
  double hand_damping_ratio = 0.7;   // zeta_h [-]
  double stop_stiffness = 1.0e5;     // end-stop spring beyond |q| = 1 [1/s^2]
  double stop_damping_ratio = 1.0;   // end-stop damping [-]

  static const ParamTable<StickAxisParams>& param_table();  // every field's declaration (runtime/param_table.h)
};

// The operator's hand on one axis: grip 0 = released, 1 = firm hold; target = where the operator wants the
// stick (normalised, [-1, 1]). A grip between 0 and 1 models a light touch (and lets scripts ramp smoothly).
struct OperatorHand {
  double grip = 0.0;
  double target = 0.0;
};

// Continuous-time derivative of one stick axis (the block wrapper integrates it). `target` is u_m or r_m.
StickAxisState stick_axis_derivative(const StickAxisState& state, double target, const OperatorHand& hand,
                                     const StickAxisParams& params);

// The measured, normalised stick position (u_joy or r_joy): the deflection clamped to [-1, 1].
double stick_axis_position(const StickAxisState& state);

// Static equilibrium of one axis inside the stops: (k_f q_target + g k_h q_hand) / (k_f + g k_h).
double stick_axis_equilibrium(double target, const OperatorHand& hand, const StickAxisParams& params);

}  // namespace trellis::laws
