// The safety filter's optimisation problem, solved exactly: the point of a box closest to a target in a weighted
// norm, subject to linear half-planes, in two variables (surge speed u and yaw rate r). No allocation; at most
// O(m^2) operations for m half-planes (docs/safety.md, "The problem and its solver").
#pragma once

#include <array>
#include <cstddef>

namespace trellis::laws {

// One constraint a_u u + a_r r >= bound.
struct HalfPlane {
  double a_u = 0.0;
  double a_r = 0.0;
  double bound = 0.0;
};

// Fixed-capacity list of half-planes. Only items[0 .. count) are used.
template <std::size_t N>
struct HalfPlaneSet {
  std::array<HalfPlane, N> items{};
  std::size_t count = 0;

  // Appends; returns false (and changes nothing) when full.
  bool push(const HalfPlane& h) {
    if (count >= N) return false;
    items[count++] = h;
    return true;
  }
};

// The box u_lo <= u <= u_hi, r_lo <= r <= r_hi (lo <= hi), the target (u_d, r_d) and the weights (> 0) of
// w_u (u - u_d)^2 + w_r (r - r_d)^2.
struct BoxQp {
  double u_lo = 0.0, u_hi = 0.0;
  double r_lo = 0.0, r_hi = 0.0;
  double u_d = 0.0, r_d = 0.0;
  double w_u = 1.0, w_r = 1.0;
};

struct QpSolution {
  bool feasible = false;
  double u = 0.0;  // the minimiser when feasible
  double r = 0.0;
};

// Tolerance of the feasibility tests, in the units of the half-planes' scaled rows (|a| = 1, see the .cpp).
inline constexpr double kQpTolerance = 1e-10;

// The exact minimiser of the weighted distance to (u_d, r_d) over the box and every half-plane, or
// feasible = false when their intersection is empty (up to kQpTolerance).
QpSolution solve_box_qp(const BoxQp& qp, const HalfPlane* planes, std::size_t count);

template <std::size_t N>
QpSolution solve_box_qp(const BoxQp& qp, const HalfPlaneSet<N>& planes) {
  return solve_box_qp(qp, planes.items.data(), planes.count);
}

}  // namespace trellis::laws
