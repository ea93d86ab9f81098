#include "blocks/controller/safety/filter_qp.h"

#include <algorithm>
#include <cmath>
#include <limits>

// Incremental exact solver (the QP form of Seidel's 2D linear programming, in a fixed order, so deterministic):
//
// In the scaled variables z = (sqrt(w_u) u, sqrt(w_r) r) the objective is the squared Euclidean distance to the
// scaled target z_d, a strictly convex function, so over a convex set it has one minimiser. Let z_i be the
// minimiser over the box and half-planes 1..i. The box alone gives z_0 = clamp(z_d) (the objective is separable).
// Adding half-plane i+1: if z_i satisfies it, z_{i+1} = z_i (a minimiser over a larger set that lies in the
// smaller one). Otherwise z_{i+1} lies on the line of half-plane i+1: were it strictly inside, the segment from
// z_{i+1} to z_i would contain, near z_{i+1}, points of the set of i constraints with a smaller objective than
// z_{i+1} (convexity) that also satisfy i+1, contradicting z_{i+1}'s optimality. On that line z = z0 + t d
// (d a unit direction along it) the objective is (t - t*)^2 + const with t* = d . (z_d - z0), and every earlier
// constraint (box sides included) is an interval bound on t, so z_{i+1} is t* clamped to the intersection of
// those intervals; an empty intersection means an empty feasible set. Each step costs O(i): O(m^2) in all.

namespace trellis::laws {
namespace {

struct Line {  // n . z >= c with |n| = 1, in scaled variables
  double nx = 0.0, ny = 0.0, c = 0.0;
};

// Half-plane a . w >= b in scaled variables z = s * w: (a / s) . z >= b, normalised. Returns false for a row
// with no direction (|a| ~ 0), which is either always true (b <= 0) or never (b > 0): `always` says which.
bool scaled_line(const HalfPlane& h, double su, double sr, Line& line, bool& always) {
  const double nx = h.a_u / su, ny = h.a_r / sr;
  const double norm = std::hypot(nx, ny);
  if (!(norm > 1e-14)) {
    always = h.bound <= kQpTolerance;
    return false;
  }
  line = {nx / norm, ny / norm, h.bound / norm};
  return true;
}

// Tightens [t_lo, t_hi] by n . (z0 + t d) >= c. Returns false when a constraint parallel to the line excludes it.
bool tighten(const Line& l, double z0x, double z0y, double dx, double dy, double& t_lo, double& t_hi) {
  const double slope = l.nx * dx + l.ny * dy;
  const double room = l.c - (l.nx * z0x + l.ny * z0y);  // slope * t >= room
  if (std::abs(slope) < 1e-14) return room <= kQpTolerance;
  const double t = room / slope;
  if (slope > 0) t_lo = std::max(t_lo, t);
  else t_hi = std::min(t_hi, t);
  return true;
}

}  // namespace

QpSolution solve_box_qp(const BoxQp& qp, const HalfPlane* planes, std::size_t count) {
  const double su = std::sqrt(qp.w_u), sr = std::sqrt(qp.w_r);
  // The box's four sides as scaled lines: u >= u_lo, -u >= -u_hi, r >= r_lo, -r >= -r_hi.
  const Line box[4] = {{1, 0, su * qp.u_lo}, {-1, 0, -su * qp.u_hi}, {0, 1, sr * qp.r_lo}, {0, -1, -sr * qp.r_hi}};
  const double zdx = su * qp.u_d, zdy = sr * qp.r_d;
  double zx = std::clamp(zdx, su * qp.u_lo, su * qp.u_hi);
  double zy = std::clamp(zdy, sr * qp.r_lo, sr * qp.r_hi);
  for (std::size_t i = 0; i < count; ++i) {
    Line li;
    bool always = false;
    if (!scaled_line(planes[i], su, sr, li, always)) {
      if (always) continue;
      return {};
    }
    if (li.nx * zx + li.ny * zy >= li.c - kQpTolerance) continue;
    // The new minimiser is on line i: z = z0 + t d, z0 the line's point nearest the origin, d along it.
    const double z0x = li.nx * li.c, z0y = li.ny * li.c;
    const double dx = -li.ny, dy = li.nx;
    double t_lo = -std::numeric_limits<double>::infinity(), t_hi = std::numeric_limits<double>::infinity();
    bool ok = true;
    for (const Line& b : box) ok = ok && tighten(b, z0x, z0y, dx, dy, t_lo, t_hi);
    for (std::size_t j = 0; ok && j < i; ++j) {
      Line lj;
      bool always_j = false;
      if (scaled_line(planes[j], su, sr, lj, always_j)) ok = tighten(lj, z0x, z0y, dx, dy, t_lo, t_hi);
    }
    if (!ok || t_lo > t_hi + kQpTolerance) return {};
    const double t_star = dx * (zdx - z0x) + dy * (zdy - z0y);
    const double t = t_lo > t_hi ? 0.5 * (t_lo + t_hi) : std::clamp(t_star, t_lo, t_hi);
    zx = z0x + t * dx;
    zy = z0y + t * dy;
  }
  return {true, zx / su, zy / sr};
}

}  // namespace trellis::laws
