#include "blocks/world/sensors/sensor_models.h"

#include "blocks/library/angles.h"
#include "blocks/world/sensors/noise.h"

namespace trellis::laws {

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

}  // namespace trellis::laws
