// monitor.limits: flags where the velocity command, and the executed one behind a plant-side limiter, exceed the
// actuator limits.

#include <cmath>

#include "blocks/monitor/monitors.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

class LimitsBlock final : public Block {
 public:
  LimitsBlock(const Params& p, Declarations& d)
      : u_max_(p.real("u_max") + p.real("tolerance")),
        r_max_(p.real("r_max") + p.real("tolerance")),
        u_max_nominal_(p.real("u_max")),
        r_max_nominal_(p.real("r_max")) {
    u_ = d.input("u", 2, "velocity command [u (m/s), r (rad/s)]");
    exceeded_ = d.output("exceeded", 2, "[|u| > u_max + tolerance, |r| > r_max + tolerance] as 1 / 0");
    utilisation_ = d.output("utilisation", 2, "[|u| / u_max, |r| / r_max]");
    executed_ = d.optional_input("executed", 2,
                                 "the executed command [u, r] behind a plant-side limiter (unconnected: none)");
    executed_exceeded_ = d.output("executed_exceeded", 2,
                                  "[|u| > u_max, |r| > r_max] of the executed command as 1 / 0 (0 when unconnected)");
  }
  void output(const Tick&) override {
    const auto u = in<2>(u_);
    out(exceeded_)[0] = laws::exceeds(u[0], u_max_) ? 1.0 : 0.0;
    out(exceeded_)[1] = laws::exceeds(u[1], r_max_) ? 1.0 : 0.0;
    out(utilisation_)[0] = std::abs(u[0]) / u_max_nominal_;
    out(utilisation_)[1] = std::abs(u[1]) / r_max_nominal_;
    const auto e = in<2>(executed_);  // zeros when unconnected
    out(executed_exceeded_)[0] = laws::exceeds(e[0], u_max_) ? 1.0 : 0.0;
    out(executed_exceeded_)[1] = laws::exceeds(e[1], r_max_) ? 1.0 : 0.0;
  }

 private:
  double u_max_, r_max_;  // with the tolerance
  double u_max_nominal_ = 0.0, r_max_nominal_ = 0.0;
  InputPort u_, executed_;
  OutputPort exceeded_, utilisation_, executed_exceeded_;
};

BlockType limits_type() {
  return {"monitor.limits",
          "Flags |u| > u_max and |r| > r_max of a velocity command and of the executed one (actuator peaks).",
          "exceeded = [|u| > u_max, |r| > r_max] (1 or 0; NaN counts as not exceeded, utilisation shows it) and "
          "utilisation = [|u| / u_max, |r| / r_max] of the command u; executed_exceeded the same flags of the input "
          "executed, the command a plant-side limiter lets through to the plant (unconnected: 0). Reduce exceeded with time_nonzero (seconds over a limit) or "
          "count_rising (how often); the peaks max_abs_u and max_abs_r come from the command itself with max_abs. "
          "Defaults: u_max = 1 m/s (the Husky A200's top speed, Table II), r_max = 2 rad/s (full stick, Table IV).",
          {param::real("u_max", 1.0, "m/s", "surge speed limit").in(Interval::above(0)),
           param::real("r_max", 2.0, "rad/s", "yaw rate limit").in(Interval::above(0)),
           param::real("tolerance", 0.0, "m/s, rad/s",
                       "what a value may exceed its limit by before it counts (rounding of a command held at it)")
               .in(Interval::closed(0, 0.01))},
          factory_of<LimitsBlock>()};
}

TRELLIS_REGISTER_BLOCK(limits_type());

}  // namespace
}  // namespace trellis
