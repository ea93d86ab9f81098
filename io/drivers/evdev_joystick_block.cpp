// drivers.evdev_joystick: a gamepad or joystick on a Linux input device (/dev/input/event*), standing in for the
// simulated force-feedback stick (hmi.stick, named `stick`: input target, output stick) on the operator station.
// Two axes normalised to [-1, 1] with dead zones and inversion, a deadman button (the stick counts only while it
// is held; released, the stick reads as the force-feedback target, so that the blend gives u = u_a), an e-stop
// button, and a disconnected device as a lost link. The event decoding and the decisions live in evdev.h.

#include <linux/input.h>
#include <sys/ioctl.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "io/drivers/driver_support.h"
#include "io/drivers/evdev.h"
#include "runtime/registry.h"

namespace trellis::drivers {
namespace {

bool test_bit(const std::uint8_t* bits, int n) { return (bits[n / 8] >> (n % 8)) & 1; }

class EvdevJoystickBlock final : public Block {
 public:
  EvdevJoystickBlock(const Params& p, Declarations& d)
      : path_(device_of(p, "device")),
        grab_(p.boolean("grab")),
        range_u_(p.vector("range_u")),
        range_r_(p.vector("range_r")),
        on_loss_(p.text("on_loss") == "stop" ? evdev::LossAction::stop : evdev::LossAction::release),
        prefix_(metric_prefix(p)),
        state_(evdev::JoystickConfig{}) {
    config_.axis_u = static_cast<int>(p.integer("axis_u"));
    config_.axis_r = static_cast<int>(p.integer("axis_r"));
    config_.u.invert = p.boolean("invert_u");
    config_.r.invert = p.boolean("invert_r");
    config_.u.dead_zone = p.real("dead_zone_u");
    config_.r.dead_zone = p.real("dead_zone_r");
    config_.deadman_button = static_cast<int>(p.integer("deadman_button"));
    config_.estop_button = static_cast<int>(p.integer("estop_button"));
    config_.estop_latch = p.boolean("estop_latch");
    if (config_.axis_u == config_.axis_r) throw ParamError("axis_r", "axis_u and axis_r must be different axes");
    if (config_.deadman_button >= 0 && config_.deadman_button == config_.estop_button)
      throw ParamError("estop_button", "the e-stop and the deadman must be different buttons");
    for (const char* name : {"range_u", "range_r"}) {
      const auto& r = p.vector(name);
      if (!(r[0] == 0.0 && r[1] == 0.0) && !(r[1] > r[0]))
        throw ParamError(name, "give [min, max] with max > min, or [0, 0] to ask the device");
    }
    if (config_.deadman_button < 0)
      d.warn(
          "drivers.evdev_joystick: no deadman button (deadman_button: -1): the stick always counts, and a stick "
          "left centred asks the robot to stop");
    link_.reopen_interval = p.real("reopen_interval");
    link_.timeout = 0.0;  // an input device is silent while nothing moves: only errors and end of file lose it
    target_ = d.input("target", 2,
                      "force-feedback target [u_m, r_m] (normalised, controller.mapped or the robot's "
                      "ForceFeedbackTarget): what the stick reads as while released");
    stick_ = d.output("stick", 2,
                      "what the controller reads [u_joy, r_joy] in [-1, 1]: the operator's axes while the "
                      "deadman is held and the device is there, else the target");
    raw_ = d.output("raw", 2, "the operator's axes [u, r], normalised, whether the deadman is held or not");
    link_out_ =
        d.output("link", 1, "1 while the device is open; 0 after it disappeared (lost link) until it is reopened");
    valid_ = d.output("valid", 1, "the same as link (the name dds.remote_stick uses)");
    stale_ = d.output("stale", 1, "1 - link");
    age_ = d.output("age", 1,
                    "time since the last input frame (SYN_REPORT) (s), +inf before the first; an input device is "
                    "silent while nothing moves, so this is information, not a deadline");
    d.may_be_infinite(age_);
    deadman_ = d.output("deadman", 1, "1 while the deadman button is held (always 1 without a deadman button)");
    estop_ = d.output("estop", 1,
                      "1 while the e-stop is active (latched until released and the deadman pressed again)");
    released_ = d.output("released", 1, "1 while the stick reads as the target (deadman up or link lost)");
    stop_ = d.output("stop", 1,
                     "1 while a stop is requested: e-stop, link lost with on_loss = stop, or a non-finite target");
    buttons_ = d.output(
        "buttons", 3, "[deadman, estop, stop] for dds.joy_writer.buttons (the robot reads stop as Joy button 2)");
    rejected_ =
        d.output("rejected", 1, "input events rejected so far (unknown types, codes beyond the kernel's maxima)");
    d.sample_time(SampleTime::periodic(Rational::make(1, 100)));
  }

  void check() const override { require_periodic(sample_period(), "drivers.evdev_joystick"); }

  void initialize() override {
    if (const auto fd = inherited_fd(path_)) {
      device_.adopt(*fd, true);
      inherited_ = true;
    } else {
      OpenError e;
      const int fd2 = open_input(path_.c_str(), grab_, e);
      if (fd2 < 0)
        throw std::runtime_error("drivers.evdev_joystick: " + e.message(path_) +
                                 " (is the gamepad plugged in, and is this user in group 'input'? docs/deploy.md, "
                                 "Hardware drivers)");
      device_.adopt(fd2, false);
    }
    calibrate_or_throw();
    state_ = evdev::JoystickState(config_);
    last_frame_ = 0;
    has_frame_ = false;
    resync();
    decoder_.reset();
    link_.opened(0.0);
    write_outputs(evdev::decide_stick(true, state_.deadman_down(), state_.estop_active(), state_.u(), state_.r(),
                                      0.0, 0.0, on_loss_),
                  0.0);
  }

  void output(const Tick& tick) override {
    const double t = tick.t;
    if (!device_.is_open() && !inherited_ && link_.should_retry(t)) reopen(t);
    if (device_.is_open()) {
      int err = 0;
      const bool alive = drain(device_.fd(), buffer_, kMaxReads, err, [&](std::span<const std::uint8_t> b) {
        decoder_.feed(b, [&](const input_event& e) { state_.on_event(e); });
      });
      if (state_.take_resync_request()) resync();
      if (!alive) lose(t, err);
    }
    const auto target = in<2>(target_);
    const evdev::StickVerdict v =
        evdev::decide_stick(device_.is_open(), state_.deadman_down(), state_.estop_active(), state_.u(),
                            state_.r(), target[0], target[1], on_loss_);
    if (state_.counts().frames != last_frame_) {
      last_frame_ = state_.counts().frames;
      last_frame_t_ = t;
      has_frame_ = true;
    }
    write_outputs(v, t);
    released_time_.record(v.released, t);
    stop_time_.record(v.stop, t);
    lost_time_.record(!device_.is_open(), t);
  }

  void terminate() override { device_.close(); }

  void report(MetricsReport& m) const override {
    const evdev::EventCounts& c = state_.counts();
    auto n = [&](const char* what, std::uint64_t v) { m.set(prefix_ + what, static_cast<std::int64_t>(v)); };
    m.set(prefix_ + "device_name", name_);
    n("events", c.events);
    n("frames", c.frames);
    n("rejected", c.rejected);
    n("out_of_range", c.out_of_range);
    n("syn_dropped", c.syn_dropped);
    released_time_.report(m, prefix_, "released");
    stop_time_.report(m, prefix_, "stop");
    lost_time_.report(m, prefix_, "link_lost");
    link_.report(m, prefix_);
  }

 private:
  static constexpr int kMaxReads = 16;

  // Axis ranges from the parameters, or from the device (EVIOCGABS); the device must have the axes and buttons.
  void calibrate_or_throw() {
    const int fd = device_.fd();
    char name[128] = {};
    if (::ioctl(fd, EVIOCGNAME(sizeof name - 1), name) >= 0) name_ = name;
    std::uint8_t abs_bits[ABS_MAX / 8 + 1] = {}, key_bits[KEY_MAX / 8 + 1] = {};
    const bool is_evdev = ::ioctl(fd, EVIOCGBIT(EV_ABS, sizeof abs_bits), abs_bits) >= 0;
    if (is_evdev) {
      ::ioctl(fd, EVIOCGBIT(EV_KEY, sizeof key_bits), key_bits);
      for (const int a : {config_.axis_u, config_.axis_r})
        if (a < 0 || a > ABS_MAX || !test_bit(abs_bits, a))
          throw std::runtime_error("drivers.evdev_joystick: " + path_ + " ('" + name_ + "') has no axis " +
                                   std::to_string(a) + " (ABS_* code; list the device's axes with evtest)");
      for (const int b : {config_.deadman_button, config_.estop_button})
        if (b >= 0 && (b > KEY_MAX || !test_bit(key_bits, b)))
          throw std::runtime_error("drivers.evdev_joystick: " + path_ + " ('" + name_ + "') has no button " +
                                   std::to_string(b) +
                                   " (BTN_*/KEY_* code; list the device's buttons with evtest)");
    }
    auto range = [&](const std::vector<double>& given, int axis, evdev::AxisCalibration& c, const char* param) {
      if (!(given[0] == 0.0 && given[1] == 0.0)) {
        c.min = given[0];
        c.max = given[1];
        return;
      }
      input_absinfo info{};
      if (!is_evdev || ::ioctl(fd, EVIOCGABS(axis), &info) < 0 || info.maximum <= info.minimum)
        throw std::runtime_error("drivers.evdev_joystick: " + path_ + " does not report the range of axis " +
                                 std::to_string(axis) + "; set " + param + ": [min, max]");
      c.min = info.minimum;
      c.max = info.maximum;
    };
    range(range_u_, config_.axis_u, config_.u, "range_u");
    range(range_r_, config_.axis_r, config_.r, "range_r");
  }

  // The state as the device reports it now (after opening, or after SYN_DROPPED); released and centred when the
  // descriptor is not an input device (a pipe in tests) or does not answer.
  void resync() {
    const int fd = device_.fd();
    input_absinfo u{}, r{};
    std::uint8_t keys[KEY_MAX / 8 + 1] = {};
    if (fd >= 0 && ::ioctl(fd, EVIOCGABS(config_.axis_u), &u) >= 0 &&
        ::ioctl(fd, EVIOCGABS(config_.axis_r), &r) >= 0 && ::ioctl(fd, EVIOCGKEY(sizeof keys), keys) >= 0) {
      const bool deadman = config_.deadman_button >= 0 && test_bit(keys, config_.deadman_button);
      const bool estop = config_.estop_button >= 0 && test_bit(keys, config_.estop_button);
      state_.set_state(u.value, r.value, deadman, estop);
    } else {
      state_.set_released();
    }
  }

  void reopen(double t) {
    OpenError e;
    const int fd = open_input(path_.c_str(), grab_, e);
    if (fd < 0) {
      ++link_.reopen_failures;
      link_.lost(t, e.error);
      return;
    }
    device_.adopt(fd, false);
    decoder_.reset();
    resync();
    ++link_.reopens;
    link_.opened(t);
  }

  void lose(double t, int err) {
    if (err != 0 && err != ENODEV) ++link_.read_errors;
    device_.close();
    decoder_.reset();
    state_.set_released();  // a latched e-stop stays latched
    link_.lost(t, err);
  }

  void write_outputs(const evdev::StickVerdict& v, double t) {
    out<2>(stick_) = Eigen::Vector2d(v.u_joy, v.r_joy);
    out<2>(raw_) = Eigen::Vector2d(state_.u(), state_.r());
    const bool link = device_.is_open();
    out(link_out_)[0] = link ? 1.0 : 0.0;
    out(valid_)[0] = link ? 1.0 : 0.0;
    out(stale_)[0] = link ? 0.0 : 1.0;
    out(age_)[0] = has_frame_ ? t - last_frame_t_ : kInf;
    const double deadman = state_.deadman_down() && link ? 1.0 : 0.0;
    const double estop = state_.estop_active() ? 1.0 : 0.0;
    const double stop = v.stop ? 1.0 : 0.0;
    out(deadman_)[0] = deadman;
    out(estop_)[0] = estop;
    out(released_)[0] = v.released ? 1.0 : 0.0;
    out(stop_)[0] = stop;
    out<3>(buttons_) = Eigen::Vector3d(deadman, estop, stop);
    out(rejected_)[0] = static_cast<double>(state_.counts().rejected);
  }

  std::string path_;
  bool grab_;
  std::vector<double> range_u_, range_r_;
  evdev::LossAction on_loss_;
  std::string prefix_;
  std::string name_;
  evdev::JoystickConfig config_;
  evdev::JoystickState state_;
  evdev::EventDecoder decoder_;
  Device device_;
  bool inherited_ = false;
  Link link_;
  std::array<std::uint8_t, 64 * evdev::kEventSize> buffer_{};
  ConditionTime released_time_, stop_time_, lost_time_;
  InputPort target_;
  std::uint64_t last_frame_ = 0;
  double last_frame_t_ = 0.0;
  bool has_frame_ = false;
  OutputPort stick_, raw_, link_out_, valid_, stale_, age_, deadman_, estop_, released_, stop_, buttons_,
      rejected_;
};

BlockType evdev_joystick_type() {
  return {
      "drivers.evdev_joystick",
      "Gamepad/joystick on a Linux input device: two axes in [-1, 1], deadman, e-stop, disconnect as lost link.",
      "Ports as hmi.stick (input target, output stick), so that it replaces the stick on the operator station by "
      "name, and as dds.remote_stick (raw, valid, stale, age, released, stop, buttons, rejected), so that it "
      "replaces that on the robot by name too (a gamepad plugged into the robot). Reads the device at every hit "
      "without blocking (struct input_event records; a record split across "
      "reads waits for the rest; changes apply at each SYN_REPORT; after SYN_DROPPED the state is read again "
      "from the device). Axis values become [-1, 1] over [min, max] (range_u/range_r, or the device's EVIOCGABS "
      "range when [0, 0]), with a dead zone d (|x| <= d reads 0, the rest is rescaled to reach 1) and inversion "
      "(evdev's Y grows downwards and X to the right, while u > 0 is forward and r > 0 turns left, so both are "
      "inverted by default). While the deadman button is held the stick is the operator's axes; released, the "
      "stick reads as `target`, the force-feedback target the robot sends, which the shared controller's blend "
      "reads as no intent (V_h = 0): u = u_a exactly, the robot continues automatically. The e-stop button sets "
      "`stop` (latched until the button is up and the deadman is pressed again, unless estop_latch is false); "
      "`buttons` = [deadman, estop, stop] goes to dds.joy_writer so that the robot can stop on Joy button 2. A "
      "read error (ENODEV when the device is unplugged) or end of file is a lost link: stick = target "
      "(on_loss: release) and stop = 1 with on_loss: stop; the device is reopened every reopen_interval "
      "from the tick and its buttons are read again (released when it cannot tell; a latched e-stop stays "
      "latched). A device missing at start, or one without the "
      "configured axes or buttons, is an error of initialize(). Codes are the kernel's "
      "(linux/input-event-codes.h; "
      "`evtest` lists a device's): ABS_X 0, ABS_Y 1, ABS_RX 3, ABS_RY 4; BTN_SOUTH 304 (A), BTN_EAST 305 (B), "
      "BTN_NORTH 307, BTN_WEST 308, BTN_TL 310 (left shoulder), BTN_TR 311, BTN_TRIGGER 288 (joystick trigger).",
      {param::text("device", "/dev/input/trellis-gamepad",
                   "the input device (a udev rule gives the gamepad this name; or "
                   "/dev/input/by-id/...-event-joystick), or fd:N"),
       param::integer("axis_u", ABS_Y, "ABS_* code of the surge (pitch, forward/back) axis")
           .in(Interval::closed(0, ABS_MAX)),
       param::integer("axis_r", ABS_X, "ABS_* code of the yaw-rate (roll, left/right) axis")
           .in(Interval::closed(0, ABS_MAX)),
       param::vector("range_u", {0.0, 0.0}, "", "raw [min, max] of axis_u; [0, 0]: as the device reports it")
           .size(2),
       param::vector("range_r", {0.0, 0.0}, "", "raw [min, max] of axis_r; [0, 0]: as the device reports it")
           .size(2),
       param::boolean("invert_u", true, "negate u (evdev's Y axis grows toward the operator)"),
       param::boolean("invert_r", true, "negate r (evdev's X axis grows to the right; r > 0 turns left)"),
       param::real("dead_zone_u", 0.05, "", "fraction of the half range around the centre that reads 0")
           .in(Interval::closed(0, 0.9)),
       param::real("dead_zone_r", 0.05, "", "fraction of the half range around the centre that reads 0")
           .in(Interval::closed(0, 0.9)),
       param::integer("deadman_button", BTN_TL, "BTN_*/KEY_* code of the deadman (enable) button; -1: none")
           .in(Interval::closed(-1, KEY_MAX)),
       param::integer("estop_button", BTN_EAST, "BTN_*/KEY_* code of the e-stop button; -1: none")
           .in(Interval::closed(-1, KEY_MAX)),
       param::boolean("estop_latch", true,
                      "the e-stop holds until its button is up and the deadman is pressed again"),
       param::choice("on_loss", "release", {"release", "stop"},
                     "device lost: release = the stick reads as the target (u = u_a); stop = also request a stop"),
       param::boolean("grab", false, "take the device exclusively (EVIOCGRAB), so that the desktop ignores it"),
       reopen_param(), metrics_name_param("joystick")},
      factory_of<EvdevJoystickBlock>()};
}

TRELLIS_REGISTER_BLOCK(evdev_joystick_type());

}  // namespace
}  // namespace trellis::drivers
