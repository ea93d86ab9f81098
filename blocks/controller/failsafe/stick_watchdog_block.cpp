// failsafe.stick_watchdog: the joystick link-loss rule in a simulated graph (e.g. behind a model of a lossy
// link). While the stick sample is older than its deadline the stick reads as its force-feedback target
// ("released": the blend then gives u = u_a) and, in "stop" mode, a stop is requested. dds.remote_stick applies
// the same rule on the robot (blocks/controller/failsafe/failsafe.h).

#include "blocks/controller/failsafe/failsafe.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

class StickWatchdogBlock final : public Block {
 public:
  StickWatchdogBlock(const Params& p, Declarations& d)
      : deadline_(p.real("deadline")),
        action_(p.text("on_loss") == "stop" ? failsafe::LinkLossAction::stop : failsafe::LinkLossAction::release) {
    stick_in_ = d.input("stick", 2, "the measured stick position [u_joy, r_joy]");
    target_ = d.input("target", 2, "the force-feedback target [u_m, r_m] the stick follows when released");
    age_ = d.input("age", 1, "age of the stick sample (s); +inf or NaN: none");
    stick_ = d.output("stick", 2, "what the controller reads: the stick, or the target while the link is lost");
    released_ = d.output("released", 1, "1 while the link is lost and the stick reads as released");
    stop_ = d.output("stop", 1, "1 while a stop is requested (on_loss: stop, or a non-finite target)");
  }
  void output(const Tick&) override {
    const auto s = in<2>(stick_in_);
    const auto t = in<2>(target_);
    const bool ok = failsafe::is_fresh(in_scalar(age_), deadline_);
    const failsafe::StickDecision dec = failsafe::stick_failsafe(ok, s[0], s[1], t[0], t[1], action_);
    out<2>(stick_) = Eigen::Vector2d(dec.u_joy, dec.r_joy);
    out(released_)[0] = dec.released ? 1.0 : 0.0;
    out(stop_)[0] = dec.stop ? 1.0 : 0.0;
  }

 private:
  double deadline_;
  failsafe::LinkLossAction action_;
  InputPort stick_in_, target_, age_;
  OutputPort stick_, released_, stop_;
};

BlockType stick_watchdog_type() {
  return {"failsafe.stick_watchdog",
          "Joystick link-loss rule: past the deadline the stick reads as released (or a stop is requested).",
          "link ok = age <= deadline. While ok, stick = the input. Otherwise stick = target (the stick 'follows its "
          "force-feedback target exactly', so V_h = 0 and the blend of Eqs. (37)-(41) gives u = u_a), released = 1, "
          "and stop = 1 if on_loss is stop. A non-finite target gives stick = 0 and stop = 1.",
          {param::real("deadline", 0.25, "s", "largest stick sample age of a live link (paper: Wi-Fi delay < 0.25 s)")
               .in(Interval::above(0)),
           param::choice("on_loss", "release", {"release", "stop"},
                         "release: continue automatically (u = u_a); stop: request a zero command")},
          factory_of<StickWatchdogBlock>()};
}

TRELLIS_REGISTER_BLOCK(stick_watchdog_type());

}  // namespace
}  // namespace trellis
