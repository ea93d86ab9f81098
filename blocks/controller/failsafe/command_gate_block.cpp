// failsafe.command_gate: the last stage before the actuators. A zero velocity command whenever any stop request
// is non-zero (pose stale, joystick link lost in "stop" mode, obstacles stale, ...) or the requested command is
// not finite; otherwise the command clamped to the vehicle's limits. The same rule runs inside dds.cmd_vel_writer
// on the robot (blocks/controller/failsafe/failsafe.h); this block puts it in a simulated graph.

#include "blocks/controller/failsafe/failsafe.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

class CommandGateBlock final : public Block {
 public:
  CommandGateBlock(const Params& p, Declarations& d)
      : limits_{p.real("max_u"), p.real("max_r")} {
    u_in_ = d.input("u", 2, "requested command [u (m/s), r (rad/s)]");
    stop_ = d.optional_input("stop", static_cast<int>(p.integer("stop_width")),
                             "stop requests, one per element (non-zero or NaN: stop); unconnected: none");
    u_ = d.output("u", 2, "the command to send: zero while stopped, else the request clamped to the limits");
    stopped_ = d.output("stopped", 1, "1 while the command is forced to zero");
    reasons_ = d.output("stop_reasons", 1, "bit i set while stop[i] requests a stop (as a number)");
  }
  void output(const Tick&) override {
    const auto u = in<2>(u_in_);
    const std::uint32_t mask = connected(stop_) ? failsafe::stop_mask({in(stop_).data(), static_cast<std::size_t>(width(stop_))}) : 0u;
    const failsafe::GateResult g = failsafe::gate_command(u[0], u[1], mask, limits_);
    out<2>(u_) = Eigen::Vector2d(g.u, g.r);
    out(stopped_)[0] = g.stopped ? 1.0 : 0.0;
    out(reasons_)[0] = static_cast<double>(g.stop_reasons);
  }

 private:
  failsafe::CommandLimits limits_;
  InputPort u_in_, stop_;
  OutputPort u_, stopped_, reasons_;
};

BlockType command_gate_type() {
  return {"failsafe.command_gate",
          "Zero command on any stop request or a non-finite command; otherwise the command within the limits.",
          "u_out = 0 when any element of `stop` is non-zero (NaN included) or u is not finite; otherwise u clamped "
          "to [-max_u, max_u] x [-max_r, max_r]. stop_reasons has bit i set for each requesting element (at most "
          "32). dds.cmd_vel_writer applies the same rule before it publishes; docs/deploy.md, Fail-safes.",
          {param::real("max_u", 1.0, "m/s", "largest |surge speed| sent (Husky A200: 1.0)").in(Interval::above(0)),
           param::real("max_r", 2.0, "rad/s", "largest |yaw rate| sent").in(Interval::above(0)),
           param::integer("stop_width", 1, "width of the stop input (one element per stop reason)")
               .in(Interval::closed(1, 32))},
          factory_of<CommandGateBlock>()};
}

TRELLIS_REGISTER_BLOCK(command_gate_type());

}  // namespace
}  // namespace trellis
