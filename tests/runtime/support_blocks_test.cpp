// Block types that exist only in the test binaries: one with a required parameter, and a counter of sample hits.

#include "runtime/registry.h"

namespace trellis {
namespace {

class NeedsGainBlock final : public Block {
 public:
  NeedsGainBlock(const Params& p, Declarations& d) : gain_(p.real("gain")) { y_ = d.output("y", 1, "the gain"); }
  void output(const Tick&) override { out(y_)[0] = gain_; }

 private:
  double gain_;
  OutputPort y_;
};

// Counts its own sample hits in a discrete state: y = [number of updates so far, time of the last output].
class CounterBlock final : public Block {
 public:
  CounterBlock(const Params&, Declarations& d) {
    y_ = d.output("y", 2, "[hits before this one, time of this hit]");
    d.discrete_states(1);
  }
  void output(const Tick& tick) override { out<2>(y_) = Eigen::Vector2d(discrete_state()[0], tick.t); }
  void update(const Tick&) override { discrete_state()[0] += 1.0; }

 private:
  OutputPort y_;
};

// An optional input of inherited width: y = [width of u, sum of u]; with `echo`, also echo = u (as wide as u).
class OptionalWidthBlock final : public Block {
 public:
  OptionalWidthBlock(const Params& p, Declarations& d) {
    u_ = d.optional_input("u", kInheritedWidth, "anything; absent when unconnected");
    y_ = d.output("y", 2, "[width of u, sum of u]");
    if (p.boolean("echo")) echo_ = d.output_like("echo", u_, "u");
  }
  void output(const Tick&) override {
    out<2>(y_) = Eigen::Vector2d(width(u_), in(u_).sum());
    if (echo_.index >= 0) out(echo_) = in(u_);
  }

 private:
  InputPort u_;
  OutputPort y_, echo_;
};

TRELLIS_REGISTER_BLOCK((BlockType{"test.optional_width", "Test block with an optional input of inherited width.", "",
                                  {param::boolean("echo", false, "also output u")},
                                  factory_of<OptionalWidthBlock>()}));
TRELLIS_REGISTER_BLOCK((BlockType{"test.needs_gain", "Test block with a required parameter.", "",
                                  {param::real("gain", 0, "", "a gain").required()}, factory_of<NeedsGainBlock>()}));
TRELLIS_REGISTER_BLOCK((BlockType{"test.counter", "Test block counting its sample hits.", "", {},
                                  factory_of<CounterBlock>()}));

}  // namespace
}  // namespace trellis

#include <chrono>
#include <thread>

namespace trellis {

bool sleeper_terminated = false;

namespace {

// Sleeps in output() at one tick, to force an executor overrun; records terminate() in a global flag.
class SleeperBlock final : public Block {
 public:
  SleeperBlock(const Params& p, Declarations& d) : at_tick_(p.integer("at_tick")), ms_(p.real("sleep_ms")) {
    y_ = d.output("ticks", 1, "ticks seen");
  }
  void output(const Tick& tick) override {
    if (tick.k == at_tick_) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(ms_));
    out(y_)[0] = static_cast<double>(tick.k);
  }
  void terminate() override { sleeper_terminated = true; }

 private:
  std::int64_t at_tick_;
  double ms_;
  OutputPort y_;
};

TRELLIS_REGISTER_BLOCK((BlockType{"test.sleeper", "Test block that sleeps at one tick.", "",
                                  {param::integer("at_tick", 3, ""), param::real("sleep_ms", 30, "ms", "")},
                                  factory_of<SleeperBlock>()}));

}  // namespace
}  // namespace trellis
