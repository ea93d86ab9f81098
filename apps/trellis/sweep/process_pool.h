#pragma once
// Runs a campaign's runs in worker processes, up to `jobs` at once, one fresh fork per run. Processes rather
// than threads in one process (docs/campaigns.md, "Why worker processes"): a run that crashes, hangs or leaks
// takes only its own process with it and is recorded as failed; blocks need no audit for mutable globals
// (plugins from elsewhere included); and the fork's copy-on-write memory starts each run from the loaded
// campaign at the cost of a fork (about 0.2 ms). The parent never opens DDS, so forking is safe.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace trellis::sweep {

struct PoolOptions {
  int jobs = 1;
  double run_timeout_s = 600;              // a run still going after this is killed and recorded as failed
  const std::atomic<int>* interrupt = nullptr;  // once set, the runs in flight are killed and the pool returns
};

struct PoolTasks {
  // The next run index to start, or nothing when all have been handed out.
  std::function<std::optional<std::int64_t>()> next;
  // In the child: the finished row (one CSV line) of run k. Must not throw.
  std::function<std::string(std::int64_t k)> run;
  // In the parent: the row of run k whose process ended without one (crash, kill, timeout).
  std::function<std::string(std::int64_t k, const std::string& why, double wall_time_s)> failed;
  // In the parent, as each run finishes, in the order they finish.
  std::function<void(std::int64_t k, const std::string& row)> finished;
  // In the parent, about every 50 ms while it waits (progress, MPI messages); may be empty.
  std::function<void()> idle;
};

// Returns false when it stopped because of options.interrupt (runs in flight are then lost, to be rerun by a
// resumption); true when every run was handed out and finished. Throws std::runtime_error when a process cannot
// be started.
bool run_pool(const PoolTasks& tasks, const PoolOptions& options);

}  // namespace trellis::sweep
