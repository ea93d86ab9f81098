// evdev: axis normalisation (range, dead zone, inversion), the joystick state built from input_event records
// (frames at SYN_REPORT, SYN_DROPPED, unknown types), the e-stop latch, and what the controller reads when the
// deadman is released or the link is lost.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <vector>

#include "io/drivers/evdev.h"

namespace trellis::drivers::evdev {
namespace {

input_event ev(int type, int code, int value) {
  input_event e{};
  e.type = static_cast<__u16>(type);
  e.code = static_cast<__u16>(code);
  e.value = value;
  return e;
}

TEST(Evdev, NormalisesWithRangeDeadZoneAndInversion) {
  AxisCalibration c;  // -32768 .. 32767, dead zone 0.05
  EXPECT_DOUBLE_EQ(normalise_axis(32767, c), 1.0);
  EXPECT_DOUBLE_EQ(normalise_axis(-32768, c), -1.0);
  EXPECT_DOUBLE_EQ(normalise_axis(-0.5, c), 0.0);  // the centre of an even range
  EXPECT_DOUBLE_EQ(normalise_axis(1500, c), 0.0);  // inside the dead zone (0.05 * 32767.5 = 1638)
  EXPECT_DOUBLE_EQ(normalise_axis(-1600, c), 0.0);
  // Outside, rescaled so that it starts at 0 and still reaches 1: x' = (|x| - d) / (1 - d).
  const double x = (16383.75 + 0.5) / 32767.5;  // raw 16383.75 is half way
  EXPECT_NEAR(normalise_axis(16383.75, c), (x - 0.05) / 0.95, 1e-12);
  // Continuous at the dead zone's edge.
  const double edge = -0.5 + 0.05 * 32767.5;
  EXPECT_NEAR(normalise_axis(edge + 1e-6, c), 0.0, 1e-9);
  // Clamped beyond the range; inversion negates.
  EXPECT_DOUBLE_EQ(normalise_axis(40000, c), 1.0);
  c.invert = true;
  EXPECT_DOUBLE_EQ(normalise_axis(32767, c), -1.0);
  EXPECT_DOUBLE_EQ(normalise_axis(-40000, c), 1.0);
  // An unsigned axis (0 .. 255) without dead zone.
  AxisCalibration t{0, 255, 0.0, false, 0.02};
  EXPECT_DOUBLE_EQ(normalise_axis(0, t), -1.0);
  EXPECT_DOUBLE_EQ(normalise_axis(127.5, t), 0.0);
  EXPECT_DOUBLE_EQ(normalise_axis(255, t), 1.0);
  EXPECT_DOUBLE_EQ(normalise_axis(std::numeric_limits<double>::quiet_NaN(), t), 0.0);
  EXPECT_TRUE(axis_in_range(260, t));  // within 2 %
  EXPECT_FALSE(axis_in_range(262, t));
}

JoystickConfig pad() {
  JoystickConfig c;
  c.u = {-32768, 32767, 0.05, true, 0.02};  // evdev Y grows toward the operator
  c.r = {-32768, 32767, 0.05, true, 0.02};  // X grows to the right; r > 0 turns left
  return c;
}

TEST(Evdev, EventsApplyAtSynReport) {
  JoystickState s(pad());
  s.set_released();
  s.on_event(ev(EV_ABS, ABS_Y, -32768));  // stick fully forward
  s.on_event(ev(EV_ABS, ABS_X, 32767));   // and fully right
  EXPECT_DOUBLE_EQ(s.u(), 0.0) << "nothing changes before SYN_REPORT";
  s.on_event(ev(EV_SYN, SYN_REPORT, 0));
  EXPECT_DOUBLE_EQ(s.u(), 1.0);
  EXPECT_DOUBLE_EQ(s.r(), -1.0);
  EXPECT_FALSE(s.deadman_down());
  s.on_event(ev(EV_KEY, BTN_TL, 1));
  s.on_event(ev(EV_MSC, MSC_SCAN, 90001));  // valid, ignored
  s.on_event(ev(EV_SYN, SYN_REPORT, 0));
  EXPECT_TRUE(s.deadman_down());
  s.on_event(ev(EV_KEY, BTN_TL, 2));  // autorepeat keeps it down
  s.on_event(ev(EV_SYN, SYN_REPORT, 0));
  EXPECT_TRUE(s.deadman_down());
  s.on_event(ev(EV_KEY, BTN_TL, 0));
  s.on_event(ev(EV_SYN, SYN_REPORT, 0));
  EXPECT_FALSE(s.deadman_down());
  EXPECT_EQ(s.counts().frames, 4u);
  EXPECT_EQ(s.counts().rejected, 0u);
}

TEST(Evdev, RejectsGarbageAndResynchronisesAfterSynDropped) {
  JoystickState s(pad());
  s.set_released();
  s.on_event(ev(0x7777, 1, 1));             // no such type
  s.on_event(ev(EV_ABS, ABS_MAX + 5, 12));  // no such axis
  s.on_event(ev(EV_KEY, KEY_MAX + 1, 1));   // no such key
  s.on_event(ev(EV_KEY, BTN_TL, 7));        // no such key value
  s.on_event(ev(EV_ABS, ABS_Y, 99999));     // beyond the range: counted, clamped, used
  s.on_event(ev(EV_SYN, SYN_REPORT, 0));
  EXPECT_EQ(s.counts().rejected, 4u);
  EXPECT_EQ(s.counts().out_of_range, 1u);
  EXPECT_DOUBLE_EQ(s.u(), -1.0);
  EXPECT_FALSE(s.deadman_down());
  // SYN_DROPPED: everything until the next SYN_REPORT is discarded, then the caller reads the device state.
  s.on_event(ev(EV_SYN, SYN_DROPPED, 0));
  s.on_event(ev(EV_KEY, BTN_TL, 1));
  s.on_event(ev(EV_ABS, ABS_Y, 0));
  s.on_event(ev(EV_SYN, SYN_REPORT, 0));
  EXPECT_FALSE(s.deadman_down());
  EXPECT_DOUBLE_EQ(s.u(), -1.0);
  EXPECT_TRUE(s.take_resync_request());
  EXPECT_FALSE(s.take_resync_request());
  s.set_state(0, 0, true, false);
  EXPECT_TRUE(s.deadman_down());
  EXPECT_DOUBLE_EQ(s.u(), 0.0);
  EXPECT_EQ(s.counts().syn_dropped, 1u);
}

TEST(Evdev, EstopLatchesUntilReleasedAndTheDeadmanIsPressedAgain) {
  JoystickState s(pad());
  s.set_released();
  auto frame = [&](std::vector<input_event> events) {
    for (const auto& e : events) s.on_event(e);
    s.on_event(ev(EV_SYN, SYN_REPORT, 0));
  };
  frame({ev(EV_KEY, BTN_TL, 1)});
  frame({ev(EV_KEY, BTN_EAST, 1)});
  EXPECT_TRUE(s.estop_active());
  frame({ev(EV_KEY, BTN_EAST, 0)});
  EXPECT_TRUE(s.estop_active()) << "latched";
  frame({ev(EV_KEY, BTN_TL, 0)});
  EXPECT_TRUE(s.estop_active());
  frame({ev(EV_KEY, BTN_TL, 1)});
  EXPECT_FALSE(s.estop_active()) << "the deadman pressed again after the e-stop was released clears it";
  // Pressing the deadman while the e-stop is still held does not clear it.
  frame({ev(EV_KEY, BTN_TL, 0), ev(EV_KEY, BTN_EAST, 1)});
  frame({ev(EV_KEY, BTN_TL, 1)});
  EXPECT_TRUE(s.estop_active());
  // A lost device (set_released) keeps the latch.
  s.set_released();
  EXPECT_TRUE(s.estop_active());
  // Without the latch the e-stop is active only while held.
  JoystickConfig c = pad();
  c.estop_latch = false;
  JoystickState n(c);
  n.set_released();
  n.on_event(ev(EV_KEY, BTN_EAST, 1));
  n.on_event(ev(EV_SYN, SYN_REPORT, 0));
  EXPECT_TRUE(n.estop_active());
  n.on_event(ev(EV_KEY, BTN_EAST, 0));
  n.on_event(ev(EV_SYN, SYN_REPORT, 0));
  EXPECT_FALSE(n.estop_active());
}

TEST(Evdev, DecoderKeepsRecordsSplitAcrossReads) {
  EventDecoder d;
  std::vector<input_event> got;
  const input_event a = ev(EV_ABS, ABS_Y, -1234), b = ev(EV_SYN, SYN_REPORT, 0);
  std::vector<std::uint8_t> bytes(2 * kEventSize);
  std::memcpy(bytes.data(), &a, kEventSize);
  std::memcpy(bytes.data() + kEventSize, &b, kEventSize);
  auto on = [&](const input_event& e) { got.push_back(e); };
  EXPECT_EQ(d.feed(std::span(bytes.data(), 7), on), 0);
  EXPECT_EQ(d.pending_bytes(), 7u);
  EXPECT_EQ(d.feed(std::span(bytes.data() + 7, kEventSize), on), 1);
  EXPECT_EQ(d.feed(std::span(bytes.data() + 7 + kEventSize, kEventSize - 7), on), 1);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].value, -1234);
  EXPECT_EQ(got[1].type, EV_SYN);
}

TEST(Evdev, ReleasedStickReadsAsTheTargetSoThatTheBlendSeesNoIntent) {
  // Deadman held, link up: the operator's axes.
  StickVerdict v = decide_stick(true, true, false, 0.3, -0.2, 0.47, 0.1, LossAction::release);
  EXPECT_TRUE(v.engaged);
  EXPECT_DOUBLE_EQ(v.u_joy, 0.3);
  EXPECT_DOUBLE_EQ(v.r_joy, -0.2);
  EXPECT_FALSE(v.stop);
  // Deadman released: exactly the target (u_joy = u_m, r_joy = r_m, so V_h = 0 and u = u_a).
  v = decide_stick(true, false, false, 0.3, -0.2, 0.47, 0.1, LossAction::release);
  EXPECT_TRUE(v.released);
  EXPECT_EQ(v.u_joy, 0.47);
  EXPECT_EQ(v.r_joy, 0.1);
  EXPECT_FALSE(v.stop);
  // Link lost: released as well; with LossAction::stop a stop is requested too.
  v = decide_stick(false, true, false, 0.3, -0.2, 0.47, 0.1, LossAction::release);
  EXPECT_TRUE(v.released);
  EXPECT_FALSE(v.stop);
  v = decide_stick(false, true, false, 0.3, -0.2, 0.47, 0.1, LossAction::stop);
  EXPECT_TRUE(v.stop);
  // A target that is not finite cannot be followed: centred and stop.
  v = decide_stick(true, false, false, 0.3, -0.2, std::numeric_limits<double>::quiet_NaN(), 0.1,
                   LossAction::release);
  EXPECT_EQ(v.u_joy, 0.0);
  EXPECT_TRUE(v.stop);
  // The e-stop stops whatever else holds.
  v = decide_stick(true, true, true, 0.3, -0.2, 0.47, 0.1, LossAction::release);
  EXPECT_TRUE(v.engaged);
  EXPECT_TRUE(v.stop);
}

}  // namespace
}  // namespace trellis::drivers::evdev
