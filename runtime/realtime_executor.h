#pragma once
// Ticks a graph on the wall clock, for deployment: absolute deadlines on CLOCK_MONOTONIC (no drift), one
// Simulator::step() per deadline, so the controller runs unchanged. Asks for SCHED_FIFO, locked memory and a
// CPU when configured, and runs without them (with a warning) when the system refuses.
//
// An overrun (a tick finishing after the next deadline) is counted and the tick's outputs, including its
// commands, still go out. If the executor falls more than a whole period behind, the missed deadlines are
// skipped and counted rather than run back to back (a burst of late commands helps nobody); graph time then
// advances by one base period per executed tick, so every block still sees its nominal period.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/metrics.h"
#include "runtime/simulator.h"

namespace trellis {

struct RealtimeOptions {
  int priority = 0;            // SCHED_FIFO priority 1..99; 0 leaves the scheduler alone
  int cpu = -1;                // pin to this CPU; -1 leaves the affinity alone
  bool lock_memory = false;    // mlockall(MCL_CURRENT | MCL_FUTURE)
  double duration_s = -1.0;    // stop after this much wall time; < 0: when the graph's clock ends
  const std::atomic<bool>* stop = nullptr;  // checked every tick (set from a signal handler)
  std::size_t max_recorded_ticks = 1 << 22;  // per-tick timing samples kept for statistics
};

struct RealtimeStats {
  std::int64_t ticks = 0;
  std::int64_t overruns = 0;          // ticks that finished after the next deadline
  std::int64_t missed_deadlines = 0;  // deadlines skipped after falling behind
  double period_s = 0.0;
  // Wake-up latency (actual start minus deadline), tick compute time, and period jitter (|start-to-start
  // interval - period|), in nanoseconds.
  double latency_ns_median = 0, latency_ns_p99 = 0, latency_ns_max = 0;
  double compute_ns_median = 0, compute_ns_p99 = 0, compute_ns_max = 0;
  double jitter_ns_median = 0, jitter_ns_p99 = 0, jitter_ns_max = 0;
  bool realtime_scheduling = false;
  bool memory_locked = false;
  bool pinned = false;
  std::vector<std::string> warnings;  // what was asked for and refused

  void report(MetricsReport& into) const;
};

class RealtimeExecutor {
 public:
  RealtimeExecutor(Simulator& simulator, RealtimeOptions options);
  // Initialises the simulator if needed, ticks until the graph ends, the duration passes or `stop` is set,
  // then calls terminate() on every block (io blocks send their safe command there).
  RealtimeStats run();

 private:
  void configure_process(RealtimeStats& stats) const;

  Simulator& simulator_;
  RealtimeOptions options_;
};

}  // namespace trellis
