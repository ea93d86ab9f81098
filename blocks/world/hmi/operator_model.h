// A reactive model of the operator at the station: the laws by which they steer the robot through the side stick
// (docs/operator-model.md). The block hmi.operator_model (operator_model_block.cpp) strings them together:
//
//   what is seen (pose, obstacles)  ->  the intent's guidance law (a desired heading and speed)
//     ->  the operator's steering gain (McRuer's crossover model)  ->  the stick positions meant, plus remnant
//     ->  reaction delay (a pure delay of the command)  ->  neuromuscular lag (first order)  ->  bounded stick rate
//     ->  the hand [grip_pitch, pitch, grip_roll, roll] that hmi.stick takes
//
// Frames as in the paper's Fig. 2 (X forward, Y left, Z up; psi counter-clockwise). Pure functions: nothing here
// allocates, reads a clock or keeps state; the block keeps the state in its declared discrete state.
#pragma once

#include "blocks/library/types.h"
#include "runtime/param_table.h"

namespace trellis::laws {

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

// The operator's own dynamics and their knowledge of the stick (docs/operator-model.md gives the sources).
struct OperatorParams {
  double reaction_delay = 0.25;     // tau [s]: McRuer's effective time delay, 0.1-0.3 s for a trained operator
  double neuromuscular_lag = 0.1;   // T_N [s]: first-order lag of the arm and hand on the stick
  double stick_rate = 4.0;          // largest rate at which the hand moves the stick [1/s of full deflection]
  double grip_rate = 5.0;           // rate at which the grip closes or opens [1/s]: 0.2 s from released to firm
  double remnant = 0.0;             // standard deviation of the remnant on each held axis [-], 0: none
  double crossover = 1.5;           // omega_c [rad/s]: the steering gain when the delay leaves room for it
  double phase_margin = 0.87;       // phi_m [rad] (50 deg) the operator keeps: the gain is cut when the delay is long
  double look_ahead = 1.5;          // L [m]: how far ahead along a line the operator aims
  double max_roll = 0.5;            // the largest roll a steering operator uses [-]
  double full_pitch_speed = 1.5;    // the surge a full pitch asks for [m/s] (Table IV's k_jx)
  double full_roll_rate = 2.0;      // the yaw rate a full roll asks for [rad/s] (Table IV's k_jpsi)

  static const ParamTable<OperatorParams>& param_table();
};

// The heading gain [1/s] of the operator's yaw loop (the robot integrates the yaw rate the stick asks for, so the
// operator acts as a gain and the open loop is omega_c e^{-tau_e s} / s): McRuer's crossover omega_c, lowered to
// (pi/2 - phi_m) / tau_e when the effective delay tau_e (reaction delay plus neuromuscular lag) would otherwise
// leave less than the phase margin phi_m. The crossover regression of a human facing a longer delay.
double steering_gain(double crossover, double effective_delay, double phase_margin);

// The heading that aims at the point `look_ahead` metres along the line through `on` in direction `direction`,
// from the robot's foot point on that line: psi_line - atan(e_lat / L), e_lat the robot's offset to the left.
double line_pursuit_heading(const Pose2& pose, const Point2& on, double direction, double look_ahead);

// The robot's offset to the left of that line [m].
double lateral_offset(const Point2& position, const Point2& on, double direction);

// Side of a pass or a turn: +1 right (the robot goes round on its right, the obstacle stays on its left), -1 left.
// The heading that aims at the edge of the circle of `radius` around `obstacle` on that side: along the tangent
// from the robot to the circle. Inside the circle, the tangent turned outwards by up to a further 45 degrees.
double tangent_heading(const Point2& position, const Point2& obstacle, double radius, int side);

// Whether the obstacle is abeam of the robot or behind it (its bearing from the heading is at least 90 degrees):
// a pass is done.
bool abeam_or_behind(const Pose2& pose, const Point2& obstacle);

// The heading that keeps the robot on the circle of `radius` around `centre`, turning round it on `side` (+1
// right: clockwise, the centre on the robot's right): the circle's tangent, turned towards the circle by
// atan((d - radius) / L) when the robot is d from the centre.
double orbit_heading(const Point2& position, const Point2& centre, double radius, int side, double look_ahead);

// The yaw rate [rad/s] of a robot that drives at `speed` round a circle of `radius` on `side`: the operator's
// anticipation of a turn (McRuer's pursuit behaviour), added to the feedback on the heading.
double orbit_yaw_rate(double speed, double radius, int side);

// The heading from the robot to `target`.
double heading_to(const Point2& position, const Point2& target);

// The roll that asks for the yaw rate gain * (heading error) + feed_forward, bounded by +-max_roll.
double roll_for_heading(double desired_heading, double heading, double gain, double feed_forward,
                        double full_roll_rate, double max_roll);

// The pitch that asks for `speed` [m/s], bounded to [-1, 1].
double pitch_for_speed(double speed, double full_pitch_speed);

// One sample of the neuromuscular lag T_N dy/dt = u - y, exact for u held over the period T (zero-order hold).
double lag_step(double y, double u, double period, double time_constant);

// `target`, or as close to it as a change of at most `max_step` from `previous` gets.
double rate_limited(double previous, double target, double max_step);

}  // namespace trellis::laws
