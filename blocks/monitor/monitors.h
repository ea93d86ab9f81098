// The paper's evaluation metrics as pure functions: the position error (47) and dis2obs (48), with the plain
// clearance to the nearest safe circle that Fig. 16's caption describes, and the actuator-limit flags.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <span>

namespace trellis::laws {

// Eq. (47): ||e_xy|| = sqrt((x - x_d)^2 + (y - y_d)^2) [m], world frame. NaN in, NaN out.
double position_error_norm(double x, double y, double x_d, double y_d) noexcept;

// The obstacle nearest to a point, among the present slots of an obstacle vector [x, y, vx, vy, r_safe] * n
// (a slot is present when r_safe > 0 and x, y, r_safe are finite). "Nearest" is the smallest clearance
// d - r_safe, as for the CBF's nearest obstacle (blocks/controller/safety/cbf.h), so with equal safe radii it is also the
// smallest distance and the smallest q.
struct NearestObstacle {
  int index = -1;                                              // slot, -1 when none is present
  double distance = std::numeric_limits<double>::infinity();   // d = ||p - p_o|| [m]
  double clearance = std::numeric_limits<double>::infinity();  // d - r_safe [m], < 0 inside the safe circle
  double q = std::numeric_limits<double>::infinity();          // d^2 - r_safe^2 [m^2], the q_i of (26), (48)
};
// `obstacles` has 5 numbers per slot; a trailing remainder (width not a multiple of 5) is ignored.
NearestObstacle nearest_obstacle(const Eigen::Vector2d& p, std::span<const double> obstacles) noexcept;

// Eq. (48) as printed: 0 while the CBF is inactive (I <= J), else q of the closest obstacle [m^2]. With no
// obstacle present it is 0. q and the clearance c have the same sign: q = c (c + 2 r_safe).
double dis2obs(bool cbf_active, const NearestObstacle& nearest) noexcept;

// |value| > limit (false for NaN, which the caller reports separately if it wants to).
bool exceeds(double value, double limit) noexcept;

}  // namespace trellis::laws
