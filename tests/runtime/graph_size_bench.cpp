// Graph-size benchmark (not a test): seconds to load and compile (what `trellis check` does) a chain of N blocks,
// a constant driving N - 1 gains, for N = 10,000 to 100,000. The compiler's stages are iterative worklists and its
// name lookups are indexed, so the time grows about linearly; docs/performance.md records the figures.
// Usage: graph_size_bench [largest N]

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "runtime/compiled_graph.h"

namespace {

using Clock = std::chrono::steady_clock;

std::string chain_graph(int n) {
  std::string text = "clock: {base_period: 0.01, duration: 1}\nblocks:\n";
  text += "  b0: {type: sources.constant, params: {value: [1]}}\n";
  for (int i = 1; i < n; ++i) text += "  b" + std::to_string(i) + ": {type: math.gain}\n";
  text += "wires:\n";
  for (int i = 1; i < n; ++i) text += "  - b" + std::to_string(i - 1) + ".y -> b" + std::to_string(i) + ".u\n";
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  const int largest = argc > 1 ? std::atoi(argv[1]) : 100000;
  std::printf("%10s %12s %12s\n", "blocks", "load s", "compile s");
  for (int n : {10000, 20000, 50000, 100000}) {
    if (n > largest) break;
    const std::string text = chain_graph(n);
    const auto t0 = Clock::now();
    const trellis::GraphSpec spec = trellis::load_graph_text(text, "chain.yaml", ".");
    const auto t1 = Clock::now();
    const auto graph = trellis::compile_graph(spec);
    const auto t2 = Clock::now();
    if (graph->order.size() != static_cast<std::size_t>(n)) return 1;
    std::printf("%10d %12.2f %12.2f\n", n, std::chrono::duration<double>(t1 - t0).count(),
                std::chrono::duration<double>(t2 - t1).count());
  }
  return 0;
}
