// Fuzz target: a graph's YAML text through the loader, the compiler and a few ticks of the simulator, as
// `trellis run` does it. Loading and compiling may only fail with GraphError (the CLI reports it; anything else
// aborts the CLI); a run may fail with any std::exception (the CLI reports it as a failed run).
//
// Bounds that keep one input short: at most kMaxBytes of text, kMaxBlocks blocks, a duration of at most
// kMaxDuration s and kMaxTicks ticks. Includes resolve against graphs/ (run from the repository root), so the
// seed graphs' subsystems and scenes are found. Special files (/dev, /proc, /sys) are not read: the loader's
// missing size and type checks on them are a known open point of issue 11, which a fuzzer would only rediscover.
#include <cmath>
#include <exception>
#include <string>
#include <string_view>

#include "fuzz/fuzz_entries.h"
#include "runtime/compiled_graph.h"
#include "runtime/diagnostics.h"
#include "runtime/graph_spec.h"
#include "runtime/simulator.h"

namespace trellis::fuzz {
namespace {

constexpr std::size_t kMaxBytes = 64 * 1024;
constexpr std::size_t kMaxBlocks = 256;
constexpr double kMaxDuration = 1.0;
constexpr int kMaxTicks = 40;

bool names_special_file(std::string_view text) {
  for (const char* prefix : {"/dev/", "/proc/", "/sys/"}) {
    if (text.find(prefix) != std::string_view::npos) return true;
  }
  return false;
}

// A duration written as a number above the cap (or not finite) becomes the cap; anything else is left for the
// compiler to judge.
void cap_duration(GraphSpec& spec) {
  const auto it = spec.clock.find("duration");
  if (it == spec.clock.end() || !it->second.node.IsScalar()) return;
  double duration = 0.0;
  try {
    duration = it->second.node.as<double>();
  } catch (const YAML::Exception&) {
    return;
  }
  if (!std::isfinite(duration) || duration > kMaxDuration) it->second.node = YAML::Node(kMaxDuration);
}

}  // namespace

int fuzz_graph(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxBytes) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (names_special_file(text)) return 0;

  std::unique_ptr<CompiledGraph> graph;
  try {
    GraphSpec spec = load_graph_text(text, "fuzz.yaml", "graphs");
    if (spec.blocks.size() > kMaxBlocks) return 0;
    cap_duration(spec);
    graph = compile_graph(spec);
  } catch (const GraphError&) {
    return 0;  // rejected with diagnostics, as it should be
  }

  try {
    Simulator sim(*graph);
    sim.initialize();
    for (int i = 0; i < kMaxTicks && sim.step(); ++i) {
    }
    sim.terminate();
  } catch (const std::exception&) {
    // A failed run (solver failure, a block's error): reported by the CLI, not a bug by itself.
  }
  return 0;
}

}  // namespace trellis::fuzz
