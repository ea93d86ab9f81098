#include "blocks/controller/safety/filter.h"

#include <algorithm>
#include <cmath>

namespace trellis::laws {
namespace {

// [lo, hi] = [-limit, limit] intersected with [v0 - rate T, v0 + rate T]; when v0 lies beyond the limit by more
// than one step (a previous command from elsewhere) the one reachable value nearest the range.
void reachable(double v0, double limit, double step, double& lo, double& hi) {
  lo = std::max(-limit, v0 - step);
  hi = std::min(limit, v0 + step);
  if (lo > hi) lo = hi = v0 > limit ? v0 - step : v0 + step;
}

// Toward 0 by at most `step`, then within [-limit, limit] if that is reachable.
double braked(double v0, double limit, double step) {
  const double v = std::abs(v0) <= step ? 0.0 : v0 - std::copysign(step, v0);
  double lo = 0.0, hi = 0.0;
  reachable(v0, limit, step, lo, hi);
  return std::clamp(v, lo, hi);
}

}  // namespace

BoxQp reachable_box(const VelocityCommand& desired, const VelocityCommand& previous, const FilterParams& p,
                    double period) {
  BoxQp qp;
  reachable(previous.u, p.max_u, p.max_du * period, qp.u_lo, qp.u_hi);
  reachable(previous.r, p.max_r, p.max_dr * period, qp.r_lo, qp.r_hi);
  qp.u_d = desired.u;
  qp.r_d = desired.r;
  qp.w_u = p.weight_u;
  qp.w_r = p.weight_r;
  return qp;
}

VelocityCommand brake(const VelocityCommand& previous, const FilterParams& p, double period) {
  return {braked(previous.u, p.max_u, p.max_du * period), braked(previous.r, p.max_r, p.max_dr * period)};
}

void filter_constraints(const Pose2& pose, const VelocityCommand& previous, const ObstacleSet& obstacles,
                        std::span<const RowSegment> rows, const FilterParams& p, double period,
                        FilterConstraints& out) {
  out.planes.count = 0;
  out.min_barrier = kInf;
  const auto add = [&](const Barrier& b) {
    const double margin = b.margin == Barrier::Margin::closing ? closing_margin(b, previous, p)
                                                                : braking_margin(previous, b.lever, p);
    out.min_barrier = std::min(out.min_barrier, b.h - margin);
    out.planes.push(barrier_constraint(b, previous, p, period));
  };
  const auto moving = [](const Obstacle& o) { return o.vx != 0.0 || o.vy != 0.0; };
  for (std::size_t i = 0; i < obstacles.count; ++i)
    if (!moving(obstacles.items[i])) add(obstacle_barrier(pose, obstacles.items[i], p.lookahead, p.obstacle_margin));
  const double hx = 0.5 * p.length, hy = 0.5 * p.width;
  const double lever = std::hypot(hx, hy);  // the footprint's points are within its half-diagonal of the centre
  const std::size_t n_rows = std::min(rows.size(), kMaxRows);
  for (std::size_t j = 0; j < n_rows; ++j) {
    const RowSegment& s = rows[j];
    for (const double sx : {-hx, hx})
      for (const double sy : {-hy, hy}) add(corner_barrier(pose, sx, sy, s, p.row_margin, lever));
    add(endpoint_barrier(pose, s.x0, s.y0, p.length, p.width, p.row_margin, lever));
    add(endpoint_barrier(pose, s.x1, s.y1, p.length, p.width, p.row_margin, lever));
  }
  out.moving_from = out.planes.count;
  for (std::size_t i = 0; i < obstacles.count; ++i) {
    const Obstacle& o = obstacles.items[i];
    if (!moving(o)) continue;
    Barrier b = obstacle_barrier(pose, o, p.lookahead, p.obstacle_margin);
    b.margin = Barrier::Margin::closing;
    add(b);
  }
}

namespace {

// The half-planes from `from` on relaxed by sigma (in units of each row's norm), into `relaxed`.
void relax_from(const FilterConstraints& c, std::size_t from, double sigma,
                HalfPlaneSet<kMaxFilterConstraints>& relaxed) {
  relaxed = c.planes;
  for (std::size_t i = from; i < relaxed.count; ++i) {
    HalfPlane& h = relaxed.items[i];
    h.bound -= sigma * std::hypot(h.a_u, h.a_r);
  }
}

// The least relaxation of the half-planes from `from` on that leaves commands: with sigma_max, the largest
// shortfall of any of them at a corner of the box, every box point satisfies them, and the ones before `from` are
// known to leave commands.
QpSolution least_relaxed(const BoxQp& box, const FilterConstraints& c, std::size_t from, double& sigma) {
  double hi = 0.0;
  for (std::size_t i = from; i < c.planes.count; ++i) {
    const HalfPlane& h = c.planes.items[i];
    const double worst = std::min(h.a_u * box.u_lo, h.a_u * box.u_hi) + std::min(h.a_r * box.r_lo, h.a_r * box.r_hi);
    const double norm = std::hypot(h.a_u, h.a_r);
    if (norm > 0.0) hi = std::max(hi, (h.bound - worst) / norm);
  }
  HalfPlaneSet<kMaxFilterConstraints> relaxed;
  double lo = 0.0;
  for (int step = 0; step < 40; ++step) {
    const double mid = 0.5 * (lo + hi);
    relax_from(c, from, mid, relaxed);
    (solve_box_qp(box, relaxed).feasible ? hi : lo) = mid;
  }
  sigma = hi;
  relax_from(c, from, hi, relaxed);
  return solve_box_qp(box, relaxed);
}

}  // namespace

FilterOutput safety_filter(const Pose2& pose, const VelocityCommand& desired, const VelocityCommand& previous,
                           const ObstacleSet& obstacles, std::span<const RowSegment> rows, const FilterParams& p,
                           double period) {
  FilterConstraints c;
  filter_constraints(pose, previous, obstacles, rows, p, period, c);
  FilterOutput out;
  out.min_barrier = c.min_barrier;
  const BoxQp box = reachable_box(desired, previous, p, period);
  QpSolution s = solve_box_qp(box, c.planes);
  std::size_t relaxed_from = c.planes.count;  // the half-planes the backup relaxed (none: the full problem)
  if (!s.feasible) {
    out.backup = true;
    const bool disturbed = p.disturbance_u > 0.0 || p.disturbance_r > 0.0;
    if (solve_box_qp(box, c.planes.items.data(), c.moving_from).feasible) {
      s = least_relaxed(box, c, c.moving_from, out.slack);
      relaxed_from = c.moving_from;
    } else if (disturbed) {  // braking cannot hold a disturbed robot: push back as well as the limits allow
      s = least_relaxed(box, c, 0, out.slack);
      relaxed_from = 0;
    }
    if (!s.feasible) {
      out.slack = kInf;
      out.command = brake(previous, p, period);
      return out;
    }
  }
  out.command = {s.u, s.r};
  for (std::size_t i = 0; i < c.planes.count; ++i) {
    const HalfPlane& h = c.planes.items[i];
    const double room =
        h.a_u * s.u + h.a_r * s.r - h.bound + (i >= relaxed_from ? out.slack * std::hypot(h.a_u, h.a_r) : 0.0);
    // Tight: within the solver's tolerance, scaled back from its unit rows.
    if (room <= 1e-9 * (1.0 + std::hypot(h.a_u, h.a_r))) ++out.active;
  }
  return out;
}

}  // namespace trellis::laws
