// Linux input devices (evdev, /dev/input/event*) as an operator stick: the decoding of `struct input_event`
// records from a byte stream, the joystick state they build (two axes, a deadman button, an e-stop button,
// applied at each SYN_REPORT), the axis normalisation (range, dead zone, inversion) and what the controller reads
// when the deadman is released. Pure: no I/O, no allocation; drivers.evdev_joystick reads the device.
#pragma once

#include <linux/input.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace trellis::drivers::evdev {

// ---- axis normalisation -----------------------------------------------------------------------------------

struct AxisCalibration {
  double min = -32768.0;    // raw value at one end stop
  double max = 32767.0;     // raw value at the other
  double dead_zone = 0.05;  // fraction of the half range around the centre that reads 0, in [0, 1)
  bool invert = false;      // negate the result
  double tolerance = 0.02;  // raw values beyond the range by more than this fraction of it count as out of range
};

// Raw value -> [-1, 1]: centre c = (min + max) / 2 and half range h = (max - min) / 2, x = (v - c) / h clamped;
// the dead zone d maps |x| <= d to 0 and rescales the rest, x' = sign(x) (|x| - d) / (1 - d), so that the
// output is continuous and still reaches +-1; then negated if inverted.
double normalise_axis(double raw, const AxisCalibration& c) noexcept;
// Whether a raw value lies within the range (widened by the tolerance).
bool axis_in_range(double raw, const AxisCalibration& c) noexcept;

// ---- the event stream -------------------------------------------------------------------------------------

inline constexpr std::size_t kEventSize = sizeof(input_event);

// Turns bytes into whole input_event records; a record split across reads is kept for the next call.
class EventDecoder {
 public:
  template <class OnEvent>
  int feed(std::span<const std::uint8_t> bytes, OnEvent&& on_event) {
    int n = 0;
    for (const std::uint8_t b : bytes) {
      partial_[have_++] = b;
      if (have_ == kEventSize) {
        input_event e;
        static_assert(sizeof e == kEventSize);
        __builtin_memcpy(&e, partial_.data(), kEventSize);
        have_ = 0;
        on_event(e);
        ++n;
      }
    }
    return n;
  }
  void reset() noexcept { have_ = 0; }
  std::size_t pending_bytes() const noexcept { return have_; }

 private:
  std::array<std::uint8_t, kEventSize> partial_{};
  std::size_t have_ = 0;
};

// ---- the joystick state -----------------------------------------------------------------------------------

struct JoystickConfig {
  int axis_u = ABS_Y;  // ABS_* code of the surge axis (pitch, forward/back)
  int axis_r = ABS_X;  // ABS_* code of the yaw-rate axis (roll, left/right)
  AxisCalibration u, r;
  int deadman_button = BTN_TL;  // KEY_*/BTN_* code; -1: no deadman (the stick always counts)
  int estop_button = BTN_EAST;  // -1: none
  bool estop_latch = true;      // the e-stop holds until its button is up and the deadman is pressed again
};

struct EventCounts {
  std::uint64_t events = 0;        // records decoded
  std::uint64_t frames = 0;        // SYN_REPORTs applied
  std::uint64_t rejected = 0;      // records of an unknown type, or codes beyond the kernel's maxima
  std::uint64_t out_of_range = 0;  // axis values beyond the calibrated range (clamped, still used)
  std::uint64_t syn_dropped =
      0;  // SYN_DROPPED: the kernel's buffer overflowed; events until the next SYN_REPORT are dropped
};

// The raw state as the events build it. Changes are collected and become visible at SYN_REPORT, so that one
// frame (both axes of one movement) is applied at once.
class JoystickState {
 public:
  explicit JoystickState(const JoystickConfig& config) : config_(config) {}

  void on_event(const input_event& e) noexcept;
  // After a reconnect or a SYN_DROPPED resynchronisation: the state as the device reports it now
  // (EVIOCGABS/EVIOCGKEY), or released and centred when it cannot tell.
  void set_state(double raw_u, double raw_r, bool deadman_down, bool estop_down) noexcept;
  void set_released() noexcept;
  // Whether a SYN_DROPPED asks the caller to resynchronise from the device (cleared by the call).
  bool take_resync_request() noexcept;

  double raw_u() const noexcept { return committed_.raw_u; }
  double raw_r() const noexcept { return committed_.raw_r; }
  double u() const noexcept { return normalise_axis(committed_.raw_u, config_.u); }
  double r() const noexcept { return normalise_axis(committed_.raw_r, config_.r); }
  bool deadman_down() const noexcept { return config_.deadman_button < 0 || committed_.deadman; }
  bool estop_down() const noexcept { return committed_.estop; }
  // The e-stop verdict (latched unless configured otherwise).
  bool estop_active() const noexcept { return estop_latched_ || committed_.estop; }
  const EventCounts& counts() const noexcept { return counts_; }
  const JoystickConfig& config() const noexcept { return config_; }

 private:
  struct Snapshot {
    double raw_u = 0.0, raw_r = 0.0;
    bool deadman = false, estop = false;
  };
  void commit() noexcept;

  JoystickConfig config_;
  Snapshot pending_, committed_;
  bool dropping_ = false;  // after SYN_DROPPED, until the next SYN_REPORT
  bool resync_ = false;
  bool estop_latched_ = false;
  bool estop_seen_up_ = true;  // the e-stop button was released since the latch
  EventCounts counts_;
};

// ---- what the controller reads --------------------------------------------------------------------------------

enum class LossAction : std::uint8_t { release, stop };

struct StickVerdict {
  double u_joy = 0.0, r_joy = 0.0;  // what the controller's stick input gets
  bool engaged = false;             // the operator's stick counts (link up and deadman held)
  bool released = false;            // the stick reads as the force-feedback target (deadman up or link lost)
  bool stop = false;  // a stop is requested (e-stop, or link lost with LossAction::stop, or no target)
};

// link: the device is open and delivering. With the link and the deadman held, the stick is the operator's
// (u, r). Otherwise the stick reads as its target (u_m, r_m): the blend (Eqs. (37)-(41)) then sees no intent,
// V_h = 0, and gives u = u_a exactly (docs/deploy.md, "Hardware drivers"). A non-finite target cannot be
// followed: the stick reads (0, 0) and a stop is requested. The e-stop requests a stop whatever the rest says.
StickVerdict decide_stick(bool link, bool deadman, bool estop, double u, double r, double target_u,
                          double target_r, LossAction on_loss) noexcept;

}  // namespace trellis::drivers::evdev
