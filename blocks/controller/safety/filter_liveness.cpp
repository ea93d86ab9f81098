#include "blocks/controller/safety/filter_liveness.h"

#include <algorithm>
#include <cmath>

namespace trellis::laws {

VelocityCommand lookahead_command(const Pose2& pose, double vx, double vy, const FilterParams& p) {
  const double ce = std::cos(pose.psi), se = std::sin(pose.psi);
  return {vx * ce + vy * se, std::clamp((-vx * se + vy * ce) / p.lookahead, -p.max_r, p.max_r)};
}

VelocityCommand slide_target(const Pose2& pose, const VelocityCommand& desired, const SlideBarrier& barrier,
                             const FilterGoal& goal, const FilterParams& p) {
  const double nx = barrier.nx, ny = barrier.ny;
  const double ce = std::cos(pose.psi), se = std::sin(pose.psi);
  const double vx = desired.u * ce - p.lookahead * desired.r * se;  // v_d = u_d e + l r_d e_perp
  const double vy = desired.u * se + p.lookahead * desired.r * ce;
  const double into = vx * nx + vy * ny;
  if (!(into < 0.0)) return desired;
  const double tx = -ny, ty = nx;  // the left tangent, J n
  double side = 0.0;
  if (const double round = tx * barrier.ox + ty * barrier.oy; round != 0.0) side = round > 0.0 ? 1.0 : -1.0;
  if (side == 0.0 && goal.known) {
    const double gx = goal.x - pose.x, gy = goal.y - pose.y;
    const double along = tx * gx + ty * gy;
    if (std::abs(along) > 0.05 * std::hypot(gx, gy)) side = along > 0.0 ? 1.0 : -1.0;
  }
  if (side == 0.0) {
    const double own = tx * vx + ty * vy;
    const double left = -tx * se + ty * ce;  // t . e_perp: > 0 when J n is on the robot's left
    side = own != 0.0 ? (own > 0.0 ? 1.0 : -1.0) : (left >= 0.0 ? 1.0 : -1.0);  // head-on: the robot's left
  }
  const double speed = std::hypot(vx, vy);
  return lookahead_command(pose, side * speed * tx, side * speed * ty, p);
}

VelocityCommand escape_target(const Pose2& pose, double nx, double ny, const FilterParams& p) {
  return lookahead_command(pose, p.escape_speed * nx, p.escape_speed * ny, p);
}

}  // namespace trellis::laws
