#pragma once
// Parameters of the NMPC baseline (paper Sec. IV-E, Eqs. (44)-(46), Table II, Sec. VI-A6).
// Defaults are the paper's values; everything else (solver caps, tolerances, penalty) is ours and documented in
// docs/nmpc.md.

#include <string>
#include <vector>

#include "runtime/param.h"

namespace trellis::nmpc {

// Compile-time capacities. They size the fixed arrays of Problem; Params::horizon and Params::max_obstacles choose
// the actual sizes at run time (and size the solver's workspace, allocated once at construction).
inline constexpr int kMaxHorizon = 50;
inline constexpr int kMaxObstacles = 16;
inline constexpr int kMaxSubsteps = 100;

enum class Mode {
  kSqp,  // SQP iterated to convergence (or to the iteration / time caps), Armijo line search on the L1 merit.
  kRti,  // real-time iteration: exactly one QP step per call, full step, no line search.
};

// The QP's Hessian (docs/nmpc.md, 3.1).
enum class HessianKind {
  kExact,        // exact Hessian of the cost (residual curvature included), convexified towards Gauss-Newton
  kGaussNewton,  // 2 J_r^T W J_r plus the input terms: positive definite, but poor far from the reference
};

struct Params {
  // Discretisation: single shooting over N intervals of T_s, RK4 with N_sub sub-steps per interval.
  int horizon = 15;          // N [-]
  double sample_time = 0.1;  // T_s [s]
  int substeps = 5;          // N_sub [-]

  // Stage-cost weights (45), Table II.
  double w_x = 10.0;    // x tracking          [1/m^2]
  double w_y = 5.0;     // y tracking          [1/m^2]
  double w_psi = 10.0;  // heading tracking    [1/rad^2] (on the chord 2 sin(e/2), see docs/nmpc.md)
  double w_u = 1.0;     // surge-speed tracking [s^2/m^2]
  double w_r = 1.0;     // yaw-rate tracking    [s^2/rad^2]
  double w_s = 0.01;    // input smoothing ||u_k - u_{k-1}||^2 (both components)

  // Input bounds (44d): |u| <= u_max, |r| <= r_max.
  double u_max = 1.0;  // [m/s]
  double r_max = 0.5;  // [rad/s]

  // Rate limits of the robot base (not in the paper; docs/nmpc.md, 2): |u_k - u_{k-1}| <= max_du T_s and
  // |r_k - r_{k-1}| <= max_dr T_s, u_{-1} = u_prev, as soft rows with the same exact L1 penalty. 0: none (the
  // printed (44)). The Husky's base: 3 m/s^2, 6 rad/s^2 (docs/paper.md D23).
  double max_du = 0.0;  // [m/s^2]
  double max_dr = 0.0;  // [rad/s^2]

  // Obstacle constraint (46): ||p_k - p_o,k||^2 >= r_safe^2 for every stage k = 1..N and every obstacle that can be
  // reached within the horizon. Soft, with an exact L1 penalty of this weight per m^2 of violation.
  double r_safe = 0.6;               // [m]
  int max_obstacles = 8;             // capacity (<= kMaxObstacles)
  double obstacle_penalty = 1e4;     // L1 weight [cost / m^2]; exact when larger than every multiplier

  // Solver.
  Mode mode = Mode::kSqp;
  HessianKind hessian = HessianKind::kExact;
  // Time between successive solve() calls [s]; 0 means sample_time. The warm start (and the fallback) is the
  // previous solution shifted by this much (linear interpolation between stages, the last input repeated).
  double call_period = 0.0;
  int max_sqp_iterations = 10;       // QP solves per call (0 = none: the call falls back)
  int max_qp_iterations = 40;        // interior-point iterations per QP
  double time_budget = 5e-3;         // wall-clock cap per call [s] (steady_clock); +inf = none; 0 = always time out
  double step_tolerance = 1e-4;      // SQP converged when ||d||_inf <= this [m/s, rad/s]
  double qp_tolerance = 1e-8;        // interior-point residual and complementarity tolerance
  double armijo = 1e-4;              // sufficient-decrease constant of the line search
  double min_step = 1e-3;            // smallest line-search step before it reports failure
  double fallback_clearance_tolerance = 0.02;  // a non-converged or fallback trajectory is valid if no predicted
                                               // clearance is below r_safe by more than this [m]

  // Empty if valid; otherwise one line per invalid field: "<field> = <value>: expected <range>" for a value
  // outside its declaration (param_specs()), then what no single range can say (cross_field_errors()).
  std::string validate() const;
  // Only the checks across fields (the QP Hessian's weights, the mode, call_period against the horizon): what is
  // left once the loader has checked every declared field against its range.
  std::string cross_field_errors() const;
};

// The declaration of every field a graph sets (kind, unit, default from Params{}, valid range, doc), under the
// names a graph uses (`stage_period` for sample_time): the one place the ranges are written. control.nmpc's
// registry entry is made from it, and validate() checks a struct filled in C++ against it.
const std::vector<ParamSpec>& param_specs();
// The declared fields from checked parameter values (the block's constructor).
void read_params(const trellis::Params& values, Params& out);

const char* to_string(Mode mode);
const char* to_string(HessianKind hessian);

}  // namespace trellis::nmpc
