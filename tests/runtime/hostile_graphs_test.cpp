// Hostile graphs that are generated rather than written: deep nesting, very long chains, long lines in included
// files, and every value that `trellis run` would reject but a check could miss. Each must be an error at its
// place (or, for the large graphs, a correct result), never a crash, a hang or a silent acceptance.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <cmath>

#include "runtime/compiled_graph.h"
#include "runtime/simulator.h"

namespace trellis {
namespace {

namespace fs = std::filesystem;

// The diagnostics of loading and compiling `text`, "line:column: message" each; empty when it is accepted.
std::vector<std::string> errors_of(const std::string& text, const std::string& base_dir = ".") {
  try {
    compile_graph(load_graph_text(text, "inline.yaml", base_dir));
  } catch (const GraphError& e) {
    std::vector<std::string> out;
    for (const auto& d : e.diagnostics())
      out.push_back(std::to_string(d.where.line) + ":" + std::to_string(d.where.column) + ": " + d.message);
    return out;
  }
  return {};
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// A folder of its own under the temporary directory, removed at the end of the test.
struct TempDir {
  fs::path path = fs::temp_directory_path() / ("trellis_hostile_" + std::to_string(::getpid()));
  TempDir() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path / name) << text; }
};

// A constant driving a chain of n - 1 gains of -1 (the value stays finite, so the run's finiteness check lets it
// through, and its sign tells the number of gains passed), declared last block first so that no sweep in
// declaration order settles it in one pass.
std::string chain_graph(int n) {
  std::string text = "clock: {base_period: 0.01, duration: 0.03}\nblocks:\n";
  for (int i = n - 1; i >= 1; --i) text += "  b" + std::to_string(i) + ": {type: math.gain, params: {k: -1}}\n";
  text += "  b0: {type: sources.constant, params: {value: [1, 2]}}\nwires:\n";
  for (int i = 1; i < n; ++i) text += "  - b" + std::to_string(i - 1) + ".y -> b" + std::to_string(i) + ".u\n";
  text += "log: [b" + std::to_string(n - 1) + ".y]\n";
  return text;
}

// A 20,000-block chain compiles (no recursion deep enough to overflow the stack), in the order of the chain,
// with every width inferred, and runs to the right value. Timing is the benchmark's business (graph_size_bench).
TEST(LargeGraph, ALongChainIsOrderedAndSized) {
  constexpr int n = 20000;
  auto g = compile_graph(load_graph_text(chain_graph(n), "chain.yaml", "."));
  ASSERT_EQ(g->blocks.size(), static_cast<std::size_t>(n));
  std::vector<int> position(n);
  for (int i = 0; i < n; ++i) position[g->order[i]] = i;
  for (int i = 1; i < n; ++i) {
    const int block = g->find_block("b" + std::to_string(i));
    const int writer = g->find_block("b" + std::to_string(i - 1));
    ASSERT_LT(position[writer], position[block]) << i;
    ASSERT_EQ(g->blocks[block].in_width[0], 2) << i;
  }
  Simulator sim(*g);
  sim.initialize();
  sim.step();
  const int last = g->find_block("b" + std::to_string(n - 1));
  // n - 1 = 19999 sign flips: the end is -[1, 2], exactly, not garbage from an overflowed index.
  EXPECT_EQ(g->signals[g->blocks[last].out_offset[0]], -1.0);
  EXPECT_EQ(g->signals[g->blocks[last].out_offset[0] + 1], -2.0);
  const int b11 = g->find_block("b11");
  EXPECT_EQ(g->signals[g->blocks[b11].out_offset[0] + 1], -2.0);
}

// A long algebraic loop is found and named without recursion.
TEST(LargeGraph, ALongAlgebraicLoopIsReported) {
  constexpr int n = 20000;
  std::string text = "clock: {base_period: 0.01, duration: 0.03}\nblocks:\n";
  for (int i = 0; i < n; ++i) text += "  b" + std::to_string(i) + ": {type: math.mux, params: {widths: [1]}}\n";
  text += "wires:\n";
  for (int i = 0; i < n; ++i) text += "  - b" + std::to_string(i) + ".y -> b" + std::to_string((i + 1) % n) + ".u1\n";
  const auto errors = errors_of(text);
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(joined(errors).find("algebraic loop: b0 -> b1 -> b2 -> "), std::string::npos) << errors.front().substr(0, 200);
}

// Subsystems nest up to 64 levels; the 65th include is an error where it is written, not a dropped export and a
// misleading "input not connected".
TEST(HostileGraph, IncludesNestedTooDeeplyAreAnErrorAtTheInclude) {
  const TempDir dir;
  constexpr int levels = 66;
  for (int i = 1; i <= levels; ++i) {
    const std::string inner = i == levels ? "  c: {type: sources.constant}\noutputs:\n  y: c.y\n"
                                          : "  s: {include: level" + std::to_string(i + 1) + ".yaml}\noutputs:\n  y: s.y\n";
    dir.write("level" + std::to_string(i) + ".yaml", "blocks:\n" + inner);
  }
  const auto errors = errors_of("clock: {base_period: 0.01, duration: 1}\n"
                                "blocks:\n  s: {include: level1.yaml}\n  g: {type: math.gain}\nwires:\n  - s.y -> g.u\n",
                                dir.path.string());
  ASSERT_FALSE(errors.empty());
  bool found = false;  // at the include in level64.yaml, "  s: {include: level65.yaml}"
  for (const auto& e : errors)
    if (e.rfind("2:16: ", 0) == 0 && e.find("is nested more than 64 levels deep; flatten the includes") != std::string::npos)
      found = true;
  EXPECT_TRUE(found) << joined(errors);
  EXPECT_EQ(joined(errors).find("is not connected"), std::string::npos) << joined(errors);
}

TEST(HostileGraph, SixtyFourNestedLevelsStillWork) {
  const TempDir dir;
  constexpr int levels = 63;  // the top-level graph's include is the 64th level
  for (int i = 1; i <= levels; ++i) {
    const std::string inner = i == levels ? "  c: {type: sources.constant}\noutputs:\n  y: c.y\n"
                                          : "  s: {include: level" + std::to_string(i + 1) + ".yaml}\noutputs:\n  y: s.y\n";
    dir.write("level" + std::to_string(i) + ".yaml", "blocks:\n" + inner);
  }
  const auto errors = errors_of("clock: {base_period: 0.01, duration: 1}\n"
                                "blocks:\n  s: {include: level1.yaml}\n  g: {type: math.gain}\nwires:\n  - s.y -> g.u\n",
                                dir.path.string());
  EXPECT_TRUE(errors.empty()) << joined(errors);
}

// A file that is not a graph (a system file, a log) included by mistake: its long lines are not echoed.
TEST(HostileGraph, AnIncludedFileIsQuotedOnlyInShortExcerpts) {
  const TempDir dir;
  const std::string long_line(1000, 'x');  // YAML allows keys of up to 1024 characters
  dir.write("not_a_graph.yaml", long_line + ": 1\nblocks:\n  " + long_line + ": {type: x}\nwires: [\"" + long_line +
                                    " -> b.u\", \"a." + long_line + "[1] -> b.u\"]\n");
  const auto errors = errors_of("clock: {base_period: 0.01, duration: 1}\nblocks:\n  s: {include: not_a_graph.yaml}\n",
                                dir.path.string());
  ASSERT_FALSE(errors.empty());
  for (const auto& e : errors) {
    EXPECT_LT(e.size(), 400u) << e.substr(0, 400);
    EXPECT_EQ(e.find(std::string(200, 'x')), std::string::npos) << e.substr(0, 400);
  }
  EXPECT_NE(joined(errors).find("unknown key 'xxxxxxxxxx"), std::string::npos) << joined(errors);
  // A key twice (a line repeated in a log file, say) is quoted the same way.
  dir.write("repeated.yaml", long_line + ": 1\n" + long_line + ": 2\n");
  const auto repeated = errors_of("clock: {base_period: 0.01, duration: 1}\nblocks:\n  s: {include: repeated.yaml}\n",
                                  dir.path.string());
  ASSERT_FALSE(repeated.empty());
  EXPECT_NE(repeated[0].find("appears twice"), std::string::npos) << repeated[0].substr(0, 400);
  for (const auto& e : repeated) EXPECT_LT(e.size(), 400u) << e.substr(0, 400);
}

// `log` with only a period is valid (it used to throw YAML::InvalidNode and abort the CLI).
TEST(HostileGraph, ALogWithOnlyAPeriodIsAccepted) {
  auto g = compile_graph(load_graph_text(
      "clock: {base_period: 0.01, duration: 1}\nblocks:\n  c: {type: sources.constant}\nlog: {period: 0.02}\n",
      "inline.yaml", "."));
  EXPECT_EQ(g->log_every_ticks, 2);
}

// What `trellis run` would reject when it draws the plots or reduces the metrics, `check` rejects first, where
// it is written.
std::string plot_graph(const std::string& file, const std::string& height) {
  return "clock: {base_period: 0.01, duration: 1}\nblocks:\n  c: {type: sources.constant}\nplots:\n"
         "  - file: " + file + "\n    panels:\n      - series: [c.y]\n        height: " + height + "\n";
}

TEST(HostileGraph, PanelHeightsOutOfRangeAreErrors) {
  for (const char* height : {".nan", "1e308", "-2", "0", "tall"}) {
    const auto errors = errors_of(plot_graph("c.png", height));
    ASSERT_EQ(errors.size(), 1u) << height << "\n" << joined(errors);
    EXPECT_EQ(errors[0], "8:17: panel 'height' is a multiple of the default panel height, in [0.2, 20]") << height;
  }
  EXPECT_TRUE(errors_of(plot_graph("c.png", "1.6")).empty());
  // Panels that are each allowed can still be too tall together for one image.
  std::string text = "clock: {base_period: 0.01, duration: 1}\nblocks:\n  c: {type: sources.constant}\nplots:\n"
                     "  - file: c.png\n    panels:\n";
  for (int i = 0; i < 3; ++i) text += "      - {series: [c.y], height: 20}\n";
  const auto errors = errors_of(text);
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_NE(errors[0].find("5:5: the panels of plot 'c.png' are more than 50 default panel heights"), std::string::npos)
      << errors[0];
}

TEST(HostileGraph, PlotFilesStayInsideTheRunFolder) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"''", "plot file '' names no file"},
      {"missing/c.png", "is not a plain file name"},
      {"/tmp/c.png", "is an absolute path"},
      {"../c.png", "is not a plain file name"},
      {"signals.csv", "is a file the run writes itself"},
      {"metrics.json", "is a file the run writes itself"},
      {"graph.yaml", "is a file the run writes itself"},
      {"c.jpg", "must end in .png"}};
  for (const auto& [file, expected] : cases) {
    const auto errors = errors_of(plot_graph(file, "1"));
    ASSERT_EQ(errors.size(), 1u) << file << "\n" << joined(errors);
    EXPECT_EQ(errors[0].rfind("5:11: ", 0), 0u) << errors[0];
    EXPECT_NE(errors[0].find(expected), std::string::npos) << errors[0];
  }
}

TEST(HostileGraph, MetricTimesMustBeFiniteAndInOrder) {
  auto metric = [](const std::string& times) {
    return "clock: {base_period: 0.01, duration: 1}\nblocks:\n  c: {type: sources.constant}\nmetrics:\n"
           "  m: {signal: \"c.y[0]\", reduce: max, " + times + "}\n";
  };
  EXPECT_EQ(joined(errors_of(metric("from: .nan"))), "5:44: metric 'm': 'from' is a finite time in seconds\n");
  EXPECT_EQ(joined(errors_of(metric("until: .inf"))), "5:45: metric 'm': 'until' is a finite time in seconds\n");
  EXPECT_EQ(joined(errors_of(metric("from: soon"))), "5:44: metric 'm': 'from' is a finite time in seconds\n");
  EXPECT_EQ(joined(errors_of(metric("from: 2, until: 1"))), "5:54: metric 'm': 'until' is before 'from'\n");
  EXPECT_TRUE(errors_of(metric("from: 0.5, until: 1")).empty());
}

TEST(HostileGraph, AMetricsWhileGateIsASignalWithValuesOnePerElementAndATimeAfter) {
  auto metric = [](const std::string& gate) {
    return "clock: {base_period: 0.01, duration: 1}\nblocks:\n  c: {type: sources.constant, params: {value: [1, 2]}}\n"
           "metrics:\n  m: {signal: \"c.y[0]\", reduce: max, while: " + gate + "}\n";
  };
  EXPECT_EQ(joined(errors_of(metric("{signal: c.y, equals: [1, soon]}"))),
            "5:71: metric 'm': 'while': 'equals' is a finite number or a list of them, one per element of the signal\n");
  EXPECT_EQ(joined(errors_of(metric("{signal: c.y, equals: []}"))),
            "5:67: metric 'm': 'while': 'equals' is an empty list; give one value per element of the signal\n");
  EXPECT_EQ(joined(errors_of(metric("{signal: c.y, after: -1}"))),
            "5:66: metric 'm': 'while': 'after' is a finite time in seconds, 0 or more\n");
  EXPECT_EQ(joined(errors_of(metric("{signal: c.y, equals: [1]}"))),
            "5:67: metric 'm': 'while' compares 2 element(s) of 'c.y' with 1 value(s) in 'equals'; give one per element\n");
  EXPECT_EQ(joined(errors_of(metric("{equals: 1}"))),
            "5:45: metric 'm': 'while' is a signal 'block.port[i]' or a map {signal, equals, after}\n");
  EXPECT_NE(joined(errors_of(metric("{signal: c.y, until: 1}"))).find("until"), std::string::npos);
  EXPECT_NE(joined(errors_of(metric("c.z"))).find("'z'"), std::string::npos);
  EXPECT_TRUE(errors_of(metric("{signal: c.y, equals: [1, 2], after: 0.5}")).empty());
  EXPECT_TRUE(errors_of(metric("\"c.y[1]\"")).empty());
}

}  // namespace
}  // namespace trellis
