#pragma once
// The figures of a campaign (its `plots:`), drawn from runs.csv with the project's plotting code (io/plot): a
// histogram or an empirical CDF of one metric over the completed runs, or a scatter of two columns (metrics or
// varied parameters), one point per run. Each names how many runs it shows.

#include <string>

#include "apps/trellis/sweep/campaign.h"

namespace trellis::sweep {

// Writes every plot of `c` into `dir` (atomically, like a run's figures); throws std::runtime_error.
void write_campaign_plots(const Campaign& c, const std::string& table, const std::string& dir);

}  // namespace trellis::sweep
