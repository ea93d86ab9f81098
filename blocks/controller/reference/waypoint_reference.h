// Reference trajectory through 2-D waypoints (Sec. III, Eq. (4); Sec. IV-D): a C2 interpolant traversed at
// the desired surge speed u_d as a function of the time parameter h of Eq. (42).
//
// Interpolant: a natural cubic spline in chord length (x(tau), y(tau), tau = cumulative chord length), which is
// C2 with bounded first and second derivatives as Sec. III assumes, re-parametrised by arc length s so that
// the reference moves at exactly u_d: s = u_d h. Outputs x_d, y_d, psi_d = atan2(y', x') (wrapped),
// u_d and r_d = u_d kappa (kappa = signed curvature, > 0 turning left).
// Before the start (h < 0) and beyond the end (s >= length) the reference holds the first / last point with
// the end tangent heading and u_d = r_d = 0 (docs/paper.md, "Reference beyond the last waypoint").
// All precomputation happens in the constructor; sample() allocates nothing.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "runtime/param_table.h"
#include "blocks/library/types.h"

namespace trellis::laws {

struct ReferencePathParams {
  double u_d = 0.7;  // desired surge speed [m/s], Table III
  static const ParamTable<ReferencePathParams>& param_table();  // every field's declaration (runtime/param_table.h)
};

struct ReferenceSample {
  Pose2 pose;              // x_d, y_d [m], psi_d [rad] in (-pi, pi]
  double u_d = 0.0;        // [m/s] (0 outside [0, length])
  double r_d = 0.0;        // [rad/s] = u_d * curvature
  double s = 0.0;          // arc length reached [m], clamped to [0, length]
  double curvature = 0.0;  // [1/m], > 0 = left turn
  bool finished = false;   // s >= length: holding the last point
};

class WaypointReference {
 public:
  // Throws std::invalid_argument for fewer than 2 waypoints, non-finite coordinates or coinciding consecutive
  // waypoints (the message names the waypoint index).
  // @pre check_params(params) is empty: the loader checks a graph's u_d, code that sets it by hand checks it.
  WaypointReference(std::span<const Waypoint> waypoints, const ReferencePathParams& params);

  // The reference at time parameter h [s] (Eq. (42)): arc length s = u_d h.
  ReferenceSample sample(double h) const noexcept;
  // The reference at arc length s [m].
  ReferenceSample sample_at_arc_length(double s) const noexcept;

  double length() const noexcept { return table_s_.back(); }    // total arc length [m]
  double duration() const noexcept { return length() / u_d_; }  // h at which the end is reached [s]
  std::size_t segment_count() const noexcept { return cx_.size(); }

 private:
  struct Cubic {  // p(t) = a + b t + c t^2 + d t^3, t in [0, tau_{i+1} - tau_i]
    double a, b, c, d;
  };
  struct Point {  // spline point and derivatives at one tau
    double x, y, dx, dy, ddx, ddy;
  };

  Point eval(std::size_t seg, double t) const noexcept;
  double speed(std::size_t seg, double t) const noexcept;  // |p'(t)|
  double arc_between(std::size_t seg, double t0, double t1) const noexcept;
  ReferenceSample make_sample(std::size_t seg, double t, double s, bool moving) const noexcept;

  static constexpr std::size_t kSub = 16;  // arc-length table sub-intervals per spline segment

  double u_d_;
  std::vector<double> tau_;  // knots (cumulative chord length)
  std::vector<Cubic> cx_, cy_;
  std::vector<double> table_s_;  // cumulative arc length at each sub-interval boundary, size segs*kSub + 1
};

}  // namespace trellis::laws
