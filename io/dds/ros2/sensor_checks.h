// Validation of the ROS 2 sensor messages that feed the pose assembly (sensor_msgs/NavSatFix, sensor_msgs/Imu,
// nav_msgs/Odometry, tf2_msgs/TFMessage), and the planar laws the readers apply to accepted samples. Pure
// functions: no state, no clock, no allocation. Each check answers a failsafe::Verdict, so the reader blocks count
// rejections the way every DDS reader does (docs/dds.md, "ROS 2 sensors").
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "blocks/controller/failsafe/failsafe.h"
#include "io/dds/messages.h"

namespace trellis::dds::ros2 {

using failsafe::Verdict;

// ---- fields shared by every message ---------------------------------------------------------------------------

// A ROS frame id equals the expected one, ignoring one leading '/' on either (tf2 strips it). An empty
// `expected` accepts any frame.
bool frame_matches(std::string_view got, std::string_view expected) noexcept;

// builtin_interfaces/Time: nanosec must lie in [0, 1e9) (malformed otherwise); with `require_nonzero`, the all-zero
// stamp of an unset header is malformed too.
Verdict check_stamp(const msg::Time& stamp, bool require_nonzero) noexcept;

// A row-major n x n covariance (n = 3 or 6) has a valid shape: every element finite (non_finite otherwise); the
// diagonal non-negative, the matrix symmetric and every |c_ij| <= sqrt(c_ii c_jj) (the 2 x 2 principal minors of a
// positive semi-definite matrix), each within a relative tolerance of 1e-6 (malformed otherwise). The all-zero
// matrix (ROS's "covariance unknown") passes.
Verdict check_covariance(std::span<const double> c, int n) noexcept;

// ---- sensor_msgs/NavSatFix ------------------------------------------------------------------------------------

struct NavSatLimits {
  std::int8_t min_status = msg::navsat::kStatusFix;  // STATUS_FIX: any fix; SBAS/GBAS_FIX: augmented only
  bool require_service = true;  // SERVICE_UNKNOWN (0) with a fix is taken for a zero-initialised message
  double max_horizontal_std = 0.0;  // m; > 0: reject fixes whose larger of sigma_east, sigma_north exceeds it
};

// The fix's status and service: status outside [STATUS_UNKNOWN, STATUS_GBAS_FIX], or a covariance type outside
// [UNKNOWN, KNOWN], is malformed; a status below min_status (STATUS_UNKNOWN and STATUS_NO_FIX always are) is
// out_of_range; with require_service, SERVICE_UNKNOWN is out_of_range (a receiver with a fix knows which
// constellation it used: a status of 0 with service 0 is what a zero-initialised sample reads).
Verdict check_navsat_status(const msg::NavSatStatus& status, std::uint8_t covariance_type,
                            const NavSatLimits& limits) noexcept;

// Latitude, longitude and altitude finite (non_finite), |lat| <= 90 deg, |lon| <= 180 deg, |alt| <= 1e5 m
// (out_of_range); the covariance checked with check_covariance unless its type is COVARIANCE_TYPE_UNKNOWN (whose
// values ROS leaves undefined), off-diagonal elements zero for COVARIANCE_TYPE_DIAGONAL_KNOWN (malformed), and the
// horizontal standard deviation gate of `limits`. A fix whose covariance type is UNKNOWN fails a gate > 0
// (out_of_range): it cannot show that it is good enough.
Verdict check_navsat_fix(const msg::NavSatFix& fix, const NavSatLimits& limits) noexcept;

// ---- sensor_msgs/Imu ------------------------------------------------------------------------------------------

// Every vector and covariance finite (non_finite); orientation_covariance[0] = -1 (ROS: "no orientation
// estimate") is malformed, as is a zero quaternion; a quaternion norm off 1 by more than `quaternion_tolerance` is
// out_of_range; each covariance not marked -1 passes check_covariance.
Verdict check_imu(const msg::Imu& imu, double quaternion_tolerance) noexcept;

// ---- nav_msgs/Odometry and geometry_msgs/Transform -----------------------------------------------------------

// The pose as failsafe::check_pose judges it (finite, |x|, |y|, |z| and the quaternion against `limits`), the
// twist finite, both 6 x 6 covariances by check_covariance. The planar pose of the accepted sample goes to `out`.
Verdict check_odometry(const msg::Odometry& odom, const failsafe::PoseLimits& limits,
                       failsafe::PlanarPose& out) noexcept;
// A transform's translation and rotation, as check_pose judges a pose.
Verdict check_transform(const msg::Transform& tf, const failsafe::PoseLimits& limits,
                        failsafe::PlanarPose& out) noexcept;

// ---- planar laws ----------------------------------------------------------------------------------------------

// The heading in the orchard frame of a yaw counter-clockwise from east (ROS REP 103/145: an IMU's orientation
// is in ENU), as drivers.imu_heading computes it (io/drivers/heading_decoder.h):
//   psi = wrap(yaw_enu - declination - theta_rows - mounting_yaw), wrapped to (-pi, pi].
double orchard_heading(double yaw_enu, double declination, double theta_rows, double mounting_yaw) noexcept;

// A planar pose given in a frame F, expressed in the orchard frame, where `frame` is F's own pose in the orchard
// frame (origin x0, y0 and rotation psi0):  x = x0 + cos(psi0) x_F - sin(psi0) y_F,
// y = y0 + sin(psi0) x_F + cos(psi0) y_F,  psi = wrap(psi0 + psi_F).
failsafe::PlanarPose compose_planar(const failsafe::PlanarPose& frame, const failsafe::PlanarPose& in_frame) noexcept;

}  // namespace trellis::dds::ros2
