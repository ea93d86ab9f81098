#include "io/dds/ros2/sensor_checks.h"

#include <algorithm>
#include <cmath>

#include "io/drivers/geodesy.h"

namespace trellis::dds::ros2 {
namespace {

constexpr double kRelTol = 1e-6;  // relative tolerance of the covariance shape (float64 round-trips exactly)

std::string_view without_slash(std::string_view s) noexcept {
  if (!s.empty() && s.front() == '/') s.remove_prefix(1);
  return s;
}

// a <= b up to the relative tolerance.
bool at_most(double a, double b) noexcept { return a <= b + kRelTol * std::max({1.0, std::abs(a), std::abs(b)}); }

}  // namespace

bool frame_matches(std::string_view got, std::string_view expected) noexcept {
  return expected.empty() || without_slash(got) == without_slash(expected);
}

Verdict check_stamp(const msg::Time& stamp, bool require_nonzero) noexcept {
  if (stamp.nanosec >= 1000000000u) return Verdict::malformed;
  if (require_nonzero && stamp.sec == 0 && stamp.nanosec == 0) return Verdict::malformed;
  return Verdict::accepted;
}

Verdict check_covariance(std::span<const double> c, int n) noexcept {
  const auto un = static_cast<std::size_t>(n);
  if (n <= 0 || c.size() != un * un) return Verdict::malformed;
  if (!failsafe::all_finite(c)) return Verdict::non_finite;
  for (std::size_t i = 0; i < un; ++i) {
    const double cii = c[i * un + i];
    if (cii < 0.0) return Verdict::malformed;
    for (std::size_t j = i + 1; j < un; ++j) {
      const double cij = c[i * un + j];
      const double cji = c[j * un + i];
      if (!at_most(std::abs(cij - cji), 0.0)) return Verdict::malformed;
      if (!at_most(cij * cij, cii * c[j * un + j])) return Verdict::malformed;
    }
  }
  return Verdict::accepted;
}

Verdict check_navsat_status(const msg::NavSatStatus& status, std::uint8_t covariance_type,
                            const NavSatLimits& limits) noexcept {
  if (status.status < msg::navsat::kStatusUnknown || status.status > msg::navsat::kStatusGbasFix)
    return Verdict::malformed;
  if (covariance_type > msg::navsat::kCovarianceKnown) return Verdict::malformed;
  if (status.status < msg::navsat::kStatusFix || status.status < limits.min_status) return Verdict::out_of_range;
  if (limits.require_service && status.service == msg::navsat::kServiceUnknown) return Verdict::out_of_range;
  return Verdict::accepted;
}

Verdict check_navsat_fix(const msg::NavSatFix& fix, const NavSatLimits& limits) noexcept {
  const Verdict s = check_navsat_status(fix.status, fix.position_covariance_type, limits);
  if (s != Verdict::accepted) return s;
  const double lla[3] = {fix.latitude, fix.longitude, fix.altitude};
  if (!failsafe::all_finite(lla)) return Verdict::non_finite;
  if (std::abs(fix.latitude) > 90.0 || std::abs(fix.longitude) > 180.0 || std::abs(fix.altitude) > 1e5)
    return Verdict::out_of_range;
  const std::span<const double> c(fix.position_covariance, 9);
  if (fix.position_covariance_type == msg::navsat::kCovarianceUnknown)
    return limits.max_horizontal_std > 0.0 ? Verdict::out_of_range : Verdict::accepted;
  const Verdict cv = check_covariance(c, 3);
  if (cv != Verdict::accepted) return cv;
  if (fix.position_covariance_type == msg::navsat::kCovarianceDiagonalKnown)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (i != j && c[static_cast<std::size_t>(3 * i + j)] != 0.0) return Verdict::malformed;
  // ENU covariance (REP 145): east and north variances on the diagonal.
  if (limits.max_horizontal_std > 0.0 &&
      std::sqrt(std::max(c[0], c[4])) > limits.max_horizontal_std)
    return Verdict::out_of_range;
  return Verdict::accepted;
}

Verdict check_imu(const msg::Imu& imu, double quaternion_tolerance) noexcept {
  const double vectors[10] = {imu.orientation.x,         imu.orientation.y,         imu.orientation.z,
                              imu.orientation.w,         imu.angular_velocity.x,    imu.angular_velocity.y,
                              imu.angular_velocity.z,    imu.linear_acceleration.x, imu.linear_acceleration.y,
                              imu.linear_acceleration.z};
  if (!failsafe::all_finite(vectors)) return Verdict::non_finite;
  const std::span<const double> covariances[3] = {std::span<const double>(imu.orientation_covariance, 9),
                                                  std::span<const double>(imu.angular_velocity_covariance, 9),
                                                  std::span<const double>(imu.linear_acceleration_covariance, 9)};
  for (const auto& c : covariances)
    if (!failsafe::all_finite(c)) return Verdict::non_finite;
  if (covariances[0][0] == -1.0) return Verdict::malformed;  // no orientation estimate: nothing to read a yaw from
  for (const auto& c : covariances) {
    if (c[0] == -1.0) continue;  // this quantity is not provided
    const Verdict v = check_covariance(c, 3);
    if (v != Verdict::accepted) return v;
  }
  const auto& q = imu.orientation;
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (norm == 0.0) return Verdict::malformed;
  if (std::abs(norm - 1.0) > quaternion_tolerance) return Verdict::out_of_range;
  return Verdict::accepted;
}

Verdict check_odometry(const msg::Odometry& odom, const failsafe::PoseLimits& limits,
                       failsafe::PlanarPose& out) noexcept {
  const auto& p = odom.pose.pose;
  failsafe::PlanarPose candidate;
  const Verdict v = failsafe::check_pose(p.position.x, p.position.y, p.position.z, p.orientation.x,
                                         p.orientation.y, p.orientation.z, p.orientation.w, limits, candidate);
  if (v != Verdict::accepted) return v;
  const auto& t = odom.twist.twist;
  const double twist[6] = {t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z};
  if (!failsafe::all_finite(twist)) return Verdict::non_finite;
  for (const double* c : {odom.pose.covariance, odom.twist.covariance}) {
    const Verdict cv = check_covariance(std::span<const double>(c, 36), 6);
    if (cv != Verdict::accepted) return cv;
  }
  out = candidate;
  return Verdict::accepted;
}

Verdict check_transform(const msg::Transform& tf, const failsafe::PoseLimits& limits,
                        failsafe::PlanarPose& out) noexcept {
  return failsafe::check_pose(tf.translation.x, tf.translation.y, tf.translation.z, tf.rotation.x, tf.rotation.y,
                              tf.rotation.z, tf.rotation.w, limits, out);
}

double orchard_heading(double yaw_enu, double declination, double theta_rows, double mounting_yaw) noexcept {
  return drivers::geodesy::wrap_pi(yaw_enu - declination - theta_rows - mounting_yaw);
}

failsafe::PlanarPose compose_planar(const failsafe::PlanarPose& frame,
                                    const failsafe::PlanarPose& in_frame) noexcept {
  const double c = std::cos(frame.psi);
  const double s = std::sin(frame.psi);
  failsafe::PlanarPose out;
  out.x = frame.x + c * in_frame.x - s * in_frame.y;
  out.y = frame.y + s * in_frame.x + c * in_frame.y;
  out.psi = drivers::geodesy::wrap_pi(frame.psi + in_frame.psi);
  return out;
}

}  // namespace trellis::dds::ros2
