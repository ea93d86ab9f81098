// The safety filter after the blend (docs/safety.md): the command closest to the blended one that keeps every
// obstacle's safe circle and every tree row clear of the robot under the actuator limits, or, when no command
// can, the backup: brake at the largest rates. Pure function, no allocation.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "blocks/controller/safety/cbf.h"
#include "blocks/controller/safety/filter_barriers.h"
#include "blocks/controller/safety/filter_liveness.h"
#include "blocks/controller/safety/filter_qp.h"

namespace trellis::laws {

inline constexpr std::size_t kMaxRows = 32;
// One barrier per obstacle, six per row (four footprint corners against the segment, its two ends against the
// footprint: the distance of two convex polygons is attained at a vertex of one of them), four half-planes per
// barrier (BarrierConstraint::half_planes); those met on the whole reachable box are left out.
inline constexpr std::size_t kMaxFilterBarriers = kMaxObstacles + 6 * kMaxRows;
inline constexpr std::size_t kMaxFilterConstraints = 4 * kMaxFilterBarriers;

struct FilterOutput {
  VelocityCommand command;     // the filtered command
  std::size_t active = 0;      // half-planes tight at the command
  bool backup = false;         // the constrained problem had no solution: the command is a backup
  double slack = 0.0;          // on backup, how far the half-planes were relaxed (scaled rows; +inf when the
                               // robot brakes); else 0
  double min_barrier = kInf;   // min over the barriers of H = h - M(w_prev) [m]; >= 0 is the invariant
  int liveness = 0;  // 0: the nominal's projection; 1: the slide's (Eq. S2); 2: the escape's (Eq. S3); 3: the brake
};

// The half-planes of one tick: the static obstacles' and the rows' first, the moving obstacles' from
// `moving_from` on.
struct FilterConstraints {
  HalfPlaneSet<kMaxFilterConstraints> planes;
  std::size_t moving_from = 0;
  double min_barrier = kInf;  // min over the barriers of H = h - M(w_prev) [m]
  // For the liveness step: each half-plane's barrier, and each barrier's margin H and world normal.
  std::array<std::uint16_t, kMaxFilterConstraints> owner{};
  struct Kept {
    double H = kInf, nx = 0.0, ny = 0.0, ox = 0.0, oy = 0.0;
  };
  std::array<Kept, kMaxFilterBarriers> barriers{};
  std::size_t barrier_count = 0;
};

// The command the actuators can reach in one period from `previous` (rate limits) within the magnitude limits:
// the box of the problem, with the weights and the target `desired`.
BoxQp reachable_box(const VelocityCommand& desired, const VelocityCommand& previous, const FilterParams& p,
                    double period);

// The backup: both u and r brought toward 0 at the largest rates (and within the magnitude limits).
VelocityCommand brake(const VelocityCommand& previous, const FilterParams& p, double period);

// The half-planes of every obstacle and row at this pose and previous command. An obstacle with a non-zero
// velocity is a moving one, with the closing margin (closing_margin) instead of the braking margin.
void filter_constraints(const Pose2& pose, const VelocityCommand& previous, const ObstacleSet& obstacles,
                        std::span<const RowSegment> rows, const FilterParams& p, double period,
                        FilterConstraints& out);

// The filter: minimise weight_u (u - u_d)^2 + weight_r (r - r_d)^2 over the reachable box and every barrier's
// half-plane. When that set is empty, the backup (docs/safety.md, "The backup"):
//   1. if the static obstacles' and rows' half-planes leave commands, the one closest to the blended command
//      among those that relax the moving obstacles' half-planes by the least common amount sigma (bisection on
//      sigma, 40 steps: a bounded number of solves);
//   2. otherwise, with a disturbance bound given (disturbance_u or _r > 0), which braking cannot hold, the same
//      with every half-plane relaxed; without one, the brake.
// Liveness (docs/safety.md, "Liveness"): when the solution's surge speed falls below slide_fraction of the
// reachable nominal one, the problem is solved again with the slide's target along the binding barrier (the tight
// one with the least margin) towards `goal` (slide_target); if that does not move the robot, with the escape's
// (escape_target); if neither does, with no moving obstacle near and no disturbance bound, the brake. The
// constraints are the same in every solve: the guarantee does not depend on the target.
// `previous` is the command of the last period (the filter's own output), `period` the control period T > 0.
// At most kMaxRows rows are used.
FilterOutput safety_filter(const Pose2& pose, const VelocityCommand& desired, const VelocityCommand& previous,
                           const ObstacleSet& obstacles, std::span<const RowSegment> rows, const FilterParams& p,
                           double period, const FilterGoal& goal = {});

}  // namespace trellis::laws
