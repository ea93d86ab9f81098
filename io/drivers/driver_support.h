// What the driver blocks share (header only, so that the pure library stays free of the runtime): the device
// lifecycle (open in initialize(), lose, reopen lazily from the tick), the read loop, common parameters and
// metric names. Times are graph time (tick.t): the real-time executor keeps it on the wall clock (it advances one
// base period per executed tick; skipped deadlines are counted in rt_missed_deadlines), and in tests it is exact.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/drivers/device.h"
#include "runtime/metrics.h"
#include "runtime/param.h"

namespace trellis::drivers {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The device's life: open / lost / reopened. Ages and deadlines in graph time.
struct Link {
  double reopen_interval = 1.0;  // s between reopen attempts after a loss
  double timeout = 1.0;          // s without bytes before a silent device counts as lost (<= 0: never)
  bool open = false;
  bool ever_data = false;
  double opened_at = 0.0;     // t of the last successful open
  double last_data_at = 0.0;  // t of the last bytes
  double next_attempt = 0.0;  // t of the next reopen attempt
  std::uint64_t disconnects = 0, reopens = 0, reopen_failures = 0, read_errors = 0;
  int last_errno = 0;

  void opened(double t) noexcept {
    open = true;
    opened_at = t;
    last_data_at = t;
  }
  void lost(double t, int err) noexcept {
    if (open) ++disconnects;
    open = false;
    last_errno = err;
    next_attempt = t + reopen_interval;
  }
  void data(double t) noexcept {
    ever_data = true;
    last_data_at = t;
  }
  // The device is open and (with a timeout) delivered bytes recently.
  bool up(double t) const noexcept { return open && (timeout <= 0.0 || t - last_data_at <= timeout + 1e-9); }
  bool should_retry(double t) const noexcept { return !open && t + 1e-9 >= next_attempt; }
  void report(MetricsReport& m, const std::string& prefix) const {
    m.set(prefix + "disconnects", static_cast<std::int64_t>(disconnects));
    m.set(prefix + "reopens", static_cast<std::int64_t>(reopens));
    m.set(prefix + "reopen_failures", static_cast<std::int64_t>(reopen_failures));
    m.set(prefix + "read_errors", static_cast<std::int64_t>(read_errors));
    m.set(prefix + "link_up_at_end", static_cast<std::int64_t>(open));
  }
};

// Reads everything that is there (at most `max_reads` reads of the buffer), handing the bytes to `on_bytes`.
// Returns false when the device is gone (end of file, ENODEV, EIO, ...): the caller closes it and reports a lost
// link.
template <class OnBytes>
bool drain(int fd, std::span<std::uint8_t> buffer, int max_reads, int& error, OnBytes&& on_bytes) {
  error = 0;
  for (int i = 0; i < max_reads; ++i) {
    const ReadResult r = read_some(fd, buffer);
    if (r.status == ReadStatus::data) {
      on_bytes(std::span<const std::uint8_t>(buffer.data(), r.bytes));
      if (r.bytes < buffer.size()) return true;  // the buffer was not filled: nothing more is waiting
      continue;
    }
    if (r.status == ReadStatus::would_block) return true;
    error = r.status == ReadStatus::closed ? 0 : r.error;
    return false;
  }
  return true;
}

// Counts how long and how often a condition held (metrics.json).
struct ConditionTime {
  bool active = false;
  std::uint64_t events = 0;
  double seconds = 0.0;
  double last_t = kNaN;
  void record(bool now, double t) noexcept {
    if (std::isfinite(last_t) && active && t > last_t) seconds += t - last_t;
    if (now && !active) ++events;
    active = now;
    last_t = t;
  }
  // metrics.json: <prefix><what>_events and <prefix><what>_s.
  void report(MetricsReport& m, const std::string& prefix, const char* what) const {
    m.set(prefix + what + "_events", static_cast<std::int64_t>(events));
    m.set(prefix + what + "_s", seconds);
  }
};

inline std::string metric_prefix(const Params& p) { return "drivers." + p.text("metrics_name") + "."; }

inline ParamSpec metrics_name_param(const std::string& fallback) {
  return param::text("metrics_name", fallback,
                     "name of this driver's entries in metrics.json: drivers.<name>.<what>");
}
inline ParamSpec reopen_param() {
  return param::real("reopen_interval", 1.0, "s",
                     "after a disconnection, how often to try to reopen the device (from the tick, non-blocking)")
      .in(Interval::above(0));
}

// The device spec of a block: a path, an interface, or "fd:N". Throws ParamError for an empty one.
inline std::string device_of(const Params& p, const char* name) {
  const std::string& s = p.text(name);
  if (s.empty()) throw ParamError(name, "the device must be named (a path, or fd:N for an open descriptor)");
  if (s.rfind("fd:", 0) == 0 && !inherited_fd(s)) throw ParamError(name, "fd:N needs a descriptor number N >= 0");
  return s;
}

// A block that must run periodically (it polls its device at its sample hits).
inline void require_periodic(double period, const char* type) {
  if (!(period > 0.0))
    throw std::invalid_argument(std::string(type) +
                                " polls its device at its sample hits: give it a periodic sample_time");
}

}  // namespace trellis::drivers
