#pragma once
// graph.yaml of a run: the graph fully resolved (includes flattened, overrides applied, every parameter written
// out with its default filled in, paths absolute), so that `trellis run graph.yaml` reproduces the run.

#include <string>

#include "runtime/compiled_graph.h"

namespace trellis {

std::string resolved_graph_yaml(const CompiledGraph& graph);

}  // namespace trellis
