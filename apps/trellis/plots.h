#pragma once
// PNG figures of a run, as the graph's `plots:` section describes them, drawn from DIR/signals.csv.

#include <string>

#include "runtime/compiled_graph.h"

namespace trellis::cli {

void render_plots(const CompiledGraph& graph, const std::string& run_dir);

}  // namespace trellis::cli
