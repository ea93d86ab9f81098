// Fail-safe logic of a deployed controller, as pure functions: message validation (non-finite, out of range,
// malformed), sample ages against deadlines, the joystick link-loss rule, and the command gate that turns a stop
// request or a bad command into a zero velocity command. No state, no clock, no allocation: the blocks (the DDS
// readers and writers in io/dds/blocks/, and failsafe.command_gate / failsafe.stick_watchdog here) keep the held
// values and read the time. docs/deploy.md, "Fail-safes".
#pragma once

#include <cstdint>
#include <limits>
#include <span>

#include "blocks/library/held_sample.h"

namespace trellis::failsafe {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- ages and deadlines ---------------------------------------------------------------------------------------

// Age of the held sample [s]: now - received, +inf when nothing was ever received.
double sample_age(bool has_sample, double now_s, double received_s) noexcept;
// A sample is fresh when its age is at most the deadline: laws::is_fresh (blocks/library/held_sample.h).
using laws::is_fresh;

// ---- message validation ---------------------------------------------------------------------------------------

// What the validation of one received message found. Anything but `accepted` means the message is dropped, the
// last valid value is held (and ages), and the rejection is counted.
enum class Verdict : std::uint8_t {
  accepted,
  non_finite,    // a NaN or an infinity in a field that is read
  out_of_range,  // finite, but outside the configured limits
  malformed,     // structurally wrong: too few axes, too many obstacles, a zero quaternion
  late,          // the header stamp is older than the configured largest delay
};
const char* to_string(Verdict v) noexcept;

struct RejectCounts {
  std::uint64_t non_finite = 0;
  std::uint64_t out_of_range = 0;
  std::uint64_t malformed = 0;
  std::uint64_t late = 0;
  std::uint64_t total() const noexcept { return non_finite + out_of_range + malformed + late; }
  void add(Verdict v) noexcept;
};

// True when every value is finite.
bool all_finite(std::span<const double> values) noexcept;
bool all_finite(std::span<const float> values) noexcept;

// Heading psi (rad, in (-pi, pi]) about Z of the unit quaternion (x, y, z, w) (ZYX yaw).
double yaw_of_quaternion(double qx, double qy, double qz, double qw) noexcept;

// A planar pose from a 3-D position and an orientation quaternion (geometry_msgs/Pose).
struct PoseLimits {
  double max_abs_xy = 1.0e4;                // |x|, |y| [m]
  double max_abs_z = 1.0e3;                 // |z| [m]
  double quaternion_norm_tolerance = 0.1;   // | |q| - 1 | allowed (ROS tools normalise to about 1e-6)
};
struct PlanarPose {
  double x = 0.0, y = 0.0, psi = 0.0;
};
Verdict check_pose(double x, double y, double z, double qx, double qy, double qz, double qw,
                   const PoseLimits& limits, PlanarPose& out) noexcept;

// A velocity command (geometry_msgs/Twist): every component must be finite; u = linear.x, r = angular.z within
// the limits.
struct TwistLimits {
  double max_abs_u = 5.0;  // m/s
  double max_abs_r = 5.0;  // rad/s
};
Verdict check_twist(std::span<const double, 6> linear_angular, const TwistLimits& limits) noexcept;

// The two stick axes from a sensor_msgs/Joy axes array. Every axis must be finite (a NaN anywhere in the message
// rejects it); the two read axes must exist and lie within [-1 - tolerance, 1 + tolerance] and are then clamped
// to [-1, 1] and multiplied by their signs.
struct StickAxes {
  int axis_u = 0;         // index of the pitch axis (surge) in Joy.axes
  int axis_r = 1;         // index of the roll axis (yaw rate)
  double sign_u = 1.0;    // +1 or -1
  double sign_r = 1.0;
  double tolerance = 0.05;
};
Verdict check_stick(std::span<const float> axes, const StickAxes& config, double& u_joy, double& r_joy) noexcept;

// One obstacle of a trellis_msgs/ObstacleArray: position, velocity, radius (without safety margin).
struct ObstacleLimits {
  double max_abs_xy = 1.0e4;  // m
  double max_speed = 20.0;    // m/s, per component
  double max_radius = 50.0;   // m
};
Verdict check_obstacle(double x, double y, double vx, double vy, double radius,
                       const ObstacleLimits& limits) noexcept;

// A force-feedback target: pitch and roll in [-1 - tolerance, 1 + tolerance], stiffnesses finite and >= 0.
Verdict check_force_feedback(double pitch, double roll, double pitch_stiffness, double roll_stiffness,
                             double tolerance = 0.05) noexcept;

// The header stamp (s since the epoch, the writer's clock) against the receiver's clock: late when older than
// max_delay (<= 0: the check is off). Needs synchronised clocks (chrony/NTP) across machines.
Verdict check_delay(double stamp_s, double now_s, double max_delay_s) noexcept;

// ---- joystick link --------------------------------------------------------------------------------------------

// What the robot does while the operator's joystick link is lost (no valid Joy for longer than its deadline).
enum class LinkLossAction : std::uint8_t {
  release,  // the human input is treated as released: the stick reads as its force-feedback target, so the
            // blend (Eqs. 37-41) gives V_h = 0 and u = u_a: the robot continues automatically
  stop,     // the robot stops (zero command at the velocity writer)
};

struct StickDecision {
  double u_joy = 0.0, r_joy = 0.0;  // what the controller reads as the stick position
  bool released = false;            // the fail-safe substituted the target
  bool stop = false;                // the fail-safe asks for a zero command
};
// link_ok: a valid Joy sample is held and fresh. target: the force-feedback target (u_m, r_m) the stick would
// follow. A non-finite target cannot be followed: the stick reads (0, 0) and the decision is stop.
StickDecision stick_failsafe(bool link_ok, double u_joy, double r_joy, double target_u, double target_r,
                             LinkLossAction action) noexcept;

// ---- the command gate -----------------------------------------------------------------------------------------

struct CommandLimits {
  double max_abs_u = 1.0;  // m/s (Husky A200: 1.0)
  double max_abs_r = 2.0;  // rad/s
};
struct GateResult {
  double u = 0.0, r = 0.0;       // the command to send
  std::uint32_t stop_reasons = 0;  // bit i: element i of the stop input was non-zero (or NaN)
  bool stopped = false;           // zero command because of a stop request or a non-finite command
  bool non_finite = false;        // the requested command had a NaN or an infinity (sent as zero)
  bool saturated = false;         // clamped to the limits
};
// Bit i of the result is set when stop[i] != 0 (NaN counts as a request: it is not zero). At most 32 reasons.
std::uint32_t stop_mask(std::span<const double> stop) noexcept;
// Zero when any stop reason is set or the command is not finite; otherwise the command clamped to the limits.
GateResult gate_command(double u, double r, std::uint32_t stop_reasons, const CommandLimits& limits) noexcept;

// ---- bookkeeping ----------------------------------------------------------------------------------------------

// Counts how often a condition became true and for how long it held (for metrics.json).
struct ConditionLog {
  bool active = false;
  std::uint64_t events = 0;     // false -> true transitions (the first sample counts when it is true)
  double active_time_s = 0.0;   // sum of dt over the samples where it was true
  double first_at_s = -1.0;     // time of the first event (-1: never)
  void record(bool now_active, double t_s, double dt_s) noexcept;
};

}  // namespace trellis::failsafe
