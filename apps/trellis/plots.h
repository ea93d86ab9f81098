#pragma once
// The figures of a run (PNG, SVG or PDF), as the graph's `plots:` section describes them, drawn from
// DIR/signals.csv.

#include <string>
#include <utility>
#include <vector>

#include "io/plot/figure.h"
#include "runtime/compiled_graph.h"
#include "runtime/signal_log.h"

namespace trellis::cli {

// The figure model of each plot (its file name first), from the logged signals. A panel's background is read
// with the world's scene loader (blocks/world/scene/orchard_scene.h); its obstacle signal is drawn record by
// record, labelled with the records' names. Throws std::runtime_error (a signal not logged, a bad scene file).
std::vector<std::pair<std::string, plot::Figure>> figures_of(const CompiledGraph& graph, const SignalTable& table);

// Writes each plot once per format of its PlotSpec::formats.
void render_plots(const CompiledGraph& graph, const std::string& run_dir);

}  // namespace trellis::cli
