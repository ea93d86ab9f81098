// safety.cbf: relaxed time-varying control barrier function for n static and moving obstacles, Eqs. (26)-(32),
// with errata 2 and 3, deviations D6-D10 and the repairs D25 (no stall on the safe circle) and D24 (no silent
// cancellation against the tracker) of docs/paper.md.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "blocks/controller/safety/cbf.h"
#include "blocks/library/signal_layouts.h"
#include "runtime/param_table.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

constexpr int kObstacleFields = 5;  // [x, y, vx, vy, r_safe]

class CbfBlock final : public Block {
 public:
  CbfBlock(const Params& p, Declarations& d) : enabled_(p.boolean("enabled")) {
    read_fields(p, params_);
    params_.preferred_side = p.text("turn_side") == "right" ? laws::TurnSide::right : laws::TurnSide::left;
    params_.stall_repair = p.boolean("stall_repair");
    params_.yaw_precedence = p.boolean("yaw_precedence");
    throw_first(params_.validate());
    pose_ = d.input("pose", 3, "robot pose [x (m), y (m), psi (rad)]");
    u_c_ = d.input("u_c", 2, "tracking command [u (m/s), r (rad/s)] the barrier judges (u_lambda)");
    obstacles_ = d.input("obstacles", layouts::obstacles(),
                         "5 per obstacle: [x (m), y (m), vx (m/s), vy (m/s), r_safe (m)]; r_safe <= 0 marks an empty "
                         "slot; at most 16 obstacles");
    u_o_ = d.output("u_o", 2, "avoidance input [u (m/s), r (rad/s)] of Eq. (32), added to u_c in Eq. (33)");
    B_ = d.output("B", 1, "barrier B = sum 1/q_i of Eq. (26) [1/m^2]");
    I_ = d.output("I", 1, "I of Eq. (30) [1/(m^2 s)]: B_dot under u_c alone");
    J_ = d.output("J", 1, "J = K B + C of Eq. (31) [1/(m^2 s)]");
    active_ = d.output("active", 1, "1 while the avoidance acts (I > J and enabled), else 0");
    clearance_ = d.output("clearance", 1,
                          "dis2obs of the nearest obstacle, Eq. (48): distance to its centre minus r_safe (m), "
                          "negative inside its safe circle; +inf without obstacles");
    d.may_be_infinite(clearance_);
    nearest_ = d.output("nearest", 1, "index of the obstacle with the smallest clearance (-1: none)");
    cancelling_ = d.output("cancelling", 1,
                           "1 while active and the tracker's yaw cancels the turning term with the robot creeping "
                           "(|r of u_c + u_o| < cancel_ratio |r_turn|, |u of u_c + u_o| < creep_speed; D24), else 0");
  }

  void check() const override {
    const int w = width(obstacles_);
    if (w % kObstacleFields != 0 || w / kObstacleFields > static_cast<int>(laws::kMaxObstacles))
      throw std::invalid_argument("safety.cbf: input 'obstacles' is " + std::to_string(w) +
                                  " wide; expected 5 per obstacle ([x, y, vx, vy, r_safe]) and at most " +
                                  std::to_string(laws::kMaxObstacles) + " obstacles (a multiple of 5, <= " +
                                  std::to_string(kObstacleFields * laws::kMaxObstacles) + ")");
  }

  void output(const Tick&) override {
    const auto o = in(obstacles_);
    laws::ObstacleSet set;
    const int n = static_cast<int>(o.size()) / kObstacleFields;
    for (int i = 0; i < n && i < static_cast<int>(laws::kMaxObstacles); ++i) {
      const std::optional<laws::Obstacle> ob = laws::obstacle_in_slot(o.data() + kObstacleFields * i);
      if (!ob) continue;
      slot_[set.count] = i;
      set.push(*ob);
    }
    const auto p = in<3>(pose_);
    const auto u = in<2>(u_c_);
    const laws::CbfOutput r =
        laws::cbf_avoidance(laws::Pose2{p[0], p[1], p[2]}, laws::VelocityCommand{u[0], u[1]}, set, params_);
    if (enabled_) out<2>(u_o_) = Eigen::Vector2d(r.u_o.u, r.u_o.r);
    else out<2>(u_o_).setZero();
    out(B_)[0] = r.B;
    out(I_)[0] = r.I;
    out(J_)[0] = r.J;
    out(active_)[0] = enabled_ && r.active ? 1.0 : 0.0;
    out(cancelling_)[0] = enabled_ && r.cancelling ? 1.0 : 0.0;
    if (r.nearest >= 0) {
      const double rs = set.items[static_cast<std::size_t>(r.nearest)].r_safe;
      out(clearance_)[0] = std::sqrt(std::max(0.0, r.nearest_q + rs * rs)) - rs;
      out(nearest_)[0] = slot_[static_cast<std::size_t>(r.nearest)];
    } else {
      out(clearance_)[0] = std::numeric_limits<double>::infinity();
      out(nearest_)[0] = -1.0;
    }
  }

 private:
  laws::CbfParams params_;
  bool enabled_;
  std::array<int, laws::kMaxObstacles> slot_{};  // obstacle set index -> input slot
  InputPort pose_, u_c_, obstacles_;
  OutputPort u_o_, B_, I_, J_, active_, clearance_, nearest_, cancelling_;
};

BlockType cbf_type() {
  std::vector<ParamSpec> params;
  append_param_specs<laws::CbfParams>(params);
  params.push_back(param::choice("turn_side", "left", {"left", "right"},
                                 "side the avoidance turns to while approaching: left = counter-clockwise seen from "
                                 "above, whatever the frame convention (the paper's default; docs/paper.md D6)"));
  params.push_back(param::boolean("stall_repair", true,
                                  "no stall on the safe circle (D25): outside a cone of dead_ahead_angle ahead the turn "
                                  "goes away from the obstacles, and on or inside a safe circle the robot is moved out; "
                                  "false: the law of D7-D9"));
  params.push_back(param::boolean("yaw_precedence", true,
                                  "while active, a tracker yaw that opposes the turning term is cancelled in u_o, so "
                                  "the turn is not lost in u_c + u_o (D24); false: u_o.r is the turning term alone"));
  params.push_back(param::boolean("enabled", true,
                                  "false: u_o = 0 (shared control without CBF, Exp 2); B, I, J and clearance are still "
                                  "computed for logging"));
  return {"safety.cbf",
          "Relaxed time-varying CBF collision avoidance for n static and moving obstacles, Eqs. (26)-(32).",
          "B = sum 1/q_i, q_i = (x - x_oi)^2 + (y - y_oi)^2 - r_i^2 (Eq. (26)); I = L_gB u_c + obstacle-motion term "
          "(Eqs. (28)-(30), sign of (29) corrected: D5); J = K B + C (Eq. (31)). While I > J: u_o.u = -(I - beta J) / "
          "L_gB_0 (beta = rate_fraction; 0 is the printed law, which deadlocks in front of an obstacle dead ahead: "
          "D7) and u_o.r = +-k_cbf r_max tanh(H / r_max), H = (I - J) / L_gB_0, with the sign of turn_side (D6). "
          "Near L_gB_0 = 0 and inside a safe circle the law stays finite (D8, D9). k_cbf and r_max are not in the "
          "paper (D10). Repairs, each switchable: stall_repair turns away from obstacles off the heading and moves "
          "the robot out of a safe circle (D25); yaw_precedence keeps the turn from being cancelled by the tracker's "
          "yaw, and the output 'cancelling' flags that cancellation (D24). Obstacles: 5 numbers per slot; slots with r_safe <= 0 or a non-finite field are ignored. "
          "The input width must be a multiple of 5 (checked when the run starts). Table III: K = 0.08, C = 0.01.",
          std::move(params), factory_of<CbfBlock>()};
}

TRELLIS_REGISTER_BLOCK(cbf_type());

}  // namespace
}  // namespace trellis
