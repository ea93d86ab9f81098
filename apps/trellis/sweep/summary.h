#pragma once
// summary.json of a campaign, computed from its runs.csv (docs/campaigns.md, "summary.json"): per collected
// metric the count, mean, standard deviation, min, the 1/5/50/95/99 % quantiles (nearest rank, as every
// percentile in trellis: runtime/percentile.h) and max over the completed runs; per predicate the failures among
// the runs that report its metric, their rate and a 95 % Wilson score interval; the runs that failed; and the
// worst runs by each `worst` metric, each with the command that reproduces it.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "apps/trellis/sweep/campaign.h"

namespace trellis::sweep {

struct WorstList {
  std::string metric;
  std::vector<std::pair<std::int64_t, double>> runs;  // worst first
};

struct CampaignSummary {
  std::int64_t runs = 0, completed = 0, failed = 0;
  std::int64_t predicate_failures = 0;  // completed runs that fail at least one predicate
  std::vector<WorstList> worst;
  std::string json;
};

// The 95 % Wilson score interval of a proportion of `failures` in `n` trials ([0, 1] when n is 0).
std::pair<double, double> wilson_interval(std::int64_t failures, std::int64_t n);

// Reads `table` (runs.csv of `c`); `runs_expected` is the campaign's (or the shard's) number of runs.
CampaignSummary summarize(const Campaign& c, const std::string& table, std::int64_t runs_expected);

}  // namespace trellis::sweep
