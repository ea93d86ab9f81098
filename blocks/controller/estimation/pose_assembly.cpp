#include "blocks/controller/estimation/pose_assembly.h"

#include <cmath>
#include <limits>

#include "blocks/library/angles.h"

namespace trellis::laws {

bool pose_is_stale(double gnss_age, double gnss_deadline, double imu_age, double imu_deadline) noexcept {
  return !(is_fresh(gnss_age, gnss_deadline) && is_fresh(imu_age, imu_deadline));
}

Pose2 assemble_pose(const Eigen::Vector2d& antenna, double heading, double heading_offset,
                    const Eigen::Vector2d& lever_arm) noexcept {
  const double psi = wrap_angle(heading + heading_offset);
  const double c = std::cos(psi), s = std::sin(psi);
  return {antenna.x() - (c * lever_arm.x() - s * lever_arm.y()), antenna.y() - (s * lever_arm.x() + c * lever_arm.y()),
          psi};
}

}  // namespace trellis::laws
