// Plain value types shared by the laws. SI units; frames as in the paper's Fig. 2 (X forward, Y left, Z up).
#pragma once

#include <limits>

namespace trellis::laws {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// Planar pose of the robot or of the reference, Eq. (3)/(4): position [m], heading psi [rad] about Z up.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double psi = 0.0;
};

// A waypoint of a path (the reference trajectory's, a mission's) [m], world frame.
struct Waypoint {
  double x = 0.0;
  double y = 0.0;
};

// A unicycle velocity command, Eq. (3): surge speed u [m/s] and yaw rate r [rad/s] (counter-clockwise > 0).
// Used for u_c, u_lambda, u_o, u_a, u_h and the blended u of the paper.
struct VelocityCommand {
  double u = 0.0;
  double r = 0.0;
};

}  // namespace trellis::laws
