// Sensor models of the Husky's localisation (Sec. IV-F, Sec. V-A): the RTK GNSS position (10 Hz, 20 mm) and the
// IMU heading (200 Hz), as a simulation produces them. The controller's side, which assembles their readings
// into a pose, is blocks/controller/estimation/pose_assembly.h.
//
// Pure functions, no allocation, no state: the blocks (gnss_block.cpp, imu_heading_block.cpp) keep the held
// values and the timing. Frames as in Fig. 2 (X forward, Y left, Z up);
// the lever arm is in the body frame (x ahead, y left) from the robot's reference point (the point whose pose
// the plant and the controller use) to the GNSS antenna.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include "blocks/library/held_sample.h"
#include "blocks/library/lever_arm.h"
#include "blocks/library/time_window.h"
#include "blocks/library/types.h"

namespace trellis::laws {

// Fix quality as in the NMEA GGA sentence (what the ArduSimple receiver reports).
enum class FixQuality : int { none = 0, rtk_fixed = 4, rtk_float = 5 };

// ---- GNSS ----

struct GnssNoise {
  double fixed_std = 0.02;  // [m] per horizontal axis with RTK fixed (Sec. IV-F: 20 mm)
  double float_std = 0.1;   // [m] per axis with RTK float (Sec. VI-B4 quotes 0.1 m)
};

struct GnssFix {
  Eigen::Vector2d position{0.0, 0.0};  // [m] measured antenna position
  FixQuality quality = FixQuality::none;
};

// One GNSS epoch: the antenna position of `truth` with independent Gaussian noise on x and y, drawn from
// noise streams 0 and 1 of `seed` at counter `epoch`. `quality` is what the receiver has at that epoch
// (none: the position is not a measurement and is returned unchanged as `held`). A non-finite truth gives
// quality none as well.
GnssFix gnss_measure(const Pose2& truth, const Eigen::Vector2d& lever_arm, FixQuality quality, const GnssNoise& noise,
                     std::uint64_t seed, std::uint64_t epoch, const Eigen::Vector2d& held) noexcept;

// ---- IMU heading ----

// The IMU's heading output: wrap(psi + bias + N(0, noise_std^2)), noise from stream 0 of `seed` at `sample`.
// Non-finite psi gives NaN (the block reports it as invalid).
double imu_heading_measure(double psi, double bias, double noise_std, std::uint64_t seed,
                           std::uint64_t sample) noexcept;

}  // namespace trellis::laws
