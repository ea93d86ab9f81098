// The safety filter's way past what binds it (docs/safety.md, "Liveness"): when the barriers cut the nominal
// forward speed, a new target that slides along the binding barrier towards the mission's goal, and, when even
// that leaves the robot stopped, one that backs it away from the barrier. Both act on the look-ahead point
// p = centre + l e, whose velocity p' = u e + l r e_perp is a full-rank map of the command (u, r), so a desired
// velocity of p is a command. Pure functions, no allocation.
#pragma once

#include "blocks/controller/safety/filter_barriers.h"

namespace trellis::laws {

// The point the mission heads for (the tracker's reference position), or none.
struct FilterGoal {
  double x = 0.0, y = 0.0;
  bool known = false;
};

// The command that gives the look-ahead point the velocity (vx, vy) (world frame): u = v . e, r = v . e_perp / l,
// the yaw rate clamped to +-max_r (Eq. S1 of docs/safety.md).
VelocityCommand lookahead_command(const Pose2& pose, double vx, double vy, const FilterParams& p);

// The barrier the slide follows: its world normal n (the direction that increases h) and, where only one way
// leads round it, that way o (a row's end: outward along the row); o = 0 where either side may lead on.
struct SlideBarrier {
  double nx = 0.0, ny = 0.0;
  double ox = 0.0, oy = 0.0;
};

// The slide (Eq. S2): the desired command's look-ahead velocity v_d = u_d e + l r_d e_perp, where it points into
// the binding barrier (v_d . n < 0), turned onto the barrier's tangent with its speed kept: t = +-J n, on the
// side t . o > 0 where the barrier has a way round (a row's end is passed on its outside, never along the row),
// else on the side of the goal, t . g > 0 (g from the centre to the goal); without a goal or with the goal
// straight behind the barrier (|t . g| <= 0.05 |g|), the side of v_d's own tangential part, and in the exactly
// head-on case (none either) the robot's left: a deterministic tie-break (the paper's CBF turns left as well,
// turn_side: left). Where v_d does not point into the barrier, the desired command itself.
VelocityCommand slide_target(const Pose2& pose, const VelocityCommand& desired, const SlideBarrier& barrier,
                             const FilterGoal& goal, const FilterParams& p);

// The escape (Eq. S3): the look-ahead point backed away from the barrier along n at escape_speed (for a barrier
// ahead, a reverse with a turn away from it).
VelocityCommand escape_target(const Pose2& pose, double nx, double ny, const FilterParams& p);

}  // namespace trellis::laws
