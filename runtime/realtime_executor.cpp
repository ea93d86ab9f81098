#include "runtime/realtime_executor.h"

#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "runtime/percentile.h"

namespace trellis {
namespace {

constexpr std::int64_t kNanosPerSecond = 1'000'000'000;

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNanosPerSecond + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t deadline) {
  timespec ts{};
  ts.tv_sec = deadline / kNanosPerSecond;
  ts.tv_nsec = deadline % kNanosPerSecond;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

struct Summary {
  double median = 0, p99 = 0, max = 0;
};

Summary summarise(std::vector<std::int64_t>& v) {
  if (v.empty()) return {};
  Summary s;
  s.median = percentile(v, 0.5);
  s.p99 = percentile(v, 0.99);
  s.max = static_cast<double>(*std::max_element(v.begin(), v.end()));
  return s;
}

}  // namespace

void RealtimeStats::report(MetricsReport& m) const {
  m.set("rt_ticks", ticks);
  m.set("rt_period_s", period_s);
  m.set("rt_overruns", overruns);
  m.set("rt_missed_deadlines", missed_deadlines);
  m.set("rt_latency_ns_median", latency_ns_median);
  m.set("rt_latency_ns_p99", latency_ns_p99);
  m.set("rt_latency_ns_max", latency_ns_max);
  m.set("rt_compute_ns_median", compute_ns_median);
  m.set("rt_compute_ns_p99", compute_ns_p99);
  m.set("rt_compute_ns_max", compute_ns_max);
  m.set("rt_jitter_ns_median", jitter_ns_median);
  m.set("rt_jitter_ns_p99", jitter_ns_p99);
  m.set("rt_jitter_ns_max", jitter_ns_max);
  m.set("rt_sched_fifo", static_cast<std::int64_t>(realtime_scheduling));
  m.set("rt_memory_locked", static_cast<std::int64_t>(memory_locked));
  m.set("rt_pinned", static_cast<std::int64_t>(pinned));
  std::string w;
  for (const auto& s : warnings) w += (w.empty() ? "" : "; ") + s;
  m.set("rt_warnings", w);
}

RealtimeExecutor::RealtimeExecutor(Simulator& simulator, RealtimeOptions options)
    : simulator_(simulator), options_(options) {}

void RealtimeExecutor::configure_process(RealtimeStats& stats) const {
  if (options_.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) stats.memory_locked = true;
    else stats.warnings.push_back(std::string("memory locking refused (mlockall: ") + std::strerror(errno) + ")");
  }
  if (options_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(options_.cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) == 0) stats.pinned = true;
    else stats.warnings.push_back("CPU " + std::to_string(options_.cpu) + " refused (" + std::strerror(errno) + ")");
  }
  if (options_.priority > 0) {
    sched_param p{};
    p.sched_priority = options_.priority;
    if (sched_setscheduler(0, SCHED_FIFO, &p) == 0) stats.realtime_scheduling = true;
    else
      stats.warnings.push_back("SCHED_FIFO priority " + std::to_string(options_.priority) + " refused (" +
                               std::strerror(errno) + "); running with the default scheduler");
  }
}

RealtimeStats RealtimeExecutor::run() {
  RealtimeStats stats;
  const CompiledGraph& graph = simulator_.graph();
  stats.period_s = graph.base_period.to_double();
  configure_process(stats);

  // Tick k starts at start + k * period, computed from the exact rational, so deadlines never drift.
  const Rational period = graph.base_period;
  auto deadline_of = [&](std::int64_t start, std::int64_t k) {
    __extension__ typedef __int128 wide;
    return start + static_cast<std::int64_t>(static_cast<wide>(k) * period.num * kNanosPerSecond / period.den);
  };
  const std::int64_t period_ns = deadline_of(0, 1);
  const std::int64_t end_ns =
      options_.duration_s >= 0 ? static_cast<std::int64_t>(options_.duration_s * kNanosPerSecond) : -1;

  std::vector<std::int64_t> latency, compute, jitter;
  latency.reserve(options_.max_recorded_ticks);
  compute.reserve(options_.max_recorded_ticks);
  jitter.reserve(options_.max_recorded_ticks);

  simulator_.initialize();
  const std::int64_t start = now_ns() + period_ns;  // one period to settle
  std::int64_t slot = 0;                             // index of the next deadline
  std::int64_t previous_wake = -1;
  for (;;) {
    if (options_.stop != nullptr && options_.stop->load(std::memory_order_relaxed)) break;
    const std::int64_t deadline = deadline_of(start, slot);
    if (end_ns >= 0 && deadline - start > end_ns) break;
    sleep_until_ns(deadline);
    const std::int64_t woke = now_ns();
    const bool more = simulator_.step();
    const std::int64_t done = now_ns();
    ++stats.ticks;
    if (latency.size() < options_.max_recorded_ticks) {
      latency.push_back(woke - deadline);
      compute.push_back(done - woke);
      if (previous_wake >= 0) jitter.push_back(std::llabs(woke - previous_wake - period_ns));
    }
    previous_wake = woke;
    ++slot;
    if (done > deadline_of(start, slot)) {
      ++stats.overruns;
      // Skip the deadlines that have already passed instead of running late ticks back to back.
      while (deadline_of(start, slot) < done) {
        ++slot;
        ++stats.missed_deadlines;
      }
      previous_wake = -1;  // the next interval is not a period: keep it out of the jitter
    }
    if (!more) break;
  }
  simulator_.terminate();

  const Summary l = summarise(latency), c = summarise(compute), j = summarise(jitter);
  stats.latency_ns_median = l.median;
  stats.latency_ns_p99 = l.p99;
  stats.latency_ns_max = l.max;
  stats.compute_ns_median = c.median;
  stats.compute_ns_p99 = c.p99;
  stats.compute_ns_max = c.max;
  stats.jitter_ns_median = j.median;
  stats.jitter_ns_p99 = j.p99;
  stats.jitter_ns_max = j.max;
  return stats;
}

}  // namespace trellis
