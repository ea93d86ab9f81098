#pragma once
// The checks of a campaign that need its base graph (campaign.h, load_campaign): the graph loads and compiles
// with the campaign's fixed overrides; every varied path exists and takes the campaign's values (a
// representative draw, each end of a distribution, every grid and choice value); every named metric is one the
// graph reports; the campaign's fingerprint over every file a run reads.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "apps/trellis/sweep/campaign.h"
#include "runtime/diagnostics.h"

namespace trellis::sweep {

// Fills c.metrics (the graph's declared metrics when none were named, plus those the predicates, `worst` and
// plots name), c.fingerprint and c.warnings; reports problems to `sink` at the campaign file's places.
void probe_base_graph(Campaign& c, const std::map<std::string, SourceLoc>& metric_refs,
                      const std::vector<std::pair<std::string, SourceLoc>>& scatter_axes,
                      const std::vector<SourceLoc>& set_locs, DiagnosticSink& sink);

}  // namespace trellis::sweep
