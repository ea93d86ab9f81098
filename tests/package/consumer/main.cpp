// A program built against an installed trellis (find_package(trellis)): runs a graph with the runtime linked in,
// as `trellis run` does, without plots. Usage: trellis_consumer GRAPH.yaml OUTPUT_DIR
#include <cstdio>
#include <exception>

#include "runtime/compiled_graph.h"
#include "runtime/run.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: trellis_consumer GRAPH.yaml OUTPUT_DIR\n");
    return 1;
  }
  try {
    auto graph = trellis::compile_graph(trellis::load_graph(argv[1]));
    const trellis::RunResult result = trellis::run_simulation(*graph, argv[2]);
    std::printf("%lld ticks\n", static_cast<long long>(result.ticks));
    return 0;
  } catch (const trellis::GraphError& e) {
    for (const auto& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.str().c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trellis_consumer: %s\n", e.what());
    return 3;
  }
}
