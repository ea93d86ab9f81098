#pragma once
// One run of a campaign: the base graph with run k's assignments, simulated without writing files, its
// collected metrics read from the result. Every failure (an invalid sampled value, a solver failure, a
// non-finite signal) becomes a failed row with the error's first line; nothing escapes.

#include <cstdint>
#include <string>

#include "apps/trellis/sweep/campaign.h"
#include "apps/trellis/sweep/run_table.h"

namespace trellis::sweep {

RunRow execute_run(const Campaign& c, std::int64_t k);

// The row of run k that did not finish on its own ("the run's process was killed by signal 9 (Killed)").
RunRow failed_run(const Campaign& c, std::int64_t k, const std::string& why, double wall_time_s);

// The one command that reproduces run k: `trellis run GRAPH -p FILE... --set PATH=VALUE...`, shell-quoted.
std::string reproduce_command(const Campaign& c, std::int64_t k);

}  // namespace trellis::sweep
