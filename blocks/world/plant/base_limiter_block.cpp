// plant.base_limiter: the robot base's own speed and acceleration limiter (ros2_control diff_drive_controller's
// SpeedLimiter), between the controller's command and the plant; law and sources in base_limiter.h.

#include <stdexcept>

#include "blocks/world/plant/base_limiter.h"
#include "runtime/param_table.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

// Husky's base controller updates at 10 Hz (husky_base control_frequency, ROS 1; controller_manager
// update_rate, ROS 2): docs/paper.md D23.
const Rational kHuskyUpdatePeriod = Rational::make(1, 10);

class BaseLimiterBlock final : public Block {
 public:
  BaseLimiterBlock(const Params& p, Declarations& d) {
    read_fields(p, limits_);
    command_ = d.input("command", 2, "commanded [u surge speed (m/s), r yaw rate (rad/s)] (the controller's output)");
    u_ = d.output("u", 2, "executed [u (m/s), r (rad/s)]: the command after the base's limits, held between updates");
    limited_ = d.output("limited", 2,
                        "[surge limited, yaw rate limited]: 1 where the base changed the command, else 0");
    d.discrete_states(2);  // the executed command of the previous update, [u, r]
    d.sample_time(SampleTime::periodic(kHuskyUpdatePeriod));
  }

  void check() const override {
    if (!(sample_period() > 0.0))
      throw std::invalid_argument(
          "plant.base_limiter needs a periodic sample time (it limits the change per update period, as the base "
          "controller does): give it a 'sample_time' such as 0.1");
  }

  void initialize() override {
    discrete_state().setZero();  // the base starts at rest
    out<2>(u_).setZero();
    out<2>(limited_).setZero();
  }

  void output(const Tick&) override {
    const auto command = in<2>(command_);
    const auto previous = discrete_state();
    const laws::VelocityCommand executed = laws::limit_base_command(
        {command[0], command[1]}, {previous[0], previous[1]}, limits_, sample_period());
    out<2>(u_) = Eigen::Vector2d(executed.u, executed.r);
    out<2>(limited_) = Eigen::Vector2d(executed.u != command[0] ? 1.0 : 0.0, executed.r != command[1] ? 1.0 : 0.0);
  }

  void update(const Tick&) override { discrete_state() = out<2>(u_); }

 private:
  laws::BaseLimits limits_;
  InputPort command_;
  OutputPort u_, limited_;
};

BlockType base_limiter_type() {
  return {"plant.base_limiter",
          "The robot base's speed limiter (diff_drive_controller's SpeedLimiter): Husky A200 limits by default.",
          "At each update of the base controller (sample_time, default 0.1 s: the Husky's 10 Hz) each axis of the "
          "command moves from the previous executed value by at most max_du T (surge) or max_dr T (yaw rate), and "
          "is then clamped to |u| <= max_u, |r| <= max_r, in the order of ros2_control's SpeedLimiter "
          "(control_toolbox::RateLimiter::limit; no jerk limit, as on the Husky). The output is held between "
          "updates and starts at rest. Defaults: Clearpath's husky_control/config/control.yaml (1 m/s, 3 m/s^2, "
          "2 rad/s, 6 rad/s^2). A separate block, not an input stage of plant.unicycle, because on the robot it is "
          "a separate stage too: the base's controller limits whatever arrives on cmd_vel, and a deployment "
          "replaces this block and the plant together by the DDS writer and the real base (docs/deploy.md).",
          param_specs<laws::BaseLimits>(),
          factory_of<BaseLimiterBlock>()};
}

TRELLIS_REGISTER_BLOCK(base_limiter_type());

}  // namespace
}  // namespace trellis
