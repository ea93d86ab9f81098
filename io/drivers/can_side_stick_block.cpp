// drivers.can_side_stick: the force-feedback side stick on SocketCAN (the Brunner CLS-P of Sec. V behind its
// CAN gateway, or any stick a message map describes), standing in for the simulated hmi.stick (named `stick`:
// input target, output stick). Reads the stick's position (and buttons, if mapped), writes the position it should
// follow (the mapped automatic input u_m, r_m of Eqs. (34)-(35)) and its stiffness. Frame layouts come from a YAML
// message map (can_map.h); bus-off, error-passive, missing acknowledgements, transmit timeouts and missing frames
// are detected and reported.

#include <linux/can.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "io/drivers/can_map.h"
#include "io/drivers/can_stick.h"
#include "io/drivers/driver_support.h"
#include "io/drivers/evdev.h"
#include "runtime/registry.h"

namespace trellis::drivers {
namespace {

can::MessageMap map_of(const Params& p) {
  const std::string& path = p.text("message_map");
  if (path.empty()) return {};
  try {
    return can::load_message_map(path);
  } catch (const can::MapError& e) {
    throw ParamError("message_map", e.what());
  }
}

class CanSideStickBlock final : public Block {
 public:
  CanSideStickBlock(const Params& p, Declarations& d)
      : interface_(device_of(p, "interface")),
        map_path_(p.text("message_map")),
        map_(map_of(p)),
        monitor_(map_, p.real("axis_tolerance")),
        deadline_(p.real("deadline")),
        send_period_(p.real("send_period")),
        stiffness_{p.real("stiffness_pitch"), p.real("stiffness_roll")},
        on_loss_(p.text("on_loss") == "stop" ? evdev::LossAction::stop : evdev::LossAction::release),
        prefix_(metric_prefix(p)) {
    if (!inherited_fd(interface_) && interface_.size() >= 16)
      throw ParamError("interface", "interface names have at most 15 characters");
    link_.reopen_interval = p.real("reopen_interval");
    link_.timeout = 0.0;
    for (const auto& f : map_.receive) filter_ids_.push_back(can::socket_id(f.id, f.extended));
    if (filter_ids_.size() > 16)
      filter_ids_.clear();  // no kernel filter then: every frame is read and sorted here
    target_ = d.input("target", 2,
                      "position the stick should follow [u_m, r_m] (normalised; controller.mapped, or the "
                      "robot's ForceFeedbackTarget); also what the stick reads as while released");
    stiffness_in_ =
        d.optional_input("stiffness", 2, "[pitch, roll] stiffness to send; unconnected: stiffness_pitch/roll");
    enable_in_ =
        d.optional_input("enable", 1, "non-zero: the target is live (sent as the map's `enable`); unconnected: 1");
    stick_ = d.output("stick", 2,
                      "what the controller reads [u_joy, r_joy] in [-1, 1]: the measured position while the "
                      "link is up (and the deadman held, if mapped), else the target");
    raw_ = d.output("raw", 2, "the last measured position [pitch, roll] (normalised)");
    link_out_ =
        d.output("link", 1, "1 while every receive frame is younger than the deadline and the bus is not off");
    valid_ = d.output("valid", 1, "the same as link (the name dds.remote_stick uses)");
    stale_ = d.output("stale", 1, "1 while a receive frame is older than the deadline (or never came)");
    bus_off_ = d.output("bus_off", 1,
                        "1 from a bus-off error frame until the controller restarts or a frame gets through");
    released_ = d.output("released", 1, "1 while the stick reads as the target");
    stop_ = d.output("stop", 1,
                     "1 while a stop is requested: the stick's e-stop (if mapped), link lost with on_loss = "
                     "stop, or a non-finite target");
    buttons_ =
        d.output("buttons", 3, "[deadman, estop, stop] for dds.joy_writer.buttons (deadman 1 when not mapped)");
    age_ = d.output("age", 1, "age of the oldest receive frame (s), +inf before all have arrived");
    d.may_be_infinite(age_);
    rejected_ =
        d.output("rejected", 1, "frames rejected so far (truncated, out of range, remote requests, short reads)");
    errors_ = d.output("error_frames", 1, "error frames received so far");
    d.sample_time(SampleTime::periodic(Rational::make(1, 100)));
  }

  void check() const override {
    require_periodic(sample_period(), "drivers.can_side_stick");
    if (map_path_.empty())
      throw ParamError("message_map",
                       "drivers.can_side_stick needs a message map (YAML; docs/deploy.md, Hardware drivers)");
  }

  void initialize() override {
    if (map_path_.empty()) throw std::runtime_error("drivers.can_side_stick: no message_map");
    monitor_.reset();
    if (const auto fd = inherited_fd(interface_)) {
      device_.adopt(*fd, true);
      inherited_ = true;
    } else {
      OpenError e;
      const int fd2 = open_can(interface_.c_str(), filter_ids_, e);
      if (fd2 < 0)
        throw std::runtime_error("drivers.can_side_stick: " + e.message(interface_) +
                                 " (is the interface up? ip link set " + interface_ +
                                 " up type can bitrate ...; docs/deploy.md, Hardware drivers)");
      device_.adopt(fd2, false);
    }
    link_.opened(0.0);
    next_send_ = 0.0;
    counter_ = 0;
    write_outputs(evdev::StickVerdict{}, false, 0.0);
  }

  void output(const Tick& tick) override {
    const double t = tick.t;
    if (!device_.is_open() && !inherited_ && link_.should_retry(t)) reopen(t);
    if (device_.is_open()) read_frames(t);
    const bool fresh = monitor_.fresh(t, deadline_);
    const bool link = device_.is_open() && fresh && !monitor_.bus_off() && !monitor_.reading().fault;
    const can::StickReading& r = monitor_.reading();
    const bool deadman = !map_.has(can::RxSignal::deadman) || r.deadman;
    // An e-stop seen on the stick holds while the link is lost (the stick cannot say it was released).
    if (link) estop_held_ = map_.has(can::RxSignal::estop) && r.estop;
    const auto target = in<2>(target_);
    const evdev::StickVerdict v =
        evdev::decide_stick(link, deadman, estop_held_, r.pitch, r.roll, target[0], target[1], on_loss_);
    write_outputs(v, link, t);
    if (device_.is_open() && t + 1e-9 >= next_send_) send(target[0], target[1], t);
    stale_time_.record(!fresh, t);
    bus_off_time_.record(monitor_.bus_off(), t);
    released_time_.record(v.released, t);
  }

  // The last command: the stick centred and the target disabled, as when the station stops.
  void terminate() override {
    if (device_.is_open()) {
      can::CommandValues c;
      c.pitch_stiffness = stiffness_[0];
      c.roll_stiffness = stiffness_[1];
      c.enable = false;
      c.counter = counter_++;
      for (const auto& f : map_.send) {
        can_frame frame;
        can::encode_command(f, c, frame);
        if (::send(device_.fd(), &frame, sizeof frame, MSG_NOSIGNAL) == static_cast<ssize_t>(sizeof frame))
          ++final_sent_;
      }
    }
    device_.close();
  }

  void report(MetricsReport& m) const override {
    const can::StickCounts& c = monitor_.counts();
    auto n = [&](const char* what, std::uint64_t v) { m.set(prefix_ + what, static_cast<std::int64_t>(v)); };
    m.set(prefix_ + "message_map", map_.description);
    n("frames", c.frames);
    n("unknown_id", c.unknown_id);
    n("truncated", c.truncated);
    n("out_of_range", c.out_of_range);
    n("remote", c.remote);
    n("short_records", c.short_records);
    n("error_frames", c.error_frames);
    n("bus_off_events", c.bus_off);
    n("restarts", c.restarts);
    n("no_ack", c.no_ack);
    n("tx_timeouts", c.tx_timeouts);
    n("error_passive_events", c.error_passive);
    n("controller_overflows", c.overflows);
    n("protocol_errors", c.protocol_errors);
    n("sent", sent_);
    n("send_failures", send_failures_);
    n("send_clamped", clamped_);
    n("final_frames_sent", final_sent_);
    stale_time_.report(m, prefix_, "stale");
    m.set(prefix_ + "bus_off_s", bus_off_time_.seconds);
    released_time_.report(m, prefix_, "released");
    link_.report(m, prefix_);
  }

 private:
  static constexpr int kMaxFrames = 256;  // per hit: a 1 Mbit/s bus carries at most ~80 frames per 10 ms

  void read_frames(double t) {
    for (int i = 0; i < kMaxFrames; ++i) {
      can_frame f;
      const ssize_t n = ::read(device_.fd(), &f, sizeof f);
      if (n == static_cast<ssize_t>(sizeof f)) {
        monitor_.on_frame(f, t);
        continue;
      }
      if (n > 0) {
        monitor_.on_short_record();
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
      if (n < 0 && (errno == ENETDOWN || errno == ENOBUFS)) {  // interface down: the socket stays, frames stop
        ++link_.read_errors;
        return;
      }
      lose(t, n == 0 ? 0 : errno);  // end of file (a closed socket pair) or ENODEV (the adapter went away)
      return;
    }
  }

  void send(double target_u, double target_r, double t) {
    next_send_ = send_period_ > 0.0 ? t + send_period_ : t;
    if (map_.send.empty()) return;
    can::CommandValues c;
    const bool finite = std::isfinite(target_u) && std::isfinite(target_r);
    c.pitch_target = finite ? std::clamp(target_u, -1.0, 1.0) : 0.0;
    c.roll_target = finite ? std::clamp(target_r, -1.0, 1.0) : 0.0;
    const auto s = in<2>(stiffness_in_);
    c.pitch_stiffness = connected(stiffness_in_) && std::isfinite(s[0]) && s[0] >= 0.0 ? s[0] : stiffness_[0];
    c.roll_stiffness = connected(stiffness_in_) && std::isfinite(s[1]) && s[1] >= 0.0 ? s[1] : stiffness_[1];
    c.enable = finite && (!connected(enable_in_) || in_scalar(enable_in_) != 0.0);
    c.counter = counter_++;
    for (const auto& f : map_.send) {
      can_frame frame;
      if (!can::encode_command(f, c, frame)) ++clamped_;
      const ssize_t n = ::send(device_.fd(), &frame, sizeof frame, MSG_NOSIGNAL);
      if (n == static_cast<ssize_t>(sizeof frame)) {
        ++sent_;
      } else {
        ++send_failures_;  // EAGAIN/ENOBUFS: the transmit queue is full (bus-off, nobody acknowledging)
      }
    }
  }

  void reopen(double t) {
    OpenError e;
    const int fd = open_can(interface_.c_str(), filter_ids_, e);
    if (fd < 0) {
      ++link_.reopen_failures;
      link_.lost(t, e.error);
      return;
    }
    device_.adopt(fd, false);
    monitor_.reset();
    ++link_.reopens;
    link_.opened(t);
  }

  void lose(double t, int err) {
    if (err != 0 && err != ENODEV) ++link_.read_errors;
    device_.close();
    monitor_.reset();
    link_.lost(t, err);
  }

  void write_outputs(const evdev::StickVerdict& v, bool link, double t) {
    const can::StickReading& r = monitor_.reading();
    const bool fresh = monitor_.fresh(t, deadline_);
    out<2>(stick_) = Eigen::Vector2d(v.u_joy, v.r_joy);
    out<2>(raw_) = Eigen::Vector2d(r.pitch, r.roll);
    out(link_out_)[0] = link ? 1.0 : 0.0;
    out(valid_)[0] = link ? 1.0 : 0.0;
    out(stale_)[0] = fresh ? 0.0 : 1.0;
    out(bus_off_)[0] = monitor_.bus_off() ? 1.0 : 0.0;
    out(released_)[0] = v.released ? 1.0 : 0.0;
    out(stop_)[0] = v.stop ? 1.0 : 0.0;
    const bool deadman = !map_.has(can::RxSignal::deadman) || r.deadman;
    out<3>(buttons_) =
        Eigen::Vector3d(deadman && !v.released ? 1.0 : 0.0, estop_held_ ? 1.0 : 0.0, v.stop ? 1.0 : 0.0);
    out(age_)[0] = monitor_.has_reading() ? monitor_.oldest_age(t) : kInf;
    out(rejected_)[0] = static_cast<double>(monitor_.rejected());
    out(errors_)[0] = static_cast<double>(monitor_.counts().error_frames);
  }

  std::string interface_;
  std::string map_path_;
  can::MessageMap map_;
  can::StickMonitor monitor_;
  double deadline_, send_period_;
  std::array<double, 2> stiffness_;
  evdev::LossAction on_loss_;
  std::string prefix_;
  std::vector<std::uint32_t> filter_ids_;
  Device device_;
  bool inherited_ = false;
  Link link_;
  double next_send_ = 0.0;
  std::uint64_t counter_ = 0, sent_ = 0, send_failures_ = 0, clamped_ = 0, final_sent_ = 0;
  bool estop_held_ = false;
  ConditionTime stale_time_, bus_off_time_, released_time_;
  InputPort target_, stiffness_in_, enable_in_;
  OutputPort stick_, raw_, link_out_, valid_, stale_, bus_off_, released_, stop_, buttons_, age_, rejected_,
      errors_;
};

BlockType can_side_stick_type() {
  return {
      "drivers.can_side_stick",
      "Force-feedback side stick on SocketCAN: position in, target and stiffness out, frames from a YAML map.",
      "Ports as hmi.stick (input target, output stick), so that it replaces the stick on the operator station by "
      "name, and as dds.remote_stick (raw, valid, stale, age, released, stop, buttons, rejected). A raw CAN "
      "socket on `interface` (non-blocking; kernel filters for the map's receive ids; every error "
      "class enabled; fd:N uses an open socket, e.g. one end of a socket pair in tests) is read at every hit: "
      "each receive frame of the message map updates the position [pitch, roll] (rejected when shorter than its "
      "min_dlc or beyond 1 + axis_tolerance; clamped to [-1, 1] otherwise) and the optional deadman, estop and "
      "fault flags. Error frames set bus_off (cleared by a restart or the next frame that gets through) and count "
      "error-passive, missing acknowledgements, transmit timeouts and controller overflows. The link is up while "
      "every receive frame is younger than `deadline`, the bus is not off and no fault is flagged. With the link "
      "(and the deadman held, if mapped) the stick is the measured position; otherwise it reads as `target` "
      "(on_loss: release; the blend sees no intent and u = u_a) and with on_loss: stop a stop is requested. At "
      "every hit (or every send_period) each send frame of the map is written: pitch_target, roll_target "
      "(the target clamped to [-1, 1]; 0 when not finite), pitch/roll stiffness (the stiffness input, else the "
      "parameters), enable (the enable input and a finite target) and a rolling counter, scaled and packed as "
      "the map says; a full transmit queue is counted as a send failure. terminate() sends the target centred "
      "with enable = 0. A socket error or end of file is a lost link (reopened every reopen_interval); ENETDOWN "
      "(interface down) keeps the socket and the frames' ages tell. A missing interface at start is an error of "
      "initialize(). Metrics drivers.<metrics_name>.*.",
      {param::text("interface", "can0", "SocketCAN interface of the stick (or its gateway), or fd:N"),
       param::path("message_map", "",
                   "YAML message map: frame ids, byte offsets, sizes, byte order, signedness and "
                   "scaling of every signal (required; example io/drivers/maps/side_stick_example.yaml)"),
       param::real("deadline", 0.05, "s", "largest age of every receive frame while the link counts as up")
           .in(Interval::above(0)),
       param::real("send_period", 0.0, "s", "time between command frames (0: every hit)")
           .in(Interval::at_least(0)),
       param::real("stiffness_pitch", 1000.0, "",
                   "pitch stiffness sent while the stiffness input is unconnected (Table IV: 1000)")
           .in(Interval::at_least(0)),
       param::real("stiffness_roll", 1000.0, "",
                   "roll stiffness sent while the stiffness input is unconnected (Table IV: 1000)")
           .in(Interval::at_least(0)),
       param::real("axis_tolerance", 0.05, "", "positions beyond 1 + this are rejected (then clamped to [-1, 1])")
           .in(Interval::closed(0, 1)),
       param::choice("on_loss", "release", {"release", "stop"},
                     "link lost: release = the stick reads as the target (u = u_a); stop = also request a stop"),
       reopen_param(), metrics_name_param("side_stick")},
      factory_of<CanSideStickBlock>()};
}

TRELLIS_REGISTER_BLOCK(can_side_stick_type());

}  // namespace
}  // namespace trellis::drivers
