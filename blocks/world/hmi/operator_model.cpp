#include "blocks/world/hmi/operator_model.h"

#include <algorithm>
#include <cmath>

#include "blocks/library/angles.h"

namespace trellis::laws {

const ParamTable<OperatorParams>& OperatorParams::param_table() {
  static const ParamTable<OperatorParams> table{
      real_field(&OperatorParams::reaction_delay, "reaction_delay", "s", Interval::closed(0, 2),
                 "pure delay between what the operator sees and the hand's response (McRuer: 0.1-0.3 s; "
                 "a distracted or remote operator up to 1 s)"),
      real_field(&OperatorParams::neuromuscular_lag, "neuromuscular_lag", "s", Interval{0, 1, true, false},
                 "time constant T_N of the first-order lag of the arm and hand (McRuer's precision model: about 0.1 s)"),
      real_field(&OperatorParams::stick_rate, "stick_rate", "1/s", Interval::above(0),
                 "largest rate of the hand on the stick, full deflections per second"),
      real_field(&OperatorParams::grip_rate, "grip_rate", "1/s", Interval::above(0),
                 "rate at which the grip closes and opens (1/grip_rate s from released to firm)"),
      real_field(&OperatorParams::remnant, "remnant", "", Interval::closed(0, 1),
                 "standard deviation of the white remnant added to each held axis before the lag (Levison); "
                 "0: a noiseless operator"),
      real_field(&OperatorParams::crossover, "crossover", "rad/s", Interval{0, 10, true, false},
                 "steering gain = crossover frequency of the yaw loop (McRuer's crossover model: 1-3 rad/s)"),
      real_field(&OperatorParams::phase_margin, "phase_margin", "rad", Interval{0, 1.5, true, false},
                 "phase margin the operator keeps; the gain drops to (pi/2 - phase_margin) / (delay + lag) when "
                 "that is lower than the crossover"),
      real_field(&OperatorParams::look_ahead, "look_ahead", "m", Interval::above(0),
                 "distance ahead along a line (or towards a circle) at which the operator aims"),
      real_field(&OperatorParams::max_roll, "max_roll", "", Interval{0, 1, true, false},
                 "largest roll the operator uses to steer (normalised deflection)"),
      real_field(&OperatorParams::full_pitch_speed, "full_pitch_speed", "m/s", Interval::above(0),
                 "surge a full pitch asks for, as the operator knows the stick (Table IV: k_jx = 1.5)"),
      real_field(&OperatorParams::full_roll_rate, "full_roll_rate", "rad/s", Interval::above(0),
                 "yaw rate a full roll asks for, as the operator knows the stick (Table IV: k_jpsi = 2)"),
  };
  return table;
}

double steering_gain(double crossover, double effective_delay, double phase_margin) {
  if (effective_delay <= 0.0) return crossover;
  return std::min(crossover, (kPi / 2.0 - phase_margin) / effective_delay);
}

double lateral_offset(const Point2& position, const Point2& on, double direction) {
  return -(position.x - on.x) * std::sin(direction) + (position.y - on.y) * std::cos(direction);
}

double line_pursuit_heading(const Pose2& pose, const Point2& on, double direction, double look_ahead) {
  return wrap_angle(direction - std::atan2(lateral_offset({pose.x, pose.y}, on, direction), look_ahead));
}

double tangent_heading(const Point2& position, const Point2& obstacle, double radius, int side) {
  const double dx = obstacle.x - position.x, dy = obstacle.y - position.y;
  const double d = std::hypot(dx, dy);
  const double bearing = std::atan2(dy, dx);
  const double off = d > radius ? std::asin(radius / d) : kPi / 2.0 + (kPi / 4.0) * (radius - d) / radius;
  return wrap_angle(bearing - side * off);
}

bool abeam_or_behind(const Pose2& pose, const Point2& obstacle) {
  const double bearing = std::atan2(obstacle.y - pose.y, obstacle.x - pose.x);
  return std::abs(angle_difference(bearing, pose.psi)) >= kPi / 2.0;
}

double orbit_heading(const Point2& position, const Point2& centre, double radius, int side, double look_ahead) {
  const double dx = position.x - centre.x, dy = position.y - centre.y;
  const double phi = std::atan2(dy, dx);
  const double toward = std::atan2(std::hypot(dx, dy) - radius, look_ahead);
  return wrap_angle(phi - side * (kPi / 2.0 + toward));
}

double orbit_yaw_rate(double speed, double radius, int side) { return -side * speed / radius; }

double heading_to(const Point2& position, const Point2& target) {
  return std::atan2(target.y - position.y, target.x - position.x);
}

double roll_for_heading(double desired_heading, double heading, double gain, double feed_forward,
                        double full_roll_rate, double max_roll) {
  const double yaw_rate = gain * angle_difference(desired_heading, heading) + feed_forward;
  return std::clamp(yaw_rate / full_roll_rate, -max_roll, max_roll);
}

double pitch_for_speed(double speed, double full_pitch_speed) {
  return std::clamp(speed / full_pitch_speed, -1.0, 1.0);
}

double lag_step(double y, double u, double period, double time_constant) {
  return y - std::expm1(-period / time_constant) * (u - y);
}

double rate_limited(double previous, double target, double max_step) {
  return std::clamp(target, previous - max_step, previous + max_step);
}

}  // namespace trellis::laws
