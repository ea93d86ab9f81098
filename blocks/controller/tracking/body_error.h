// Body-frame tracking error, Eq. (7).
#pragma once

#include "blocks/library/types.h"

namespace trellis::laws {

// Tracking error of the paper's Eq. (7), expressed in the robot's body frame B:
// x [m] ahead of the robot, y [m] to its left, psi [rad] in (-pi, pi] (desired minus actual heading).
struct BodyError {
  double x = 0.0;    // x~_b
  double y = 0.0;    // y~_b
  double psi = 0.0;  // psi~_b
};

// Eq. (7): x~ = x_d - x, y~ = y_d - y, psi~ = psi_d - psi (wrapped), rotated into the body frame:
//   x~_b =  x~ cos(psi) + y~ sin(psi)
//   y~_b = -x~ sin(psi) + y~ cos(psi)
//   psi~_b = psi~
BodyError body_frame_error(const Pose2& desired, const Pose2& actual);

// Planar norm of the body-frame position error ||e_xy|| = sqrt(x~_b^2 + y~_b^2) [m], used by Eqs. (42)-(43);
// equal to the world-frame error of Eq. (47) because (7) is a rotation.
double planar_error_norm(const BodyError& e);

}  // namespace trellis::laws
