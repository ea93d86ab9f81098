// dds.force_feedback_reader: the operator station's side of the force feedback (ForceFeedbackTarget on
// rt/trellis/force_feedback): the target the stick should follow, for the stick driver (or hmi.stick in the
// loopback demo). While stale or disabled the target is centred (0, 0), as the device does without a command.

#include <algorithm>

#include "io/dds/blocks/endpoints.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

class ForceFeedbackReaderBlock final : public HeldSampleReaderBlock {
 public:
  ForceFeedbackReaderBlock(const Params& p, Declarations& d)
      : settings_(resolve_domain(p)),
        topic_(topic_of(p)),
        qos_(qos_of(p)),
        hold_(p.text("on_stale") == "hold"),
        max_delay_(p.real("max_delay")),
        prefix_(metric_prefix(topic_)) {
    held_.deadline_s = p.real("deadline");
    target_ = d.output("target", 2, "[pitch, roll] the stick should follow; (0, 0) while stale or disabled");
    stiffness_ = d.output("stiffness", 2, "[pitch_stiffness, roll_stiffness] of the held target");
    enabled_ = d.output("enabled", 1, "1 while a fresh, enabled target is held");
    declare_status_outputs(d, "target", "messages rejected so far");
  }

  void initialize() override {
    reader_.open(settings_, topic_, qos_);
    write_outputs(failsafe::kInf);
  }

  void output(const Tick& tick) override {
    TakeInfo info;
    if (reader_.poll(m_, info)) {
      failsafe::Verdict v = failsafe::check_force_feedback(m_.pitch, m_.roll, m_.pitch_stiffness, m_.roll_stiffness);
      if (v == failsafe::Verdict::accepted)
        v = failsafe::check_delay(stamp_seconds(m_.header), 1e-9 * static_cast<double>(ros_now_ns()), max_delay_);
      if (held_.arrive(v, seconds_of(info.received))) value_ = m_;
    }
    const double now = monotonic_s();
    write_outputs(held_.age(now));
    held_.tick(!held_.fresh(now), tick.t);
  }

  void report(MetricsReport& m) const override { held_.report(m, prefix_, reader_.errors()); }

 private:
  void write_outputs(double age) {
    const bool fresh = write_status_outputs(age);
    const bool use = held_.has && (fresh || hold_) && value_.enabled;
    out<2>(target_) = use ? Eigen::Vector2d(std::clamp(value_.pitch, -1.0, 1.0), std::clamp(value_.roll, -1.0, 1.0))
                          : Eigen::Vector2d::Zero();
    out<2>(stiffness_) = Eigen::Vector2d(value_.pitch_stiffness, value_.roll_stiffness);
    out(enabled_)[0] = use && fresh ? 1.0 : 0.0;
  }

  DomainSettings settings_;
  std::string topic_;
  QosProfile qos_;
  bool hold_;
  double max_delay_;
  std::string prefix_;
  BlockReader<msg::ForceFeedbackTarget> reader_;
  msg::ForceFeedbackTarget m_{}, value_{};
  OutputPort target_, stiffness_, enabled_;
};

BlockType force_feedback_reader_type() {
  std::vector<ParamSpec> params = endpoint_params("trellis/force_feedback", "sensor_data",
                                                  "the stick's force-feedback target (ForceFeedbackTarget)");
  params.push_back(deadline_param(0.25, "largest age of a valid target before it is stale"));
  params.push_back(param::choice("on_stale", "centre", {"centre", "hold"},
                                 "while stale: centre the stick target (the device's own behaviour) or hold the last"));
  params.push_back(max_delay_param());
  return {"dds.force_feedback_reader",
          "The force-feedback target from the robot (ForceFeedbackTarget on rt/trellis/force_feedback).",
          "Takes the newest target at each hit without blocking; rejects (counts, holds the last valid) a target "
          "with a non-finite field, |pitch| or |roll| beyond 1.05, or a negative stiffness. target is the held "
          "[pitch, roll] clamped to [-1, 1] while fresh and enabled, else (0, 0) (on_stale: centre).",
          std::move(params), factory_of<ForceFeedbackReaderBlock>()};
}

TRELLIS_REGISTER_BLOCK(force_feedback_reader_type());

}  // namespace
}  // namespace trellis::dds::blocks
