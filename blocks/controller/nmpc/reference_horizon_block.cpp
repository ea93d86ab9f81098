// reference.waypoints_horizon: reference.waypoints (Eq. (4), Sec. IV-D, docs/paper.md D15, D18) plus the
// reference over the NMPC's prediction horizon (Sec. IV-E: x_d,k and u_d,k at t + k T_s, k = 0..N) as one vector.
// Same parameters (waypoints, file, offset, u_d) and same pose_d / rates / finished outputs as reference.waypoints,
// so an NMPC subsystem names it `reference` and a graph's `tracker/reference.waypoints: ...` applies unchanged
// (docs/nmpc.md, "The runtime blocks").
//
// The waypoint parameters and their reading are shared with it (blocks/controller/reference/waypoint_block_params.h).

#include <cmath>
#include <string>
#include <vector>

#include "blocks/controller/reference/waypoint_block_params.h"
#include "blocks/controller/reference/waypoint_reference.h"
#include "blocks/library/signal_layouts.h"
#include "runtime/param_table.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

class WaypointsHorizonBlock final : public Block {
 public:
  WaypointsHorizonBlock(const Params& p, Declarations& d)
      : ref_(wrappers::reference_of(p)),
        horizon_(static_cast<int>(p.integer("horizon"))),
        stage_period_(p.real("stage_period")) {
    h_ = d.input("h", 1, "time parameter h of Eq. (42) [s]: the reference is at arc length u_d h");
    rate_ = d.optional_input("rate", 1,
                             "dh/dt [-] (epsilon of Eq. (42)); scales the feed-forward rates and spaces the horizon "
                             "stages; 1 when unconnected");
    pose_d_ = d.output("pose_d", 3, "[x_d (m), y_d (m), psi_d (rad, wrapped)] at h (as reference.waypoints)");
    rates_ = d.output("rates", 2, "feed-forward [u_d (m/s), r_d (rad/s)] at h, times dh/dt (as reference.waypoints)");
    finished_ = d.output("finished", 1, "1 once the reference holds the last waypoint, else 0");
    window_ = d.output("window", layouts::reference_window(horizon_ + 1),
                       "[T_s (s), then per stage k = 0..N: x_d (m), y_d (m), psi_d (rad), u_d (m/s), r_d (rad/s)] "
                       "at h + k T_s dh/dt, rates times dh/dt");
  }

  void initialize() override { write(0.0, 1.0); }

  void output(const Tick&) override {
    const double h = in_scalar(h_);
    double rate = connected(rate_) ? in_scalar(rate_) : 1.0;
    if (!std::isfinite(rate)) rate = 0.0;
    if (!std::isfinite(h)) {  // hold the last good reference, without feed-forward (as reference.waypoints)
      out<2>(rates_).setZero();
      auto w = out(window_);
      for (int k = 0; k <= horizon_; ++k) w[1 + 5 * k + 3] = w[1 + 5 * k + 4] = 0.0;
      return;
    }
    write(h, rate);
  }

 private:
  void write(double h, double rate) {
    const laws::ReferenceSample s = ref_.sample(h);
    out<3>(pose_d_) = Eigen::Vector3d(s.pose.x, s.pose.y, s.pose.psi);
    out<2>(rates_) = Eigen::Vector2d(s.u_d * rate, s.r_d * rate);
    out(finished_)[0] = s.finished ? 1.0 : 0.0;
    auto w = out(window_);
    w[0] = stage_period_;
    for (int k = 0; k <= horizon_; ++k) {
      // The reference is predicted to move on at the current rate over the horizon (h_k = h + k T_s dh/dt).
      const laws::ReferenceSample sk = k == 0 ? s : ref_.sample(h + k * stage_period_ * rate);
      double* stage = w.data() + 1 + 5 * k;
      stage[0] = sk.pose.x;
      stage[1] = sk.pose.y;
      stage[2] = sk.pose.psi;
      stage[3] = sk.u_d * rate;
      stage[4] = sk.r_d * rate;
    }
  }

  laws::WaypointReference ref_;
  int horizon_;
  double stage_period_;
  InputPort h_, rate_;
  OutputPort pose_d_, rates_, finished_, window_;
};

BlockType waypoints_horizon_type() {
  std::vector<ParamSpec> params = wrappers::waypoint_reference_params();
  params.push_back(param::integer("horizon", 15, "N: stages 0..N in the window (keep equal to control.nmpc's)")
                       .in(Interval::closed(1, 50)));
  params.push_back(param::real("stage_period", 0.1, "s",
                               "T_s: time between stages (keep equal to control.nmpc's stage_period; the NMPC checks "
                               "the first element of the window)")
                       .in(Interval{0.0, 60.0, true, false}));
  return {"reference.waypoints_horizon",
          "reference.waypoints plus the reference over an NMPC horizon (x_d, u_d at t + k T_s, k = 0..N).",
          "The same natural cubic spline, parameters and outputs pose_d, rates, finished as reference.waypoints "
          "(so it can stand in for it by name), plus 'window' = [T_s, (x_d, y_d, psi_d, u_d, r_d) for k = 0..N]: the "
          "reference at h_k = h + k T_s dh/dt, i.e. moving on at the current rate dh/dt (the 'rate' input, "
          "time-scaling epsilon) over the horizon, with the feed-forward [u_d, r_d] times dh/dt as in 'rates'. "
          "A frozen reference (rate 0) gives N + 1 equal stages with zero feed-forward. A non-finite h holds the "
          "last output with zero feed-forward; a non-finite rate counts as 0. Wire 'window' into control.nmpc, "
          "whose 'horizon' and 'stage_period' must equal these (the width and the first "
          "element are checked there).",
          std::move(params), factory_of<WaypointsHorizonBlock>()};
}

TRELLIS_REGISTER_BLOCK(waypoints_horizon_type());

}  // namespace
}  // namespace trellis
