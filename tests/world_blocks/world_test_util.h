// Helpers for the world-block tests: run an inline graph and read its signals.
#pragma once

#include <string>
#include <vector>

#include "runtime/compiled_graph.h"
#include "runtime/simulator.h"

namespace trellis::world_test {

inline std::unique_ptr<CompiledGraph> compile_inline(const std::string& yaml) {
  return compile_graph(load_graph_text(yaml, "inline.yaml", "."));
}

inline std::vector<double> signal(const CompiledGraph& g, const std::string& ref_text) {
  std::string why;
  const auto ref = parse_port_ref(ref_text, {}, why);
  const auto [offset, width] = g.resolve_output(*ref);
  return {g.signals.begin() + offset, g.signals.begin() + offset + width};
}

}  // namespace trellis::world_test
