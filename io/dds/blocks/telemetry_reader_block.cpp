// dds.telemetry_reader: the operator station's view of the robot's controller (SharedControlTelemetry on
// rt/trellis/telemetry) as signals to log and plot.

#include <cmath>

#include "io/dds/blocks/endpoints.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

class TelemetryReaderBlock final : public HeldSampleReaderBlock {
 public:
  TelemetryReaderBlock(const Params& p, Declarations& d)
      : settings_(resolve_domain(p)), topic_(topic_of(p)), qos_(qos_of(p)), prefix_(metric_prefix(topic_)) {
    held_.deadline_s = p.real("deadline");
    error_ = d.output("error", 3, "body-frame tracking error [x~_b, y~_b, psi~_b]");
    lambda_ = d.output("lambda", 1, "lambda");
    V_ = d.output("V", 1, "Lyapunov function V");
    h_ = d.output("h", 1, "reference time h (s)");
    epsilon_ = d.output("epsilon", 1, "time-scale rate epsilon");
    weights_ = d.output("weights", 2, "intent weights [e^-V_hx, e^-V_hpsi]");
    cbf_ = d.output("cbf", 4, "[active, B, I, J]");
    u_a_ = d.output("u_a", 2, "automatic command [u, r]");
    u_ = d.output("u", 2, "the command the robot sent [u, r]");
    mode_ = d.output("mode", 1, "0 automatic, 1 shared, 2 manual, 3 stopped");
    flags_ = d.output("flags", 1, "watchdog_flags (see dds.telemetry_writer)");
    counts_ = d.output("counts", 3, "[robot tick, late ticks, messages rejected by the robot]");
    declare_status_outputs(d, "message", "messages rejected here so far (non-finite values, bad mode)");
  }

  void initialize() override {
    reader_.open(settings_, topic_, qos_);
    for (OutputPort p : {error_, lambda_, V_, h_, epsilon_, weights_, cbf_, u_a_, u_, mode_, flags_, counts_})
      out(p).setZero();
    write_status_outputs(failsafe::kInf);
  }

  void output(const Tick& tick) override {
    TakeInfo info;
    if (reader_.poll(m_, info)) {
      const double v[] = {m_.error_x_b, m_.error_y_b, m_.error_psi_b, m_.lambda,   m_.lyapunov_v, m_.h,
                          m_.epsilon,   m_.intent_weight_x,        m_.intent_weight_psi, m_.cbf_b,  m_.cbf_i,
                          m_.cbf_j,     m_.u_auto,    m_.r_auto,   m_.u_cmd,    m_.r_cmd, m_.tick_compute_time};
      failsafe::Verdict verdict = failsafe::all_finite(v) ? failsafe::Verdict::accepted : failsafe::Verdict::non_finite;
      if (verdict == failsafe::Verdict::accepted && m_.mode > msg::telemetry::kModeStopped)
        verdict = failsafe::Verdict::out_of_range;
      if (held_.arrive(verdict, seconds_of(info.received))) publish_signals();
    }
    const double now = monotonic_s();
    write_status_outputs(held_.age(now));
    held_.tick(!held_.fresh(now), tick.t);
  }

  void report(MetricsReport& m) const override { held_.report(m, prefix_, reader_.errors()); }

 private:
  void publish_signals() {
    out<3>(error_) = Eigen::Vector3d(m_.error_x_b, m_.error_y_b, m_.error_psi_b);
    out(lambda_)[0] = m_.lambda;
    out(V_)[0] = m_.lyapunov_v;
    out(h_)[0] = m_.h;
    out(epsilon_)[0] = m_.epsilon;
    out<2>(weights_) = Eigen::Vector2d(m_.intent_weight_x, m_.intent_weight_psi);
    out<4>(cbf_) = Eigen::Vector4d(m_.cbf_active ? 1.0 : 0.0, m_.cbf_b, m_.cbf_i, m_.cbf_j);
    out<2>(u_a_) = Eigen::Vector2d(m_.u_auto, m_.r_auto);
    out<2>(u_) = Eigen::Vector2d(m_.u_cmd, m_.r_cmd);
    out(mode_)[0] = m_.mode;
    out(flags_)[0] = m_.watchdog_flags;
    out<3>(counts_) = Eigen::Vector3d(static_cast<double>(m_.tick), static_cast<double>(m_.overrun_count),
                                      static_cast<double>(m_.rejected_count));
  }

  DomainSettings settings_;
  std::string topic_;
  QosProfile qos_;
  std::string prefix_;
  BlockReader<msg::SharedControlTelemetry> reader_;
  msg::SharedControlTelemetry m_{};
  OutputPort error_, lambda_, V_, h_, epsilon_, weights_, cbf_, u_a_, u_, mode_, flags_, counts_;
};

BlockType telemetry_reader_type() {
  std::vector<ParamSpec> params =
      endpoint_params("trellis/telemetry", "sensor_data", "controller telemetry (SharedControlTelemetry)");
  params.push_back(deadline_param(0.5, "largest age of a message before the view is stale"));
  return {"dds.telemetry_reader",
          "The robot controller's telemetry over DDS as signals (the operator station's view).",
          "Takes the newest SharedControlTelemetry at each hit without blocking and holds its values; a message with "
          "a non-finite value or an unknown mode is rejected and counted. valid/stale/age as the other readers.",
          std::move(params), factory_of<TelemetryReaderBlock>()};
}

TRELLIS_REGISTER_BLOCK(telemetry_reader_type());

}  // namespace
}  // namespace trellis::dds::blocks
