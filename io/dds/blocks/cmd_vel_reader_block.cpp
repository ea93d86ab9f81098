// dds.cmd_vel_reader: the base's side of the velocity command (geometry_msgs/Twist on rt/cmd_vel, or
// TwistStamped), as a Husky driver sees it: used by graphs/deploy/sim_robot.yaml, the simulated robot. Like the
// driver's command timeout, a command older than the deadline is replaced by zero. A command beyond the robot's
// own limits (the base's max_u, max_r: plant.base_limiter's 1 m/s, 2 rad/s by default) is rejected and counted,
// never clamped: a command that large was not computed by the robot's controller (whose writer clamps to the same
// limits), so it is a foreign or broken writer, and driving at the clamped limit on its behalf would obey it.

#include "blocks/world/plant/base_limiter.h"
#include "io/dds/blocks/endpoints.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

class CmdVelReaderBlock final : public HeldSampleReaderBlock {
 public:
  CmdVelReaderBlock(const Params& p, Declarations& d)
      : settings_(resolve_domain(p)),
        topic_(topic_of(p)),
        qos_(qos_of(p)),
        stamped_(p.text("message") == "twist_stamped"),
        limits_{p.real("max_u"), p.real("max_r")},
        prefix_(metric_prefix(topic_)) {
    held_.deadline_s = p.real("deadline");
    u_ = d.output("u", 2, "[u (m/s), r (rad/s)] = [linear.x, angular.z] of the held command; 0 while stale");
    declare_status_outputs(d, "command", "commands rejected so far (non-finite or beyond the limits)");
  }

  void initialize() override {
    if (stamped_)
      stamped_reader_.open(settings_, topic_, qos_);
    else
      reader_.open(settings_, topic_, qos_);
    write_outputs(failsafe::kInf);
  }

  void output(const Tick& tick) override {
    TakeInfo info;
    if (stamped_) {
      if (stamped_reader_.poll(stamped_msg_, info)) accept(stamped_msg_.twist, info);
    } else {
      if (reader_.poll(msg_, info)) accept(msg_, info);
    }
    const double now = monotonic_s();
    write_outputs(held_.age(now));
    held_.tick(!held_.fresh(now), tick.t);
  }

  void report(MetricsReport& m) const override {
    held_.report(m, prefix_, stamped_ ? stamped_reader_.errors() : reader_.errors());
  }

 private:
  void accept(const msg::Twist& t, const TakeInfo& info) {
    const double v[6] = {t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z};
    if (held_.arrive(failsafe::check_twist(v, limits_), seconds_of(info.received))) {
      u_value_ = t.linear.x;
      r_value_ = t.angular.z;
    }
  }
  void write_outputs(double age) {
    const bool fresh = write_status_outputs(age);
    out<2>(u_) = fresh ? Eigen::Vector2d(u_value_, r_value_) : Eigen::Vector2d::Zero();
  }

  DomainSettings settings_;
  std::string topic_;
  QosProfile qos_;
  bool stamped_;
  failsafe::TwistLimits limits_;
  std::string prefix_;
  double u_value_ = 0.0, r_value_ = 0.0;
  BlockReader<msg::Twist> reader_;
  BlockReader<msg::TwistStamped> stamped_reader_;
  msg::Twist msg_{};
  msg::TwistStamped stamped_msg_{};
  OutputPort u_;
};

BlockType cmd_vel_reader_type() {
  std::vector<ParamSpec> params = endpoint_params("cmd_vel", "default", "the base's velocity command");
  params.push_back(param::choice("message", "twist", {"twist", "twist_stamped"}, "Twist or TwistStamped"));
  params.push_back(deadline_param(0.5, "command timeout: an older command is replaced by zero (as the base does)"));
  const laws::BaseLimits base;  // the robot's own limits (plant.base_limiter's defaults, the Husky's base)
  params.push_back(param::real("max_u", base.max_u, "m/s",
                               "|linear.x| beyond this is rejected (counted, not clamped): the base's max speed")
                       .in(Interval::above(0)));
  params.push_back(param::real("max_r", base.max_r, "rad/s",
                               "|angular.z| beyond this is rejected (counted, not clamped): the base's max yaw rate")
                       .in(Interval::above(0)));
  return {"dds.cmd_vel_reader",
          "A base's velocity command input over DDS (Twist on rt/cmd_vel) with a command timeout.",
          "Takes the newest command at each hit without blocking; rejects (counts, holds the last valid) a command "
          "with any non-finite component or |linear.x|, |angular.z| beyond the limits (the robot's own: the base's, "
          "default 1 m/s and 2 rad/s; dds.cmd_vel_writer clamps to the same values, so its commands pass). u = [linear.x, angular.z] "
          "while a valid command is younger than the deadline, else zero (the base's command timeout).",
          std::move(params), factory_of<CmdVelReaderBlock>()};
}

TRELLIS_REGISTER_BLOCK(cmd_vel_reader_type());

}  // namespace
}  // namespace trellis::dds::blocks
