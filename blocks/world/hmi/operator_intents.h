// The operator's intents: what the operator means to do, when, and when it is done (docs/operator-model.md).
// A list executed in order; each intent waits for its start condition once the one before it is done.
//
// Load-time code (declarations, reading and checking the rows) and the pure per-sample decisions: whether an
// intent starts, what it commands, whether it is done. The decisions allocate nothing.
#pragma once

#include <string>
#include <vector>

#include "blocks/world/hmi/operator_model.h"
#include "runtime/param.h"

namespace trellis::laws {

enum class IntentKind { follow, pass, stop, slow, shortcut, go_to, release };
enum class StartKind { after, time, region, near };

struct Intent {
  IntentKind kind = IntentKind::release;
  StartKind start = StartKind::after;
  double at = 0.0;                                   // start: time [s]
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;  // start: region [m]
  std::string obstacle;                              // pass, goto: whom; start near: whom
  double within = 0.0;                               // start near: centre distance [m]
  int side = 1;                                      // +1 right, -1 left
  double margin = 0.0;                               // pass: beyond the safe circle; shortcut: turn radius [m]
  double speed = 0.0;                                // follow, pass, slow, shortcut, goto [m/s]
  double duration = 0.0;                             // follow, stop, slow, goto, release [s]
  Point2 point;                                      // follow: on the line; shortcut: the corner; goto: the aim
  double heading = 0.0;                              // follow: the line's direction; shortcut: the new aisle's [rad]
  bool interrupts = false;                           // starts on its condition even while an earlier intent
                                                     // runs or waits, which is resumed when this one is done
};

// The declaration of the block's `intents` table: one field each, with unit, range or choices.
ParamSpec intents_param();

// The rows as intents. @throws ParamError("intents", "intents[2].obstacle: ...") for a row that its kind makes
// incomplete or contradictory (a pass without an obstacle, an empty region, a speed beyond a full pitch).
std::vector<Intent> read_intents(const TableRows& rows, const OperatorParams& op);

// What the operator sees at one sample.
struct Seen {
  double t = 0.0;
  Pose2 pose;
  Point2 obstacle;           // the intent's obstacle (if it names one)
  double r_safe = 0.0;       // its safe radius; <= 0: not there
};

// Whether the intent's start condition holds.
bool intent_starts(const Intent& intent, const Seen& seen);

// Whether the active intent, started at `started`, is done.
bool intent_done(const Intent& intent, const Seen& seen, double started);

// The hand the operator means (before delay, lag and rate): grips 0 or 1, positions normalised.
struct HandCommand {
  double grip_pitch = 0.0, pitch = 0.0, grip_roll = 0.0, roll = 0.0;
};

// What the active intent asks of the hand, steering with `gain` (steering_gain()).
HandCommand intent_command(const Intent& intent, const Seen& seen, const OperatorParams& op, double gain);

}  // namespace trellis::laws
