#include "blocks/controller/tracking/body_error.h"

#include <cmath>

#include "blocks/library/angles.h"

namespace trellis::laws {

// Eq. (7)
BodyError body_frame_error(const Pose2& desired, const Pose2& actual) {
  const double ex = desired.x - actual.x;
  const double ey = desired.y - actual.y;
  const double c = std::cos(actual.psi);
  const double s = std::sin(actual.psi);
  return BodyError{ex * c + ey * s, -ex * s + ey * c, angle_difference(desired.psi, actual.psi)};
}

double planar_error_norm(const BodyError& e) { return std::hypot(e.x, e.y); }

}  // namespace trellis::laws
