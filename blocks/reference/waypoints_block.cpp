// reference.waypoints: the desired trajectory through 2-D waypoints, Eq. (4), Sec. IV-D (docs/paper.md D15),
// parametrised by the time parameter h of Eq. (42); the feed-forward is scaled by dh/dt (docs/paper.md D14, D18).

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "blocks/reference/waypoint_csv.h"
#include "blocks/reference/waypoint_reference.h"
#include "blocks/shared/law_params.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

// The waypoints from the inline matrix or the CSV file (exactly one of them), shifted by `offset`.
std::vector<laws::Waypoint> waypoints_of(const Params& p) {
  const Eigen::MatrixXd& inline_points = p.matrix("waypoints");
  const std::string& file = p.text("file");
  if (inline_points.rows() > 0 && !file.empty())
    throw ParamError("file", "give the waypoints either inline ('waypoints') or as a CSV file ('file'), not both");
  std::vector<laws::Waypoint> points;
  if (!file.empty()) {
    try {
      points = laws::read_waypoints_csv(file);
    } catch (const laws::WaypointFileError& e) {
      throw ParamError("file", e.what());  // "file:line: what was found; what was expected"
    }
  } else {
    if (inline_points.rows() == 0)
      throw ParamError("waypoints", "no waypoints: give 'waypoints' as rows [x, y] (at least 2) or 'file' as a CSV path");
    for (Eigen::Index i = 0; i < inline_points.rows(); ++i)
      points.push_back(laws::Waypoint{inline_points(i, 0), inline_points(i, 1)});
  }
  const std::vector<double>& offset = p.vector("offset");
  for (auto& w : points) {
    w.x += offset[0];
    w.y += offset[1];
  }
  return points;
}

laws::WaypointReference reference_of(const Params& p) {
  laws::ReferencePathParams path;
  wrappers::read_real_params(p, laws::kReferencePathFields, path);
  wrappers::throw_if_invalid(path);
  const std::vector<laws::Waypoint> points = waypoints_of(p);
  try {
    return laws::WaypointReference(points, path);
  } catch (const std::invalid_argument& e) {
    // Fewer than 2 points or two consecutive equal points (the CSV reader already names the line of the latter).
    throw ParamError(p.text("file").empty() ? "waypoints" : "file", e.what());
  }
}

class WaypointsBlock final : public Block {
 public:
  WaypointsBlock(const Params& p, Declarations& d) : ref_(reference_of(p)) {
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
  std::vector<ParamSpec> params{
      param::matrix("waypoints", Eigen::MatrixXd(0, 2), "m",
                    "waypoints as rows [x, y] (or {x: .., y: ..}), world frame; at least 2. Give this or 'file'")
          .columns_named({"x", "y"}),
      param::path("file", "", "CSV file of waypoints, one 'x,y' per line ('#' comments, optional header); "
                              "give this or 'waypoints'"),
      param::vector("offset", {0.0, 0.0}, "m", "[dx, dy] added to every waypoint (Exp 1 starts the reference at (0, 10))")
          .size(2)};
  wrappers::append_real_params(params, laws::kReferencePathFields);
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
