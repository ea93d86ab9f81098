// Sensor models of the Husky's localisation (Sec. IV-F, Sec. V-A) and the pose assembly that turns their
// readings into the pose the controller reads: the paper's "simple custom ROS node" that combines the RTK GNSS
// position (10 Hz, 20 mm) with the IMU heading (200 Hz) through a fixed transform, without filtering.
//
// Pure functions, no allocation, no state: the blocks (gnss_block.cpp, imu_heading_block.cpp,
// pose_assembly_block.cpp) keep the held values and the timing. Frames as in Fig. 2 (X forward, Y left, Z up);
// the lever arm is in the body frame (x ahead, y left) from the robot's reference point (the point whose pose
// the plant and the controller use) to the GNSS antenna.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include "blocks/common/types.h"

namespace trellis::laws {

// Fix quality as in the NMEA GGA sentence (what the ArduSimple receiver reports).
enum class FixQuality : int { none = 0, rtk_fixed = 4, rtk_float = 5 };

// A half-open time interval [start, end) [s].
struct TimeWindow {
  double start = 0.0;
  double end = 0.0;
};

// Whether t lies in any of the windows.
bool in_any_window(std::span<const TimeWindow> windows, double t) noexcept;

// Antenna position of a robot at `pose`: p + R(psi) a.
Eigen::Vector2d antenna_position(const Pose2& pose, const Eigen::Vector2d& lever_arm) noexcept;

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

// ---- pose assembly ----

// The last accepted sample of one source (GNSS position or IMU heading).
struct HeldSource {
  bool has = false;  // a sample was ever accepted
  double stamp = 0.0;  // [s] time of validity of the held sample
};

// Whether an incoming sample replaces the held one: it must be flagged valid, have finite values and a finite
// stamp, and not be older than the held sample (out-of-order or repeated old messages are ignored; the same
// stamp again is accepted, so a source held between its own sample hits keeps its sample).
bool accepts_sample(const HeldSource& held, bool valid, bool values_finite, double stamp) noexcept;

// Age of the held sample at time t [s]: t - stamp, +inf when nothing was ever accepted.
double sample_age(const HeldSource& held, double t) noexcept;

// A source is fresh when its age is at most its deadline. Never fresh when nothing was accepted (age +inf)
// or the age is NaN. A stamp from the future (negative age, clock skew) counts as fresh.
bool is_fresh(double age, double deadline) noexcept;

// The staleness verdict of the pose: stale when either source is not fresh.
bool pose_is_stale(double gnss_age, double gnss_deadline, double imu_age, double imu_deadline) noexcept;

// The pose from the antenna position and the IMU heading: psi = wrap(heading + heading_offset),
// (x, y) = antenna - R(psi) a (the fixed transform of Sec. IV-F).
Pose2 assemble_pose(const Eigen::Vector2d& antenna, double heading, double heading_offset,
                    const Eigen::Vector2d& lever_arm) noexcept;

}  // namespace trellis::laws
