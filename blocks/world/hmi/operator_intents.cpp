#include "blocks/world/hmi/operator_intents.h"

#include <cmath>

#include "blocks/library/angles.h"

namespace trellis::laws {
namespace {

// A shortcut is done when the robot heads within this of the new aisle's direction (then a follow intent, or the
// automatic controller, takes it onto the aisle's line).
constexpr double kAlignedHeading = 0.3;  // rad, about 17 degrees

IntentKind kind_of(const std::string& s) {
  if (s == "follow") return IntentKind::follow;
  if (s == "pass") return IntentKind::pass;
  if (s == "stop") return IntentKind::stop;
  if (s == "slow") return IntentKind::slow;
  if (s == "shortcut") return IntentKind::shortcut;
  if (s == "goto") return IntentKind::go_to;
  return IntentKind::release;
}

StartKind start_of(const std::string& s) {
  if (s == "time") return StartKind::time;
  if (s == "region") return StartKind::region;
  if (s == "near") return StartKind::near;
  return StartKind::after;
}

[[noreturn]] void refuse(std::size_t row, const std::string& field, const std::string& why) {
  throw ParamError("intents", "intents[" + std::to_string(row) + "]." + field + ": " + why);
}

}  // namespace

ParamSpec intents_param() {
  return param::table(
      "intents",
      {param::choice("do", "release", {"follow", "pass", "stop", "slow", "shortcut", "goto", "release"},
                     "follow a line (an aisle); pass an obstacle; stop (stick held at rest); slow (pitch held); "
                     "shortcut round a corner into the next aisle; goto: steer straight at a point or an "
                     "obstacle's centre; release the stick")
           .required(),
       param::choice("when", "after", {"after", "time", "region", "near"},
                     "start: when the previous intent is done; at a time; when the robot enters a region; when the "
                     "robot comes within a distance of an obstacle"),
       param::real("at", 0.0, "s", "when: time, the start time").in(Interval::at_least(0)),
       param::real("x_min", 0.0, "m", "when: region, the box's lower x"),
       param::real("x_max", 0.0, "m", "when: region, the box's upper x"),
       param::real("y_min", 0.0, "m", "when: region, the box's lower y"),
       param::real("y_max", 0.0, "m", "when: region, the box's upper y"),
       param::text("obstacle", "", "pass: the obstacle's record name (Obs2); goto: the obstacle aimed at (instead of x, y); "
                   "when: near, the obstacle watched"),
       param::real("within", 3.0, "m", "when: near, the distance between the robot's and the obstacle's centres")
           .in(Interval::above(0)),
       param::choice("side", "right", {"left", "right"},
                     "pass, shortcut: the side the robot goes round on, in its direction of travel (pass right: "
                     "the obstacle stays on the robot's left; shortcut right: a right turn)"),
       param::real("margin", 0.2, "m",
                   "pass: clearance beyond the obstacle's safe circle; shortcut: radius of the turn round the corner")
           .in(Interval::at_least(0)),
       param::real("speed", 0.5, "m/s", "follow, pass, slow, shortcut, goto: the surge the pitch asks for")
           .in(Interval::at_least(0)),
       param::real("duration", 0.0, "s", "follow, stop, slow, goto, release: how long").in(Interval::at_least(0)),
       param::real("x", 0.0, "m",
                   "follow: a point of the line; shortcut: the corner (row end, gap) turned round; goto: the aim"),
       param::real("y", 0.0, "m", "follow: a point of the line (an aisle's centre); shortcut: the corner; goto: the aim"),
       param::real("heading", 0.0, "rad", "follow: the line's direction; shortcut: the new aisle's direction")
           .in(Interval::closed(-4, 4)),
       param::choice("interrupts", "false", {"false", "true"},
                     "true: starts on its condition (time, region, near) even while an earlier intent runs or "
                     "waits (a stop ordered at a time is obeyed mid-manoeuvre); the intent it interrupts is "
                     "resumed, restarted, when it is done")},
      "the operator's intents, executed in order");
}

std::vector<Intent> read_intents(const TableRows& rows, const OperatorParams& op) {
  std::vector<Intent> intents;
  for (std::size_t i = 0; i < rows.rows.size(); ++i) {
    Intent n;
    n.kind = kind_of(rows.text(i, "do"));
    n.start = start_of(rows.text(i, "when"));
    n.at = rows.number(i, "at");
    n.x_min = rows.number(i, "x_min");
    n.x_max = rows.number(i, "x_max");
    n.y_min = rows.number(i, "y_min");
    n.y_max = rows.number(i, "y_max");
    n.obstacle = rows.text(i, "obstacle");
    n.within = rows.number(i, "within");
    n.side = rows.text(i, "side") == "right" ? 1 : -1;
    n.margin = rows.number(i, "margin");
    n.speed = rows.number(i, "speed");
    n.duration = rows.number(i, "duration");
    n.point = {rows.number(i, "x"), rows.number(i, "y")};
    n.heading = rows.number(i, "heading");
    n.interrupts = rows.text(i, "interrupts") == "true";
    if (n.interrupts && n.start == StartKind::after)
      refuse(i, "interrupts", "an interrupting intent needs its own start condition (when: time, region or near)");
    if (n.start == StartKind::region && !(n.x_min < n.x_max && n.y_min < n.y_max))
      refuse(i, "x_min", "a region needs x_min < x_max and y_min < y_max");
    const bool names_obstacle = n.kind == IntentKind::pass || n.start == StartKind::near;
    if (names_obstacle && n.obstacle.empty())
      refuse(i, "obstacle", std::string(n.kind == IntentKind::pass ? "a pass" : "a start 'near'") +
                                " needs the record name of an obstacle (Obs1, Moving2, ...)");
    const bool moves = n.kind == IntentKind::follow || n.kind == IntentKind::pass || n.kind == IntentKind::slow ||
                       n.kind == IntentKind::shortcut || n.kind == IntentKind::go_to;
    if (moves && n.speed > op.full_pitch_speed)
      refuse(i, "speed", "expected a speed in [0, " + std::to_string(op.full_pitch_speed) +
                             "] m/s (full_pitch_speed: a full pitch), found " + std::to_string(n.speed));
    if (n.kind == IntentKind::shortcut && !(n.margin > 0.0))
      refuse(i, "margin", "a shortcut's margin is the radius of its turn and must be above 0");
    if ((n.kind == IntentKind::follow || n.kind == IntentKind::stop || n.kind == IntentKind::slow ||
         n.kind == IntentKind::go_to) &&
        !(n.duration > 0.0))
      refuse(i, "duration", "a follow, stop, slow or goto needs a duration above 0 s");
    intents.push_back(std::move(n));
  }
  return intents;
}

bool intent_starts(const Intent& n, const Seen& s) {
  switch (n.start) {
    case StartKind::after: return true;
    case StartKind::time: return s.t >= n.at;
    case StartKind::region:
      return s.pose.x >= n.x_min && s.pose.x <= n.x_max && s.pose.y >= n.y_min && s.pose.y <= n.y_max;
    case StartKind::near:
      return s.r_safe > 0.0 && std::hypot(s.obstacle.x - s.pose.x, s.obstacle.y - s.pose.y) < n.within;
  }
  return false;
}

bool intent_done(const Intent& n, const Seen& s, double started) {
  switch (n.kind) {
    case IntentKind::pass: return s.r_safe <= 0.0 || abeam_or_behind(s.pose, s.obstacle);
    case IntentKind::shortcut: return std::abs(angle_difference(n.heading, s.pose.psi)) < kAlignedHeading;
    default: return s.t - started >= n.duration;
  }
}

HandCommand intent_command(const Intent& n, const Seen& s, const OperatorParams& op, double gain) {
  const Point2 at{s.pose.x, s.pose.y};
  const double pitch = pitch_for_speed(n.speed, op.full_pitch_speed);
  auto steer = [&](double heading, double feed_forward) {
    return roll_for_heading(heading, s.pose.psi, gain, feed_forward, op.full_roll_rate, op.max_roll);
  };
  switch (n.kind) {
    case IntentKind::follow:
      return {1.0, pitch, 1.0, steer(line_pursuit_heading(s.pose, n.point, n.heading, op.look_ahead), 0.0)};
    case IntentKind::pass:
      return {1.0, pitch, 1.0, steer(tangent_heading(at, s.obstacle, s.r_safe + n.margin, n.side), 0.0)};
    case IntentKind::shortcut:
      return {1.0, pitch, 1.0,
              steer(orbit_heading(at, n.point, n.margin, n.side, op.look_ahead),
                    orbit_yaw_rate(n.speed, n.margin, n.side))};
    case IntentKind::go_to: {
      // At the named obstacle's centre while it is there, else at (x, y): straight at it, whatever is in between.
      const Point2 aim = !n.obstacle.empty() && s.r_safe > 0.0 ? s.obstacle : n.point;
      return {1.0, pitch, 1.0, steer(std::atan2(aim.y - at.y, aim.x - at.x), 0.0)};
    }
    case IntentKind::stop: return {1.0, 0.0, 1.0, 0.0};
    case IntentKind::slow: return {1.0, pitch, 0.0, 0.0};
    case IntentKind::release: return {};
  }
  return {};
}

}  // namespace trellis::laws
