// reference.waypoints: the desired trajectory through 2-D waypoints, Eq. (4), Sec. IV-D (docs/paper.md D15),
// parametrised by the time parameter h of Eq. (42); the feed-forward is scaled by dh/dt (docs/paper.md D14, D18).

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "blocks/controller/reference/waypoint_block_params.h"
#include "blocks/controller/reference/waypoint_reference.h"
#include "runtime/param_table.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

class WaypointsBlock final : public Block {
 public:
  WaypointsBlock(const Params& p, Declarations& d) : ref_(wrappers::reference_of(p)) {
    h_ = d.input("h", 1, "time parameter h of Eq. (42) [s]: the reference is at arc length u_d h");
    rate_ = d.optional_input("rate", 1,
                             "dh/dt [-] (epsilon of Eq. (42)); scales the feed-forward rates; 1 when unconnected");
    pose_d_ = d.output("pose_d", 3, "[x_d (m), y_d (m), psi_d (rad, wrapped)]");
    rates_ = d.output("rates", 2,
                      "feed-forward [u_d (m/s), r_d (rad/s)] of the moving reference: per-unit-h rates times dh/dt");
    finished_ = d.output("finished", 1, "1 once the reference holds the last waypoint, else 0");
  }

  void initialize() override { write(ref_.sample(0.0), 1.0); }

  void output(const Tick&) override {
    const double h = in_scalar(h_);
    double rate = connected(rate_) ? in_scalar(rate_) : 1.0;
    if (!std::isfinite(rate)) rate = 0.0;
    if (!std::isfinite(h)) {  // hold the last good reference, without feed-forward
      out<2>(rates_).setZero();
      return;
    }
    write(ref_.sample(h), rate);
  }

 private:
  void write(const laws::ReferenceSample& s, double rate) {
    out<3>(pose_d_) = Eigen::Vector3d(s.pose.x, s.pose.y, s.pose.psi);
    out<2>(rates_) = Eigen::Vector2d(s.u_d * rate, s.r_d * rate);
    out(finished_)[0] = s.finished ? 1.0 : 0.0;
  }

  laws::WaypointReference ref_;
  InputPort h_, rate_;
  OutputPort pose_d_, rates_, finished_;
};

BlockType waypoints_type() {
  std::vector<ParamSpec> params = wrappers::waypoint_reference_params();
  return {"reference.waypoints",
          "Desired trajectory through waypoints, parametrised by h (Eq. (4), Sec. IV-D).",
          "A natural cubic spline through the waypoints (C2, bounded first and second derivatives), traversed at "
          "arc length s = u_d h. Outputs pose_d = [x_d, y_d, psi_d] with psi_d the tangent heading, and the "
          "feed-forward rates [u_d, r_d] = [u_d, u_d kappa] * dh/dt: the reference moves in controller time at "
          "dx_d/dt = (dh/dt) dx_d/dh, and the tracking laws (6), (18) need that true velocity (docs/paper.md D14, "
          "D18). Wire reference.time_scale's epsilon into 'rate'; unconnected, dh/dt = 1. Before h = 0 and beyond "
          "the last waypoint the reference holds the end point with zero feed-forward (finished = 1 at the end). "
          "A non-finite h holds the last output with zero feed-forward; a non-finite rate counts as 0.",
          std::move(params), factory_of<WaypointsBlock>()};
}

TRELLIS_REGISTER_BLOCK(waypoints_type());

}  // namespace
}  // namespace trellis
