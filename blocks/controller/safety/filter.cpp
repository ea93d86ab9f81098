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

namespace {

// A half-plane met at the box's four corners is met on the whole box: it cannot change the problem's solution.
bool redundant_on(const BoxQp& box, const HalfPlane& h) {
  const double worst = std::min(h.a_u * box.u_lo, h.a_u * box.u_hi) + std::min(h.a_r * box.r_lo, h.a_r * box.r_hi);
  return worst >= h.bound;
}

}  // namespace

void filter_constraints(const Pose2& pose, const VelocityCommand& previous, const ObstacleSet& obstacles,
                        std::span<const RowSegment> rows, const FilterParams& p, double period,
                        FilterConstraints& out) {
  out.planes.count = 0;
  out.barrier_count = 0;
  out.min_barrier = kInf;
  const BoxQp box = reachable_box({}, previous, p, period);
  const auto add = [&](const Barrier& b) {
    const double margin = b.margin == Barrier::Margin::closing ? closing_margin(b, previous, p)
                                                                : braking_margin(previous, b.lever, p);
    out.min_barrier = std::min(out.min_barrier, b.h - margin);
    const std::size_t k = out.barrier_count++;
    out.barriers[k] = {b.h - margin, b.nx, b.ny, b.ox, b.oy};
    for (const HalfPlane& h : barrier_constraint(b, previous, p, period).half_planes()) {
      if (redundant_on(box, h)) continue;
      out.owner[out.planes.count] = static_cast<std::uint16_t>(k);
      out.planes.push(h);
    }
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
    // A row's end is passed round its outside: away from the row, along it.
    const double len = std::hypot(s.x1 - s.x0, s.y1 - s.y0), dx = len > 0.0 ? (s.x1 - s.x0) / len : 0.0,
                 dy = len > 0.0 ? (s.y1 - s.y0) / len : 0.0;
    Barrier start = endpoint_barrier(pose, s.x0, s.y0, p.length, p.width, p.row_margin, lever);
    start.ox = -dx, start.oy = -dy;
    add(start);
    Barrier end = endpoint_barrier(pose, s.x1, s.y1, p.length, p.width, p.row_margin, lever);
    end.ox = dx, end.oy = dy;
    add(end);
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

// How far half-plane h falls short at the box point that suits it best (in units of its row's norm): 0 if some
// reachable command meets it on its own, else the least relaxation that lets one.
double own_shortfall(const BoxQp& box, const HalfPlane& h) {
  const double best = std::max(h.a_u * box.u_lo, h.a_u * box.u_hi) + std::max(h.a_r * box.r_lo, h.a_r * box.r_hi);
  const double norm = std::hypot(h.a_u, h.a_r);
  return norm > 0.0 ? std::max(0.0, (h.bound - best) / norm) : 0.0;
}

// Relaxes the half-planes from `from` on: each by its own shortfall (none for a half-plane that some command
// meets), then all of them by a common sigma on top (in units of each row's norm).
void relax_from(const FilterConstraints& c, const BoxQp& box, std::size_t from, double sigma,
                HalfPlaneSet<kMaxFilterConstraints>& relaxed) {
  relaxed = c.planes;
  for (std::size_t i = from; i < relaxed.count; ++i) {
    HalfPlane& h = relaxed.items[i];
    h.bound -= (own_shortfall(box, c.planes.items[i]) + sigma) * std::hypot(h.a_u, h.a_r);
  }
}

// The least relaxation of the half-planes from `from` on that leaves commands (docs/safety.md, "The backup"):
// first each one that no reachable command meets on its own is relaxed by exactly its shortfall, the others not
// at all; if that leaves commands, done (sigma = 0); otherwise the ones that conflict are relaxed by the least
// common sigma on top (bisection: with sigma_max, the largest shortfall of any of them at a corner of the box,
// every box point meets them, and the ones before `from` are known to leave commands).
QpSolution least_relaxed(const BoxQp& box, const FilterConstraints& c, std::size_t from, double& sigma) {
  HalfPlaneSet<kMaxFilterConstraints> relaxed;
  relax_from(c, box, from, 0.0, relaxed);
  sigma = 0.0;
  if (const QpSolution own = solve_box_qp(box, relaxed); own.feasible) return own;
  double hi = 0.0;
  for (std::size_t i = from; i < relaxed.count; ++i) {
    const HalfPlane& h = relaxed.items[i];
    const double worst = std::min(h.a_u * box.u_lo, h.a_u * box.u_hi) + std::min(h.a_r * box.r_lo, h.a_r * box.r_hi);
    const double norm = std::hypot(h.a_u, h.a_r);
    if (norm > 0.0) hi = std::max(hi, (h.bound - worst) / norm);
  }
  double lo = 0.0;
  for (int step = 0; step < 40; ++step) {
    const double mid = 0.5 * (lo + hi);
    relax_from(c, box, from, mid, relaxed);
    (solve_box_qp(box, relaxed).feasible ? hi : lo) = mid;
  }
  sigma = hi;
  relax_from(c, box, from, hi, relaxed);
  return solve_box_qp(box, relaxed);
}

}  // namespace

namespace {

// The least motion that counts as a way past (docs/safety.md, "Liveness"): 5 cm/s or 0.1 rad/s, or half of
// what one period's rate step reaches from rest if that is less.
VelocityCommand least_motion(const FilterParams& p, double period) {
  return {std::min(0.05, 0.5 * p.max_du * period), std::min(0.1, 0.5 * p.max_dr * period)};
}

bool tight(const HalfPlane& h, const QpSolution& s) {
  // Within the solver's tolerance, scaled back from its unit rows.
  return h.a_u * s.u + h.a_r * s.r - h.bound <= 1e-9 * (1.0 + std::hypot(h.a_u, h.a_r));
}

// The barrier that binds the solution: of those with a half-plane tight at it, the one with the least margin H
// (the first such in the constraints' fixed order on a tie); nullptr if none is tight.
const FilterConstraints::Kept* binding_barrier(const FilterConstraints& c, const QpSolution& s) {
  const FilterConstraints::Kept* best = nullptr;
  for (std::size_t i = 0; i < c.planes.count; ++i) {
    if (!tight(c.planes.items[i], s)) continue;
    const FilterConstraints::Kept& k = c.barriers[c.owner[i]];
    if (!(k.nx != 0.0 || k.ny != 0.0)) continue;
    if (best == nullptr || k.H < best->H) best = &k;
  }
  return best;
}

BoxQp with_target(BoxQp box, const VelocityCommand& target) {
  box.u_d = target.u;
  box.r_d = target.r;
  return box;
}

}  // namespace

FilterOutput safety_filter(const Pose2& pose, const VelocityCommand& desired, const VelocityCommand& previous,
                           const ObstacleSet& obstacles, std::span<const RowSegment> rows, const FilterParams& p,
                           double period, const FilterGoal& goal) {
  FilterConstraints c;
  filter_constraints(pose, previous, obstacles, rows, p, period, c);
  FilterOutput out;
  out.min_barrier = c.min_barrier;
  const BoxQp box = reachable_box(desired, previous, p, period);
  QpSolution s = solve_box_qp(box, c.planes);
  if (!s.feasible) {
    out.backup = true;
    const bool disturbed = p.disturbance_u > 0.0 || p.disturbance_r > 0.0;
    if (solve_box_qp(box, c.planes.items.data(), c.moving_from).feasible) {
      s = least_relaxed(box, c, c.moving_from, out.slack);
    } else if (disturbed) {  // braking cannot hold a disturbed robot: push back as well as the limits allow
      s = least_relaxed(box, c, 0, out.slack);
    }
    if (!s.feasible) {
      out.slack = kInf;
      out.command = brake(previous, p, period);
      return out;
    }
  } else if (const double nominal_u = std::min(desired.u, p.max_u);
             p.slide_fraction > 0.0 && nominal_u > 0.0 && s.u < p.slide_fraction * nominal_u) {
    // Held up: the same constraints, a target that slides along what binds (Eq. S2), else backs away (Eq. S3).
    // A slide or an escape slower than least_motion is no way past: a robot with no passage comes to rest
    // instead of creeping in its pocket.
    const VelocityCommand least = least_motion(p, period);
    const auto moves = [&least](const QpSolution& q) { return std::abs(q.u) >= least.u || std::abs(q.r) >= least.r; };
    if (const FilterConstraints::Kept* k = binding_barrier(c, s)) {
      const SlideBarrier bound{k->nx, k->ny, k->ox, k->oy};
      if (const QpSolution slid = solve_box_qp(with_target(box, slide_target(pose, desired, bound, goal, p)),
                                               c.planes);
          slid.feasible && moves(slid)) {
        s = slid;
        out.liveness = 1;
      } else if (const QpSolution away = p.escape_speed > 0.0
                                            ? solve_box_qp(with_target(box, escape_target(pose, k->nx, k->ny, p)),
                                                           c.planes)
                                            : QpSolution{};
                 away.feasible && moves(away)) {
        s = away;
        out.liveness = 2;
      } else if (c.moving_from == c.planes.count && !(p.disturbance_u > 0.0 || p.disturbance_r > 0.0)) {
        // No way past and nothing that moves near (no moving obstacle's half-plane kept) and no disturbance:
        // the robot comes to rest, by the brake, which never shrinks a static margin (the backup's proof, (ii)).
        out.command = brake(previous, p, period);
        out.liveness = 3;
        return out;
      }
    }
  }
  out.command = {s.u, s.r};
  for (std::size_t i = 0; i < c.planes.count; ++i)
    if (tight(c.planes.items[i], s)) ++out.active;
  return out;
}

}  // namespace trellis::laws
