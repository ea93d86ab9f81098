#include "blocks/sensors/sensor_models.h"

#include "blocks/common/angles.h"
#include "blocks/sensors/noise.h"

namespace trellis::laws {

bool in_any_window(std::span<const TimeWindow> windows, double t) noexcept {
  for (const TimeWindow& w : windows) {
    if (t >= w.start && t < w.end) {
      return true;
    }
  }
  return false;
}

Eigen::Vector2d antenna_position(const Pose2& pose, const Eigen::Vector2d& lever_arm) noexcept {
  const double c = std::cos(pose.psi), s = std::sin(pose.psi);
  return {pose.x + c * lever_arm.x() - s * lever_arm.y(), pose.y + s * lever_arm.x() + c * lever_arm.y()};
}

GnssFix gnss_measure(const Pose2& truth, const Eigen::Vector2d& lever_arm, FixQuality quality, const GnssNoise& noise,
                     std::uint64_t seed, std::uint64_t epoch, const Eigen::Vector2d& held) noexcept {
  const bool finite = std::isfinite(truth.x) && std::isfinite(truth.y) && std::isfinite(truth.psi);
  if (quality == FixQuality::none || !finite) {
    return {held, FixQuality::none};
  }
  const double std_dev = quality == FixQuality::rtk_fixed ? noise.fixed_std : noise.float_std;
  const Eigen::Vector2d antenna = antenna_position(truth, lever_arm);
  return {{antenna.x() + std_dev * standard_normal(seed, 0, epoch), antenna.y() + std_dev * standard_normal(seed, 1, epoch)},
          quality};
}

double imu_heading_measure(double psi, double bias, double noise_std, std::uint64_t seed,
                           std::uint64_t sample) noexcept {
  if (!std::isfinite(psi)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return wrap_angle(psi + bias + noise_std * standard_normal(seed, 0, sample));
}

bool accepts_sample(const HeldSource& held, bool valid, bool values_finite, double stamp) noexcept {
  if (!valid || !values_finite || !std::isfinite(stamp)) {
    return false;
  }
  return !held.has || stamp >= held.stamp;
}

double sample_age(const HeldSource& held, double t) noexcept {
  return held.has ? t - held.stamp : std::numeric_limits<double>::infinity();
}

bool is_fresh(double age, double deadline) noexcept { return age <= deadline; }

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
