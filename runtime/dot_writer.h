#pragma once
// `trellis draw`: the block diagram as Graphviz DOT. Blocks are records with their input ports on the left and
// outputs on the right, wires are labelled with their widths, and subsystem instances become nested clusters.

#include <string>

#include "runtime/compiled_graph.h"

namespace trellis {

std::string graph_to_dot(const CompiledGraph& graph);

}  // namespace trellis
