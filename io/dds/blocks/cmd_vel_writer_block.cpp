// dds.cmd_vel_writer: the velocity command to the robot's base (geometry_msgs/Twist on rt/cmd_vel: linear.x = u,
// angular.z = r; or TwistStamped), standing in for the simulated plant named `robot` (input u). The last stage of
// the fail-safes: a zero command while any stop request is set (stale pose, lost joystick in stop mode, ...) or
// the command is not finite, the command clamped to the base's limits otherwise, then ramped with the base's
// acceleration limits (io/dds/blocks/command_ramp.h: a command resuming after a stall rises from what the base
// holds instead of jumping), and a zero command sent and flushed in terminate() (SIGINT/SIGTERM, the end of the
// run, or a failure).

#include <cmath>

#include "blocks/world/plant/base_limiter.h"
#include "io/dds/blocks/command_ramp.h"
#include "io/dds/blocks/endpoints.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

class CmdVelWriterBlock final : public Block {
 public:
  CmdVelWriterBlock(const Params& p, Declarations& d)
      : settings_(resolve_domain(p)),
        topic_(topic_of(p)),
        qos_(qos_of(p)),
        stamped_(p.text("message") == "twist_stamped"),
        frame_id_(p.text("frame_id")),
        limits_{p.real("max_u"), p.real("max_r")},
        max_du_(p.real("max_du")),
        max_dr_(p.real("max_dr")),
        base_timeout_s_(p.real("base_timeout")),
        shutdown_flush_s_(p.real("shutdown_flush")),
        shutdown_repeats_(static_cast<int>(p.integer("shutdown_repeats"))),
        prefix_(metric_prefix(topic_)) {
    u_ = d.input("u", 2, "the command [u (m/s), r (rad/s)]");
    stop_ = d.optional_input("stop", static_cast<int>(p.integer("stop_width")),
                             "stop requests, one per element (non-zero or NaN: send zero); unconnected: none");
    command_ = d.output("command", 2, "what was sent [u, r] (after the gate and the ramp)");
    stopped_ = d.output("stopped", 1, "1 while the command is forced to zero (a stop request or a bad command)");
    reasons_ = d.output("stop_reasons", 1, "bit i set while stop[i] requests a stop");
    bad_ = d.output("rejected", 1, "non-finite commands replaced by zero so far");
  }

  void initialize() override {
    if (stamped_)
      stamped_writer_.open(settings_, topic_, qos_);
    else
      writer_.open(settings_, topic_, qos_);
    out(command_).setZero();
    out(stopped_)[0] = 1.0;
    out(reasons_)[0] = 0.0;
    out(bad_)[0] = 0.0;
  }

  void output(const Tick& tick) override {
    const auto u = in<2>(u_);
    const std::uint32_t mask =
        connected(stop_) ? failsafe::stop_mask({in(stop_).data(), static_cast<std::size_t>(width(stop_))}) : 0u;
    const failsafe::GateResult g = failsafe::gate_command(u[0], u[1], mask, limits_);
    if (g.non_finite) ++non_finite_;
    if (g.saturated) ++saturated_;
    const double dt = started_ && tick.t > last_t_ ? tick.t - last_t_ : 0.0;
    const double now = monotonic_s();
    const double since_send = sent_once_ ? now - sent_at_s_ : failsafe::kInf;
    // The ramp's step is one graph period (the executor advances graph time one base period per executed tick,
    // whatever the wall clock did); whether the base still holds the last command is wall time (R2).
    const double u_sent = ramp_axis(g.u, base_holds(sent_u_, since_send, base_timeout_s_), max_du_, dt);
    const double r_sent = ramp_axis(g.r, base_holds(sent_r_, since_send, base_timeout_s_), max_dr_, dt);
    if (u_sent != g.u || r_sent != g.r) ++ramped_;
    if (send(u_sent, r_sent)) {
      sent_u_ = u_sent;
      sent_r_ = r_sent;
      sent_at_s_ = now;
      sent_once_ = true;
    }
    out<2>(command_) = Eigen::Vector2d(u_sent, r_sent);
    out(stopped_)[0] = g.stopped ? 1.0 : 0.0;
    out(reasons_)[0] = static_cast<double>(g.stop_reasons);
    out(bad_)[0] = static_cast<double>(non_finite_);
    stopped_log_.record(g.stopped, tick.t, dt);
    for (int i = 0; i < 32; ++i) stopped_by_[i] += (g.stop_reasons >> i) & 1u ? 1 : 0;
    started_ = true;
    last_t_ = tick.t;
    ++ticks_;
  }

  // SIGINT/SIGTERM, the end of the run, or a failure: zero, written explicitly and flushed to the reliable
  // readers before the writer is deleted (docs/dds.md: a deleted reliable writer may drop unacknowledged data).
  void terminate() override {
    if (!writer_.is_open() && !stamped_writer_.is_open()) return;
    bool sent = false;
    for (int i = 0; i < shutdown_repeats_; ++i) sent = send(0.0, 0.0) || sent;
    final_zero_sent_ = sent;
    final_zero_acked_ = stamped_ ? stamped_writer_.wait_for_acks(shutdown_flush_s_)
                                 : writer_.wait_for_acks(shutdown_flush_s_);
    out(command_).setZero();
    out(stopped_)[0] = 1.0;
  }

  void report(MetricsReport& m) const override {
    const WriterStats s = stamped_ ? stamped_writer_.stats() : writer_.stats();
    m.set(prefix_ + "written", static_cast<std::int64_t>(s.written));
    m.set(prefix_ + "write_failures", static_cast<std::int64_t>(s.failed));
    m.set(prefix_ + "stop_events", static_cast<std::int64_t>(stopped_log_.events));
    m.set(prefix_ + "stopped_s", stopped_log_.active_time_s);
    m.set(prefix_ + "first_stop_at_s", stopped_log_.first_at_s);
    for (int i = 0; i < 8; ++i)
      m.set(prefix_ + "stopped_ticks_reason_" + std::to_string(i), static_cast<std::int64_t>(stopped_by_[i]));
    m.set(prefix_ + "non_finite_commands", static_cast<std::int64_t>(non_finite_));
    m.set(prefix_ + "saturated_commands", static_cast<std::int64_t>(saturated_));
    m.set(prefix_ + "ramped_commands", static_cast<std::int64_t>(ramped_));
    m.set(prefix_ + "final_zero_sent", static_cast<std::int64_t>(final_zero_sent_));
    m.set(prefix_ + "final_zero_acked", static_cast<std::int64_t>(final_zero_acked_));
  }

 private:
  bool send(double u, double r) noexcept {
    if (stamped_) {
      msg::TwistStamped t{};
      stamp_header(t.header, frame_id_);
      t.twist.linear.x = u;
      t.twist.angular.z = r;
      return stamped_writer_.write(t);
    }
    msg::Twist t{};
    t.linear.x = u;
    t.angular.z = r;
    return writer_.write(t);
  }

  DomainSettings settings_;
  std::string topic_;
  QosProfile qos_;
  bool stamped_;
  std::string frame_id_;
  failsafe::CommandLimits limits_;
  double max_du_, max_dr_, base_timeout_s_;
  double shutdown_flush_s_;
  int shutdown_repeats_;
  std::string prefix_;
  BlockWriter<msg::Twist> writer_;
  BlockWriter<msg::TwistStamped> stamped_writer_;
  failsafe::ConditionLog stopped_log_;
  std::uint64_t stopped_by_[32] = {};
  std::uint64_t non_finite_ = 0, saturated_ = 0, ramped_ = 0, ticks_ = 0;
  double sent_u_ = 0.0, sent_r_ = 0.0, sent_at_s_ = 0.0;  // the last command the base received, and when
  bool sent_once_ = false;
  bool final_zero_sent_ = false, final_zero_acked_ = false;
  bool started_ = false;
  double last_t_ = 0.0;
  InputPort u_, stop_;
  OutputPort command_, stopped_, reasons_, bad_;
};

BlockType cmd_vel_writer_type() {
  std::vector<ParamSpec> params = endpoint_params("cmd_vel", "default", "the base's velocity command");
  params.push_back(param::integer("stop_width", 1, "width of the stop input (one element per stop reason)")
                       .in(Interval::closed(1, 32)));
  params.push_back(param::choice("message", "twist", {"twist", "twist_stamped"},
                                 "geometry_msgs/Twist, or TwistStamped (ROS 2 Jazzy diff_drive_controller)"));
  params.push_back(param::text("frame_id", "base_link", "header.frame_id of TwistStamped"));
  const laws::BaseLimits base;  // the Husky's base (plant.base_limiter's defaults, docs/paper.md D23)
  params.push_back(param::real("max_u", base.max_u, "m/s", "largest |u| sent (Husky A200: 1.0)").in(Interval::above(0)));
  params.push_back(param::real("max_r", base.max_r, "rad/s", "largest |r| sent").in(Interval::above(0)));
  params.push_back(param::real("max_du", base.max_du, "m/s^2",
                               "largest rise of |u| per second (the base's acceleration limit); 0: no ramp")
                       .in(Interval::at_least(0)));
  params.push_back(param::real("max_dr", base.max_dr, "rad/s^2",
                               "largest rise of |r| per second (the base's angular acceleration limit); 0: no ramp")
                       .in(Interval::at_least(0)));
  params.push_back(param::real("base_timeout", 0.5, "s",
                               "the base's command timeout: after this long without a command sent the base is at "
                               "rest and the ramp starts from zero")
                       .in(Interval::above(0)));
  params.push_back(param::real("shutdown_flush", 0.5, "s",
                               "at terminate: how long to wait for reliable readers to acknowledge the zero command")
                       .in(Interval::closed(0, 10)));
  params.push_back(param::integer("shutdown_repeats", 3, "zero commands written at terminate (for best-effort readers)")
                       .in(Interval::closed(1, 100)));
  return {"dds.cmd_vel_writer",
          "Velocity command to the base over DDS (Twist on rt/cmd_vel), with the stop gate and a zero at shutdown.",
          "At each hit publishes [linear.x, angular.z] = u, after the fail-safe gate (blocks/failsafe): zero while any "
          "element of `stop` is non-zero (NaN included) or u is not finite (counted), else u clamped to max_u, max_r "
          "(counted); then ramped: |u| and |r| rise by at most max_du, max_dr per second from what the base holds "
          "(the last command sent, or zero once base_timeout passed without one), while slowing down and stopping "
          "are immediate. terminate() (end of the run, SIGINT/SIGTERM through trellis deploy, or a failure) writes a zero "
          "command shutdown_repeats times and waits up to shutdown_flush for the reliable readers' acknowledgements. "
          "A process killed with SIGKILL sends nothing: the base's own command timeout must stop it (docs/deploy.md). "
          "Metrics: dds.<topic>.stop_events, stopped_s, stopped_ticks_reason_<i>, non_finite_commands, "
          "ramped_commands, final_zero_sent, final_zero_acked, ...",
          std::move(params), factory_of<CmdVelWriterBlock>()};
}

TRELLIS_REGISTER_BLOCK(cmd_vel_writer_type());

}  // namespace
}  // namespace trellis::dds::blocks
