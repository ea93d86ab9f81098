// dds.telemetry_writer: the shared controller's state for the operator station and rosbag2
// (trellis_msgs/SharedControlTelemetry on rt/trellis/telemetry): tracking error, lambda, V, time scaling, intent
// weights, CBF terms, automatic and sent commands, and the fail-safe (watchdog) state as flags.

#include <cmath>

#include "io/dds/blocks/endpoints.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

namespace tm = msg::telemetry;

class TelemetryWriterBlock final : public Block {
 public:
  TelemetryWriterBlock(const Params& p, Declarations& d)
      : settings_(resolve_domain(p)),
        topic_(topic_of(p)),
        qos_(qos_of(p)),
        decimation_(p.integer("decimation")),
        frame_id_(p.text("frame_id")),
        prefix_(metric_prefix(topic_)) {
    auto opt = [&](const char* name, int w, const char* doc) { return d.optional_input(name, w, doc); };
    error_ = opt("error", 3, "body-frame tracking error [x~_b, y~_b, psi~_b] (controller.error)");
    lambda_ = opt("lambda", 1, "lambda (controller.lambda)");
    V_ = opt("V", 1, "Lyapunov function V (controller.V)");
    h_ = opt("h", 1, "reference time h (controller.h)");
    epsilon_ = opt("epsilon", 1, "time-scale rate epsilon (controller.epsilon)");
    weights_ = opt("weights", 2, "intent weights [e^-V_hx, e^-V_hpsi] (controller.weights); unconnected: automatic");
    cbf_active_ = opt("cbf_active", 1, "CBF active (controller.cbf_active)");
    B_ = opt("B", 1, "barrier B (controller.B)");
    I_ = opt("I", 1, "I (controller.I)");
    J_ = opt("J", 1, "J (controller.J)");
    u_a_ = opt("u_a", 2, "automatic command u_a (controller.u_a)");
    u_ = opt("u", 2, "the command sent (dds.cmd_vel_writer.command)");
    pose_stale_ = opt("pose_stale", 1, "pose stale (dds.pose_reader.stale)");
    joy_stale_ = opt("joy_stale", 1, "joystick link lost (dds.remote_stick.stale)");
    obstacles_stale_ = opt("obstacles_stale", 1, "obstacles stale (dds.obstacle_reader.stale)");
    released_ = opt("released", 1, "human input released by the fail-safe (dds.remote_stick.released)");
    stopped_ = opt("stopped", 1, "zero command forced (dds.cmd_vel_writer.stopped)");
    rejected_ = d.optional_input("rejected", static_cast<int>(p.integer("rejected_width")),
                                 "rejected-message counters of the readers (summed), e.g. a math.mux of their "
                                 "`rejected` outputs");
    flags_ = d.output("flags", 1, "the watchdog_flags sent (bits: 1 pose stale, 2 joy stale, 4 obstacles stale, 8 "
                                  "input rejected this tick, 16 stopped, 32 human released, 64 late tick, 128 "
                                  "shutdown)");
    mode_ = d.output("mode", 1, "mode sent: 0 automatic, 1 shared, 2 manual, 3 stopped");
  }

  void initialize() override {
    writer_.open(settings_, topic_, qos_);
    out(flags_)[0] = 0.0;
    out(mode_)[0] = 0.0;
  }

  void output(const Tick& tick) override {
    // A late tick (this block's period stretched by more than half a period) is flagged; the executor's own
    // overrun count (metrics.json rt_overruns) is the authoritative one.
    const double now = monotonic_s();
    bool late = false;
    if (have_last_ && sample_period() > 0.0 && now - last_call_s_ > 1.5 * sample_period()) {
      late = true;
      ++late_ticks_;
    }
    have_last_ = true;
    last_call_s_ = now;

    double rejected_total = 0.0;
    if (connected(rejected_)) rejected_total = in(rejected_).sum();
    const bool rejected_now = rejected_total > last_rejected_;
    last_rejected_ = rejected_total;

    std::uint32_t flags = 0;
    if (on(pose_stale_)) flags |= tm::kPoseStale;
    if (on(joy_stale_)) flags |= tm::kJoyStale;
    if (on(obstacles_stale_)) flags |= tm::kObstaclesStale;
    if (rejected_now) flags |= tm::kInputRejected;
    if (on(stopped_)) flags |= tm::kStopped;
    if (on(released_)) flags |= tm::kHumanReleased;
    if (late) flags |= tm::kOverrun;

    msg::SharedControlTelemetry& m = msg_;
    m = msg::SharedControlTelemetry{};
    stamp_header(m.header, frame_id_);
    m.tick = static_cast<std::uint64_t>(tick.k);
    const auto e = in<3>(error_);
    m.error_x_b = finite(e[0]);
    m.error_y_b = finite(e[1]);
    m.error_psi_b = finite(e[2]);
    m.lambda = finite(in_scalar(lambda_));
    m.lyapunov_v = finite(in_scalar(V_));
    m.h = finite(in_scalar(h_));
    m.epsilon = finite(in_scalar(epsilon_));
    const auto w = in<2>(weights_);
    m.intent_weight_x = connected(weights_) ? finite(w[0]) : 1.0;
    m.intent_weight_psi = connected(weights_) ? finite(w[1]) : 1.0;
    m.cbf_active = on(cbf_active_);
    m.cbf_b = finite(in_scalar(B_));
    m.cbf_i = finite(in_scalar(I_));
    m.cbf_j = finite(in_scalar(J_));
    const auto ua = in<2>(u_a_);
    m.u_auto = finite(ua[0]);
    m.r_auto = finite(ua[1]);
    const auto u = in<2>(u_);
    m.u_cmd = finite(u[0]);
    m.r_cmd = finite(u[1]);
    const double wmin = std::min(m.intent_weight_x, m.intent_weight_psi);
    m.mode = (flags & tm::kStopped) ? tm::kModeStopped
             : wmin >= 0.9          ? tm::kModeAutomatic
             : wmin <= 0.1          ? tm::kModeManual
                                    : tm::kModeShared;
    m.watchdog_flags = flags;
    m.overrun_count = late_ticks_;
    m.rejected_count = static_cast<std::uint64_t>(rejected_total > 0 ? rejected_total : 0);
    m.tick_compute_time = 0.0;  // not visible to a block; metrics.json has rt_compute_ns_*
    if (hits_++ % decimation_ == 0) (void)writer_.write(m);
    out(flags_)[0] = static_cast<double>(flags);
    out(mode_)[0] = static_cast<double>(m.mode);
  }

  void terminate() override {
    if (!writer_.is_open()) return;
    msg_.watchdog_flags |= tm::kShutdown | tm::kStopped;
    msg_.mode = tm::kModeStopped;
    msg_.u_cmd = msg_.r_cmd = 0.0;
    stamp_header(msg_.header, frame_id_);
    (void)writer_.write(msg_);
    (void)writer_.wait_for_acks(0.1);
  }

  void report(MetricsReport& m) const override {
    m.set(prefix_ + "written", static_cast<std::int64_t>(writer_.stats().written));
    m.set(prefix_ + "late_ticks", static_cast<std::int64_t>(late_ticks_));
    m.set(prefix_ + "sanitised_values", static_cast<std::int64_t>(sanitised_));
  }

 private:
  bool on(InputPort p) const { return connected(p) && in_scalar(p) != 0.0; }
  // Telemetry never carries NaN or infinity (its readers reject such messages): replaced by 0 and counted.
  double finite(double v) {
    if (std::isfinite(v)) return v;
    ++sanitised_;
    return 0.0;
  }

  DomainSettings settings_;
  std::string topic_;
  QosProfile qos_;
  std::int64_t decimation_;
  std::string frame_id_;
  std::string prefix_;
  BlockWriter<msg::SharedControlTelemetry> writer_;
  msg::SharedControlTelemetry msg_{};
  std::int64_t hits_ = 0;
  std::uint64_t late_ticks_ = 0, sanitised_ = 0;
  double last_rejected_ = 0.0;
  bool have_last_ = false;
  double last_call_s_ = 0.0;
  InputPort error_, lambda_, V_, h_, epsilon_, weights_, cbf_active_, B_, I_, J_, u_a_, u_, pose_stale_, joy_stale_,
      obstacles_stale_, released_, stopped_, rejected_;
  OutputPort flags_, mode_;
};

BlockType telemetry_writer_type() {
  std::vector<ParamSpec> params =
      endpoint_params("trellis/telemetry", "default", "controller telemetry (SharedControlTelemetry)");
  params.push_back(param::integer("rejected_width", 1, "width of the rejected input").in(Interval::closed(1, 64)));
  params.push_back(param::integer("decimation", 1, "publish every n-th hit").in(Interval::closed(1, 1000000)));
  params.push_back(param::text("frame_id", "map", "header.frame_id"));
  return {"dds.telemetry_writer",
          "Controller telemetry over DDS (SharedControlTelemetry on rt/trellis/telemetry), with watchdog flags.",
          "Every input is optional (unconnected: zero; weights: automatic). watchdog_flags: POSE_STALE, JOY_STALE, "
          "OBSTACLES_STALE from the readers' stale outputs, INPUT_REJECTED when the summed `rejected` counters grew "
          "this tick, STOPPED from the writer's stopped output, HUMAN_RELEASED from the stick's released output, "
          "OVERRUN when this block's wall-clock period exceeded 1.5 sample periods (a late tick; the executor's "
          "rt_overruns in metrics.json is authoritative), SHUTDOWN on the last message (terminate). mode: stopped if "
          "STOPPED, else automatic when both intent weights >= 0.9, manual when one <= 0.1, else shared. Non-finite "
          "values are sent as 0 and counted (sanitised_values). tick_compute_time is 0 (not visible to blocks).",
          std::move(params), factory_of<TelemetryWriterBlock>()};
}

TRELLIS_REGISTER_BLOCK(telemetry_writer_type());

}  // namespace
}  // namespace trellis::dds::blocks
