// hmi.operator_model: an operator at the station who reacts to what they see (the robot's pose and the obstacles)
// and holds intents (follow an aisle, pass an obstacle on a side, stop, slow down, take a shortcut, release) through
// the side stick, with a reaction delay, a neuromuscular lag, a bounded stick rate and an optional seeded remnant
// (docs/operator-model.md). Output: the hand signal hmi.stick takes, as hmi.scripted_operator's.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "blocks/library/signal_layouts.h"
#include "blocks/world/hmi/operator_intents.h"
#include "blocks/world/hmi/operator_model.h"
#include "blocks/world/sensors/noise.h"
#include "runtime/param_table.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

// Discrete state: [intent index, active (0/1), start time of the active intent, samples taken, the hand
// (grip_pitch, pitch, grip_roll, roll), the interrupted intent's index + 1 (0: none) and whether it was active],
// then one done flag per intent, then the delay line of the hand meant, 4 per sample.
constexpr int kIndex = 0, kActive = 1, kStarted = 2, kSamples = 3, kHand = 4, kResume = 8, kResumeActive = 9,
              kDone = 10;

// Samples in `seconds` at `rate`; refused unless whole, so that the delay is what the parameter says.
int whole_samples(double seconds, std::int64_t rate) {
  const double samples = seconds * static_cast<double>(rate);
  const double whole = std::round(samples);
  if (std::abs(samples - whole) > 1e-9 * std::max(1.0, samples))
    throw ParamError("reaction_delay", "reaction_delay = " + std::to_string(seconds) +
                                           " s is not a whole number of samples at rate = " + std::to_string(rate) +
                                           " Hz; expected a multiple of " + std::to_string(1.0 / rate) + " s");
  return static_cast<int>(whole);
}

// Each intent's obstacle as a slot of the obstacles input, by its record name (-1: the intent names none).
std::vector<int> obstacle_slots(const std::vector<laws::Intent>& intents, const SignalLayout& layout, bool connected) {
  std::vector<int> slots;
  for (std::size_t i = 0; i < intents.size(); ++i) {
    const std::string& name = intents[i].obstacle;
    if (name.empty()) {
      slots.push_back(-1);
      continue;
    }
    const std::string row = "intents[" + std::to_string(i) + "].obstacle: '" + name + "'";
    if (!connected) throw ParamError("intents", row + " needs the obstacles input wired (world.obstacles.obstacles)");
    const auto it = std::find(layout.records.begin(), layout.records.end(), name);
    if (it == layout.records.end()) {
      std::string names;
      for (const auto& r : layout.records) names += (names.empty() ? "" : ", ") + r;
      throw ParamError("intents", row + " is not an obstacle of the obstacles input (its records: " +
                                      (names.empty() ? "none named" : names) + ")");
    }
    slots.push_back(static_cast<int>(it - layout.records.begin()));
  }
  return slots;
}

class OperatorModelBlock final : public Block {
 public:
  OperatorModelBlock(const Params& p, Declarations& d) : rate_(p.integer("rate")) {
    read_fields(p, op_);
    intents_ = laws::read_intents(p.table("intents"), op_);
    delay_samples_ = whole_samples(op_.reaction_delay, rate_);
    period_ = 1.0 / static_cast<double>(rate_);
    gain_ = laws::steering_gain(op_.crossover, op_.reaction_delay + op_.neuromuscular_lag, op_.phase_margin);
    pose_ = d.input("pose", layouts::pose(), "the robot's true pose [x, y, psi], as the operator sees it",
                    Feedthrough::None);
    obstacles_ = d.optional_input("obstacles", layouts::obstacles(),
                                  "world.obstacles' records [x, y, vx, vy, r_safe], found by name", Feedthrough::None);
    stick_ = d.optional_input("stick", 2,
                              "the stick's position [u_joy, r_joy]: a released hand rests on it, so it grips where "
                              "the stick is",
                              Feedthrough::None);
    hand_ = d.output("hand", 4, "[grip_pitch, pitch, grip_roll, roll] for hmi.stick, as hmi.scripted_operator's");
    intent_ = d.output("intent", 2, "[intent index (the next one while waiting; the count when all are done), "
                                    "active 0/1], undelayed");
    delay_line_ = kDone + static_cast<int>(intents_.size());
    d.discrete_states(delay_line_ + 4 * delay_samples_);
    d.sample_time(SampleTime::periodic(Rational::make(1, rate_)), /*user_may_override=*/false);
  }

  void check() const override { obstacle_slots(intents_, layout(obstacles_), connected(obstacles_)); }

  void initialize() override {
    slots_ = obstacle_slots(intents_, layout(obstacles_), connected(obstacles_));
    discrete_state().setZero();
  }

  void output(const Tick&) override {
    const auto x = discrete_state();
    out<4>(hand_) = x.segment<4>(kHand);
    out<2>(intent_) = Eigen::Vector2d(x[kIndex], x[kActive]);
  }

  void update(const Tick& tick) override {
    auto x = discrete_state();
    const auto pose = in<3>(pose_);
    const laws::Pose2 seen_pose{pose[0], pose[1], pose[2]};
    advance_intents(tick.t, seen_pose, x);

    const auto index = static_cast<std::size_t>(x[kIndex]);
    laws::HandCommand meant;
    if (x[kActive] > 0.0) meant = laws::intent_command(intents_[index], seen(index, tick.t, seen_pose), op_, gain_);
    const auto n = static_cast<std::uint64_t>(x[kSamples]);
    if (op_.remnant > 0.0) {
      if (meant.grip_pitch > 0.0) meant.pitch += op_.remnant * laws::standard_normal(seed(), 0, n);
      if (meant.grip_roll > 0.0) meant.roll += op_.remnant * laws::standard_normal(seed(), 1, n);
    }
    laws::HandCommand acting = meant;
    if (delay_samples_ > 0) {
      const int slot = delay_line_ + 4 * static_cast<int>(n % static_cast<std::uint64_t>(delay_samples_));
      acting = {x[slot], x[slot + 1], x[slot + 2], x[slot + 3]};
      x[slot] = meant.grip_pitch, x[slot + 1] = meant.pitch, x[slot + 2] = meant.grip_roll, x[slot + 3] = meant.roll;
    }
    const auto stick = in<2>(stick_);
    move_hand(acting.grip_pitch, acting.pitch, stick[0], x[kHand], x[kHand + 1]);
    move_hand(acting.grip_roll, acting.roll, stick[1], x[kHand + 2], x[kHand + 3]);
    x[kSamples] += 1.0;
  }

 private:
  laws::Seen seen(std::size_t index, double t, const laws::Pose2& pose) const {
    laws::Seen s{t, pose, {}, 0.0};
    const int slot = index < slots_.size() ? slots_[index] : -1;
    if (slot >= 0 && 5 * slot + 4 < width(obstacles_)) {
      const auto o = in(obstacles_).segment<5>(5 * slot);
      s.obstacle = {o[0], o[1]};
      s.r_safe = o[4];
    }
    return s;
  }

  // Starts the waiting intent when its condition holds and ends the active one when it is done; an intent that
  // is done at once lets the next one start in the same sample. Each intent runs at most once (its done flag), so
  // this ends.
  void advance_intents(double t, const laws::Pose2& pose, Eigen::Map<Eigen::VectorXd>& x) const {
    interrupt_if_called(t, pose, x);
    for (std::size_t guard = 0; guard <= 2 * intents_.size(); ++guard) {
      const auto index = static_cast<std::size_t>(x[kIndex]);
      if (index >= intents_.size()) return;
      if (x[kDone + static_cast<int>(index)] > 0.0) {  // an interrupting intent that already ran
        x[kIndex] += 1.0;
        continue;
      }
      const laws::Seen s = seen(index, t, pose);
      if (x[kActive] == 0.0) {
        if (!laws::intent_starts(intents_[index], s)) return;
        x[kActive] = 1.0;
        x[kStarted] = t;
      }
      if (!laws::intent_done(intents_[index], s, x[kStarted])) return;
      x[kDone + static_cast<int>(index)] = 1.0;
      if (x[kResume] > 0.0) {  // back to the interrupted intent, restarted
        x[kIndex] = x[kResume] - 1.0;
        x[kActive] = x[kResumeActive];
        x[kStarted] = t;
        x[kResume] = 0.0;
        continue;
      }
      x[kIndex] += 1.0;
      x[kActive] = 0.0;
    }
  }

  // A later intent marked `interrupts` whose condition holds takes over at once (one interruption at a time): the
  // current intent, running or waiting, is put aside to be resumed when the interrupting one is done.
  void interrupt_if_called(double t, const laws::Pose2& pose, Eigen::Map<Eigen::VectorXd>& x) const {
    const auto index = static_cast<std::size_t>(x[kIndex]);
    if (x[kResume] > 0.0 || index >= intents_.size()) return;
    for (std::size_t j = index + 1; j < intents_.size(); ++j) {
      if (!intents_[j].interrupts || x[kDone + static_cast<int>(j)] > 0.0) continue;
      if (!laws::intent_starts(intents_[j], seen(j, t, pose))) continue;
      x[kResume] = static_cast<double>(index) + 1.0;
      x[kResumeActive] = x[kActive];
      x[kIndex] = static_cast<double>(j);
      x[kActive] = 1.0;
      x[kStarted] = t;
      return;
    }
  }

  // One axis of the hand: the grip closes and opens at its rate; the position follows what is meant through the
  // neuromuscular lag at a bounded rate, and while the hand is off the stick it rests on it.
  void move_hand(double grip_meant, double position_meant, double stick, double& grip, double& position) const {
    const bool resting = grip == 0.0 && grip_meant == 0.0;
    grip = laws::rate_limited(grip, grip_meant, op_.grip_rate * period_);
    if (resting) {
      position = connected(stick_) ? stick : 0.0;
      return;
    }
    const double lagged = laws::lag_step(position, position_meant, period_, op_.neuromuscular_lag);
    position = std::clamp(laws::rate_limited(position, lagged, op_.stick_rate * period_), -1.0, 1.0);
  }

  laws::OperatorParams op_;
  std::int64_t rate_;
  std::vector<laws::Intent> intents_;
  std::vector<int> slots_;
  int delay_samples_ = 0;
  int delay_line_ = kDone;  // first slot of the delay line: after the done flags
  double period_ = 0.0, gain_ = 0.0;
  InputPort pose_, obstacles_, stick_;
  OutputPort hand_, intent_;
};

BlockType operator_model_type() {
  std::vector<ParamSpec> params = param_specs<laws::OperatorParams>();
  params.push_back(laws::intents_param());
  params.push_back(param::integer("rate", 100, "samples per second; the reaction delay is a whole number of them")
                       .in(Interval::closed(10, 1000)));
  return {"hmi.operator_model",
          "An operator who reacts to what they see and holds intents through the side stick (simulation only).",
          "Intents run in order, each starting on its condition once the previous one is done (when: after, time, "
          "region, near) and ending when it is done; one marked `interrupts` starts on its condition even while an "
          "earlier one runs, which is resumed after it: follow a line at a speed for a duration (pursuit of a point "
          "look_ahead along it); pass a named obstacle on a side with a margin beyond its safe circle (aim along the "
          "tangent to that circle, done once the obstacle is abeam); stop (both axes held at rest) or slow (pitch "
          "held) for a duration; shortcut round a corner (x, y) at radius margin on a side until the robot heads "
          "along the new aisle; goto: straight at a point (x, y) or a named obstacle's centre for a duration (the "
          "careless or adversarial operator of the safety campaigns); release for a duration. Steering: yaw rate = gain * heading error (+ the turn's "
          "yaw rate in a shortcut), the gain McRuer's crossover, lowered to keep phase_margin against the delay. "
          "The hand meant is delayed by reaction_delay, lagged by neuromuscular_lag, rate-bounded by stick_rate "
          "(grips by grip_rate), with an optional white remnant (seeded by the graph's seed and the block's name). "
          "Between intents and after the last the hand is released. Discrete at `rate` (default 100 Hz); "
          "docs/operator-model.md.",
          std::move(params), factory_of<OperatorModelBlock>()};
}

TRELLIS_REGISTER_BLOCK(operator_model_type());

}  // namespace
}  // namespace trellis
