#include "io/dds/ros2/sim_clock.h"

#include <time.h>

#include <atomic>
#include <limits>

namespace trellis::dds::ros2 {
namespace {

// Lock-free: read from every reader block's tick, written by the clock reader's.
std::atomic<int> holders{0};
std::atomic<bool> known{false};
std::atomic<std::int64_t> latest_ns{0};

}  // namespace

void acquire_sim_time() noexcept {
  if (holders.fetch_add(1) == 0) {
    known.store(false);
    latest_ns.store(0);
  }
}
void release_sim_time() noexcept {
  if (holders.load() > 0) holders.fetch_sub(1);
}
bool sim_time_active() noexcept { return holders.load() > 0; }

void set_sim_time_ns(std::int64_t ns) noexcept {
  latest_ns.store(ns);
  known.store(true);
}

std::int64_t ros_time_ns(std::int64_t wall_ns) noexcept {
  if (!sim_time_active()) return wall_ns;
  return known.load() ? latest_ns.load() : 0;
}

std::int64_t realtime_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

double delay_reference_s(std::int64_t wall_ns) noexcept {
  if (!sim_time_active()) return 1e-9 * static_cast<double>(wall_ns);
  if (!known.load()) return std::numeric_limits<double>::infinity();
  return 1e-9 * static_cast<double>(latest_ns.load());
}

}  // namespace trellis::dds::ros2
