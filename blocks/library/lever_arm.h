// A point fixed on the robot's body (a GNSS antenna) at lever arm a in the body frame (x ahead, y left), from the
// robot's reference point, the point whose pose the plant and the controller use. Frames as in Fig. 2. Shared by
// the world's GNSS model (truth -> antenna) and the controller's pose assembly (antenna -> pose).
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "blocks/library/types.h"

namespace trellis::laws {

// Antenna position of a robot at `pose`: p + R(psi) a.
inline Eigen::Vector2d antenna_position(const Pose2& pose, const Eigen::Vector2d& lever_arm) noexcept {
  const double c = std::cos(pose.psi), s = std::sin(pose.psi);
  return {pose.x + c * lever_arm.x() - s * lever_arm.y(), pose.y + s * lever_arm.x() + c * lever_arm.y()};
}

}  // namespace trellis::laws
