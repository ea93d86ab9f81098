// math.rate_limiter: limits how fast a signal may rise and fall, as actuators do.
// This block is the worked example of docs/writing-blocks.md.

#include <algorithm>

#include "runtime/registry.h"

namespace trellis {
namespace {

// y[k] = y[k-1] + clamp(u[k] - y[k-1], -falling T, rising T): the limited signal moves toward its input by at most
// the allowed change per sample period T.
double rate_limited(double previous, double input, double rising, double falling, double period) {
  return previous + std::clamp(input - previous, -falling * period, rising * period);
}

class RateLimiterBlock final : public Block {
 public:
  RateLimiterBlock(const Params& p, Declarations& d)
      : rising_(p.real("rising")), falling_(p.real("falling")), initial_(p.real("initial")) {
    u_ = d.input("u", kInheritedWidth, "the signal to limit");
    y_ = d.output_like("y", u_, "the rate-limited signal");
    d.discrete_states_like(u_);  // the previous output, one per element
  }

  void initialize() override {
    discrete_state().setConstant(initial_);
    out(y_).setConstant(initial_);
  }

  void output(const Tick&) override {
    const auto u = in(u_);
    const auto previous = discrete_state();
    auto y = out(y_);
    for (int i = 0; i < u.size(); ++i) y[i] = rate_limited(previous[i], u[i], rising_, falling_, sample_period());
  }

  void update(const Tick&) override { discrete_state() = out(y_); }

 private:
  double rising_, falling_, initial_;
  InputPort u_;
  OutputPort y_;
};

BlockType rate_limiter_type() {
  return {"math.rate_limiter",
          "Limits the rate of change of each element.",
          "At each sample hit the output moves toward the input by at most rising * T (up) or falling * T (down), "
          "T being the block's sample period. Set sample_time, or it inherits the rate of its input (a continuous "
          "input would leave T = 0 and freeze the output: give it a period).",
          {param::real("rising", 1.0, "1/s", "largest rise per second, in units of the signal").in(Interval::above(0)),
           param::real("falling", 1.0, "1/s", "largest fall per second, in units of the signal").in(Interval::above(0)),
           param::real("initial", 0.0, "", "output before the first sample hit")},
          factory_of<RateLimiterBlock>()};
}

TRELLIS_REGISTER_BLOCK(rate_limiter_type());

}  // namespace
}  // namespace trellis
