// io.monotonic_clock: CLOCK_MONOTONIC in seconds, the clock every process of a machine shares. Logged beside a
// deployed graph's signals, it aligns the logs of several processes (robot, operator station, simulated robot)
// and places events such as a killed process on each log's time axis (tests/deploy).

#include <chrono>

#include "runtime/registry.h"

namespace trellis::drivers {
namespace {

// The same clock as the DDS blocks' sample ages (io/dds/blocks/support.h: monotonic_s), read directly so that
// this block needs no DDS.
double monotonic_s() noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

class MonotonicClockBlock final : public Block {
 public:
  MonotonicClockBlock(const Params&, Declarations& d) {
    t_ = d.output("t", 1, "CLOCK_MONOTONIC at this hit (s since an arbitrary start, shared by the machine)");
  }
  void initialize() override { out(t_)[0] = monotonic_s(); }
  void output(const Tick&) override { out(t_)[0] = monotonic_s(); }

 private:
  OutputPort t_;
};

TRELLIS_REGISTER_BLOCK((BlockType{"io.monotonic_clock",
                                  "The machine's monotonic clock (s): aligns the logs of several processes.",
                                  "Reads CLOCK_MONOTONIC at each hit (an io block: the wall clock is its purpose). "
                                  "Not deterministic; for deployment logs only.",
                                  {},
                                  factory_of<MonotonicClockBlock>()}));

}  // namespace
}  // namespace trellis::drivers
