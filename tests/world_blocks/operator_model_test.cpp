// hmi.operator_model: its response (delay, lag, rate bound, remnant) through BlockHarness against the analytic
// one, its parameter checks, and each intent and start condition in a small graph where the stick alone drives a
// unicycle (u = 1.5 u_joy, r = 2 r_joy; the stick's target is a constant cruise, so a released stick drives on).

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "blocks/library/angles.h"
#include "blocks/world/hmi/operator_model.h"
#include "runtime/block_harness.h"
#include "runtime/diagnostics.h"
#include "tests/world_blocks/world_test_util.h"

namespace trellis {
namespace {

using world_test::compile_inline;
using world_test::signal;

const HarnessOptions kAlone{.period = 0.01, .unconnected = {"obstacles", "stick"}};

std::string refusal(const std::string& params) {
  try {
    BlockHarness b("hmi.operator_model", params, kAlone);
  } catch (const GraphError& e) {
    return e.what();
  }
  return "";
}

TEST(OperatorModel, SeenHeadingStepMovesTheRollAfterTheDelayWithTheLagsTimeConstant) {
  const double delay = 0.3, lag = 0.1, T = 0.01;
  BlockHarness b("hmi.operator_model",
                 "{reaction_delay: 0.3, neuromuscular_lag: 0.1, stick_rate: 100, grip_rate: 1000,"
                 " intents: [{do: follow, y: 0, heading: 0, speed: 0.5, duration: 100}]}",
                 kAlone);
  b.initialize();
  const double gain = laws::steering_gain(1.5, delay + lag, 0.87);
  const double roll_after = gain * 0.2 / 2.0;  // heading error 0.2 rad, full roll = 2 rad/s
  const double t0 = 2.0;
  double worst = 0.0;
  for (int k = 0; k <= 400; ++k) {
    const double t = k * T;
    b.set_input("pose", {0.0, 0.0, t >= t0 - 1e-9 ? -0.2 : 0.0});
    b.step(t, k);
    const double roll = b.output("hand")[3];
    const double since = t - t0 - delay;  // the seen step reaches the hand after the delay
    const double expected = since < -1e-9 ? 0.0 : roll_after * -std::expm1(-since / lag);
    if (t > 1.0) worst = std::max(worst, std::abs(roll - expected));  // after the grip and the first hold settle
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_NEAR(b.output("hand")[3], roll_after, 1e-6);
}

TEST(OperatorModel, StickRateIsBounded) {
  BlockHarness b("hmi.operator_model",
                 "{reaction_delay: 0.1, neuromuscular_lag: 0.01, stick_rate: 2,"
                 " intents: [{do: slow, when: time, at: 1, speed: 1.5, duration: 10}]}",
                 kAlone);
  b.initialize();
  double previous = 0.0, steepest = 0.0, reached = -1.0;
  for (int k = 0; k <= 300; ++k) {
    b.set_input("pose", {0.0, 0.0, 0.0});
    b.step(k * 0.01, k);
    const double pitch = b.output("hand")[1];
    steepest = std::max(steepest, std::abs(pitch - previous));
    if (reached < 0 && pitch >= 1.0 - 1e-9) reached = k * 0.01;
    previous = pitch;
  }
  EXPECT_NEAR(steepest, 2.0 * 0.01, 1e-12);  // the bound, and reached
  EXPECT_GE(reached, 1.0 + 0.1 + 0.5 - 1e-9);  // a full deflection takes 1/stick_rate = 0.5 s
}

std::vector<double> roll_trace(std::uint64_t seed) {
  HarnessOptions o = kAlone;
  o.seed = seed;
  BlockHarness b("hmi.operator_model", "{remnant: 0.05, intents: [{do: stop, duration: 5}]}", o);
  b.initialize();
  std::vector<double> trace;
  for (int k = 0; k < 200; ++k) {
    b.set_input("pose", {0.0, 0.0, 0.0});
    b.step(k * 0.01, k);
    trace.push_back(b.output("hand")[3]);
  }
  return trace;
}

TEST(OperatorModel, RemnantIsDeterministicBySeed) {
  const auto a = roll_trace(7), again = roll_trace(7), other = roll_trace(8);
  EXPECT_EQ(a, again);
  EXPECT_NE(a, other);
  double spread = 0.0;
  for (std::size_t k = 100; k < a.size(); ++k) spread = std::max(spread, std::abs(a[k]));
  EXPECT_GT(spread, 0.005);  // the remnant reaches the hand through the lag
}

TEST(OperatorModel, RefusesBadParametersNamingTheFieldAndItsRange) {
  EXPECT_NE(refusal("{reaction_delay: 3}").find("'reaction_delay' = 3 is out of range: expected a real number in [0, 2] [s]"),
            std::string::npos);
  EXPECT_NE(refusal("{reaction_delay: 0.255}").find("not a whole number of samples at rate = 100 Hz"), std::string::npos);
  EXPECT_NE(refusal("{intents: [{do: pass}]}").find("intents[0].obstacle: a pass needs the record name"),
            std::string::npos);
  EXPECT_NE(refusal("{intents: [{do: pass, obstacle: Obs1, side: up}]}").find("intents[0].side' = 'up' is not allowed; "
                                                                              "expected one of: left, right"),
            std::string::npos);
  EXPECT_NE(refusal("{intents: [{do: slow, speed: 2, duration: 1}]}").find("intents[0].speed: expected a speed in [0, 1.5"),
            std::string::npos);
  EXPECT_NE(refusal("{intents: [{do: stop}]}").find("intents[0].duration"), std::string::npos);
  EXPECT_NE(refusal("{intents: [{do: stop, duration: 1, colour: red}]}").find("intents[0]' has no field 'colour'"),
            std::string::npos);
  EXPECT_NE(refusal("{intents: [{when: time}]}").find("intents[0].do' is required in every row"), std::string::npos);
  EXPECT_NE(refusal("{intents: [{do: stop, duration: 1, when: region, x_min: 1, x_max: 0}]}").find("x_min < x_max"),
            std::string::npos);
  EXPECT_NE(refusal("{intents: [{do: stop, duration: 1, interrupts: true}]}")
                .find("intents[0].interrupts: an interrupting intent needs its own start condition"),
            std::string::npos);
}

// The stick drives the robot alone: u = 1.5 u_joy, r = 2 r_joy; a released stick returns to the cruise target
// [1/3, 0], 0.5 m/s ahead.
std::string stick_world(const std::string& intents, double duration, const std::string& extra_params = "") {
  return R"(
clock: {base_period: 0.01, duration: )" + std::to_string(duration) + R"(}
solver: {type: cvode, method: adams}
blocks:
  robot: {type: plant.unicycle, params: {initial_pose: [0, 0, 0]}}
  cruise: {type: sources.constant, params: {value: [0.3333333333333333, 0]}}
  stick: {type: hmi.stick}
  scale: {type: math.gain, params: {k: [[1.5, 0], [0, 2]]}}
  obstacles: {type: world.obstacles, params: {static: [[8, 0, 0.6]], static_names: Cone}}
  operator:
    type: hmi.operator_model
    params: {)" + extra_params + "intents: " + intents + R"(}
wires:
  - cruise.y -> stick.target
  - operator.hand -> stick.hand
  - stick.stick -> scale.u, operator.stick
  - scale.y -> robot.u
  - robot.pose -> operator.pose
  - obstacles.obstacles -> operator.obstacles
)";
}

struct Sample {
  double t, x, y, psi, index, active, grip_pitch, grip_roll, u_joy;
};

std::vector<Sample> run(const std::string& yaml) {
  auto g = compile_inline(yaml);
  Simulator sim(*g);
  sim.initialize();
  std::vector<Sample> trace;
  double t = 0.0;
  do {
    const auto pose = signal(*g, "robot.pose"), intent = signal(*g, "operator.intent"),
               hand = signal(*g, "operator.hand"), stick = signal(*g, "stick.stick");
    trace.push_back({t, pose[0], pose[1], pose[2], intent[0], intent[1], hand[0], hand[2], stick[0]});
    t += 0.01;
  } while (sim.step());
  return trace;
}

double distance_to_cone(const Sample& s) { return std::hypot(s.x - 8.0, s.y); }

void expect_pass(const std::string& side, double margin) {
  const auto trace = run(stick_world("[{do: pass, when: near, obstacle: Cone, within: 3, side: " + side +
                                         ", margin: " + std::to_string(margin) + ", speed: 0.5},"
                                         " {do: follow, y: 0, heading: 0, speed: 0.5, duration: 10}]",
                                     40));
  const Sample* closest = &trace.front();
  const Sample* started = nullptr;
  for (const Sample& s : trace) {
    if (distance_to_cone(s) < distance_to_cone(*closest)) closest = &s;
    if (!started && s.index == 0 && s.active == 1) started = &s;
  }
  ASSERT_NE(started, nullptr);
  EXPECT_LT(distance_to_cone(*started), 3.0);
  EXPECT_GT(distance_to_cone(*started), 3.0 - 0.01);  // the first sample within 3 m (0.5 m/s)
  // The margin beyond the safe circle (the tangent aim reaches it to within 0.02 mm: 1 mm allowed).
  EXPECT_GE(distance_to_cone(*closest), 0.6 + margin - 1e-3) << side;
  EXPECT_LT(distance_to_cone(*closest), 0.6 + margin + 0.3) << side;  // and not a wide berth
  if (side == "right") EXPECT_LT(closest->y, 0.0);
  else EXPECT_GT(closest->y, 0.0);
  EXPECT_GT(trace.back().x, 14.0);                    // passed and driven on
  EXPECT_LT(std::abs(trace.back().y), 0.1);           // back on the line y = 0
  EXPECT_EQ(trace.back().index, 2);                   // both intents done
  EXPECT_EQ(trace.back().grip_pitch, 0.0);            // and the stick released
  EXPECT_EQ(trace.back().grip_roll, 0.0);
}

TEST(OperatorModelGraphs, PassesANamedObstacleOnTheRightWithTheMargin) { expect_pass("right", 0.3); }
TEST(OperatorModelGraphs, PassesANamedObstacleOnTheLeftWithTheMargin) { expect_pass("left", 0.2); }

TEST(OperatorModelGraphs, StopsAtATimeForTheDurationThenReleases) {
  const auto trace = run(stick_world("[{do: stop, when: time, at: 3, duration: 4}]", 12));
  for (const Sample& s : trace) {
    if (s.t > 3.0 + 0.25 + 0.6 && s.t < 7.0) EXPECT_LT(std::abs(1.5 * s.u_joy), 0.05) << s.t;  // held at rest
    if (s.t > 7.0 + 0.25 + 0.6) EXPECT_GT(1.5 * s.u_joy, 0.45) << s.t;  // released: cruising again
    if (s.t < 3.0 + 0.25) EXPECT_EQ(s.grip_pitch, 0.0) << s.t;          // nothing before the delay
  }
}

// A stop ordered for t = 3 s while a 10 s follow runs: marked `interrupts` it starts at 3 s, holds the robot, and
// the follow is resumed (restarted) after it; unmarked, it waits until the follow is done at 10 s.
TEST(OperatorModelGraphs, AnInterruptingStopStartsOnTimeMidIntentAndTheIntentResumes) {
  const std::string follow = "{do: follow, y: 0, heading: 0, speed: 0.5, duration: 10}";
  const auto trace = run(stick_world("[" + follow + ", {do: stop, when: time, at: 3, duration: 2, interrupts: true}]", 20));
  const Sample* stop_start = nullptr;
  const Sample* resumed = nullptr;
  for (const Sample& s : trace) {
    if (!stop_start && s.index == 1 && s.active == 1) stop_start = &s;
    if (stop_start && !resumed && s.index == 0 && s.active == 1) resumed = &s;
    if (s.t > 3.0 + 0.25 + 0.6 && s.t < 5.0) EXPECT_LT(std::abs(1.5 * s.u_joy), 0.05) << s.t;  // held at rest
  }
  ASSERT_NE(stop_start, nullptr);
  EXPECT_NEAR(stop_start->t, 3.0, 0.02);  // on time, mid-follow (the intent output lags one sample)
  ASSERT_NE(resumed, nullptr);
  EXPECT_NEAR(resumed->t, 5.0, 0.02);     // the follow again once the stop is done
  for (const Sample& s : trace) {
    if (s.t > 5.0 + 0.25 + 1.0 && s.t < 15.0) EXPECT_NEAR(1.5 * s.u_joy, 0.5, 0.05) << s.t;  // following again
    if (s.t > 15.1) EXPECT_EQ(s.index, 2) << s.t;  // the restarted follow done at 15 s, the stop not run again
  }
  const auto waiting = run(stick_world("[" + follow + ", {do: stop, when: time, at: 3, duration: 2}]", 14));
  for (const Sample& s : waiting)
    if (s.index == 1 && s.active == 1) {
      EXPECT_GE(s.t, 10.0 - 0.02);  // without `interrupts` the stop waits for the follow
      break;
    }
}

TEST(OperatorModelGraphs, RegionStartsTheStopWhereTheRobotEntersIt) {
  const auto trace = run(stick_world("[{do: stop, when: region, x_min: 3, x_max: 4, y_min: -1, y_max: 1, duration: 2}]", 14));
  const Sample* first = nullptr;
  for (const Sample& s : trace)
    if (!first && s.active == 1) first = &s;
  ASSERT_NE(first, nullptr);
  EXPECT_GE(first->x, 3.0);
  EXPECT_LT(first->x, 3.0 + 0.03);  // within a few samples of entering (the intent output lags one sample)
  for (const Sample& s : trace)
    if (s.active == 1 && s.t > first->t + 1.0) EXPECT_LT(std::abs(1.5 * s.u_joy), 0.05) << s.t;  // held at rest
  EXPECT_GT(trace.back().x, 4.0);  // released after 2 s: cruising on
}

TEST(OperatorModelGraphs, FollowBringsTheRobotOntoTheLine) {
  auto yaml = stick_world("[{do: follow, y: 1, heading: 0, speed: 0.5, duration: 25}]", 25);
  const auto trace = run(yaml);
  EXPECT_NEAR(trace.back().y, 1.0, 0.03);
  EXPECT_NEAR(laws::wrap_angle(trace.back().psi), 0.0, 0.05);
}

TEST(OperatorModelGraphs, ShortcutTurnsRoundTheCornerIntoTheNextAisle) {
  // Along y = 0 to the row end (5, 1), left round it at 1 m into the aisle y = 2 heading -X.
  const auto trace = run(stick_world("[{do: shortcut, when: region, x_min: 4, x_max: 6, y_min: -1, y_max: 1,"
                                     " x: 5, y: 1, side: left, margin: 1, speed: 0.4, heading: 3.1416},"
                                     " {do: follow, x: 0, y: 2, heading: 3.1416, speed: 0.5, duration: 8}]",
                                     30));
  double nearest = 1e9, farthest_x = 0.0;
  for (const Sample& s : trace) {
    if (s.index == 0 && s.active == 1) nearest = std::min(nearest, std::hypot(s.x - 5.0, s.y - 1.0));
    farthest_x = std::max(farthest_x, s.x);
  }
  EXPECT_GT(nearest, 0.75);            // round the corner, not over it
  EXPECT_LT(farthest_x, 5.0 + 1.35);   // a turn of about the radius
  EXPECT_NEAR(trace.back().y, 2.0, 0.1);
  EXPECT_LT(trace.back().x, 3.0);      // heading down the new aisle
  EXPECT_EQ(trace.back().index, 2);
}

TEST(OperatorModelGraphs, GotoSteersStraightAtAPointAndAtANamedObstacle) {
  // From the origin heading +X: a goto of the point (4, 3) for 6 s at 0.5 m/s turns towards it and drives at it.
  const auto at_point = run(stick_world("[{do: goto, x: 4, y: 3, speed: 0.5, duration: 6}]", 6));
  const Sample& end = at_point.back();
  const double bearing = std::atan2(3.0 - end.y, 4.0 - end.x);
  EXPECT_NEAR(laws::wrap_angle(end.psi - bearing), 0.0, 0.1);  // heading at the point
  EXPECT_GT(end.y, 0.8);                                        // and gone towards it
  EXPECT_LT(std::hypot(4.0 - end.x, 3.0 - end.y), 5.0 - 1.5);
  // Aimed at the cone (8, 0) from (0, 3) heading +X (released, the robot would pass 3 m beside it): it drives
  // into the safe circle, which nothing here keeps it out of.
  std::string yaml = stick_world("[{do: goto, obstacle: Cone, speed: 0.8, duration: 20}]", 14);
  yaml.replace(yaml.find("initial_pose: [0, 0, 0]"), 23, "initial_pose: [0, 3, 0]");
  const auto at_cone = run(yaml);
  double nearest = 1e9;
  for (const Sample& s : at_cone) nearest = std::min(nearest, distance_to_cone(s));
  EXPECT_LT(nearest, 0.3);
  EXPECT_NE(refusal("{intents: [{do: goto, x: 1}]}").find("intents[0].duration: a follow, stop, slow or goto needs"),
            std::string::npos);
}

TEST(OperatorModelGraphs, UnknownObstacleNameIsRefusedWithTheRecordsThereAre) {
  try {
    compile_inline(stick_world("[{do: pass, obstacle: Cone9}]", 1));
    FAIL() << "compiled";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("intents[0].obstacle: 'Cone9' is not an obstacle of the obstacles input "
                                         "(its records: Cone)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace trellis
