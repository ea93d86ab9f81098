// What signals.csv holds: 'log:' entries and --log selectors name ports, or patterns that the compiler expands
// over the blocks' outputs ("robot.*", "controller/*", all).

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "runtime/compiled_graph.h"

namespace trellis {
namespace {

// with_subsystem.yaml (c -> first/twice -> second/twice) with another 'log:' section and --log selectors.
std::vector<std::string> columns_of(const std::string& log, const std::vector<std::string>& selectors = {}) {
  LoadOptions options;
  options.log_selectors = selectors;
  const std::string text = "base: with_subsystem.yaml\nlog: " + log + "\n";
  auto g = compile_graph(load_graph_text(text, "logs.yaml", "tests/runtime/graphs", options));
  std::vector<std::string> names;
  for (const auto& c : g->log_columns) names.push_back(c.name);
  return names;
}

// The base logs its subsystems' exports (second.y, first.y: the columns of the blocks behind them); a pattern
// adds what is not logged yet, each element once.
TEST(LogSelection, AllLogsEveryOutputOfEveryBlock) {
  const std::vector<std::string> every = {"second/twice.y[0]", "second/twice.y[1]", "first/twice.y[0]",
                                          "first/twice.y[1]",  "c.y[0]",            "c.y[1]"};
  EXPECT_EQ(columns_of("all"), every);
  EXPECT_EQ(columns_of("{signals: all}"), every);
  EXPECT_EQ(columns_of("['*']"), every);
  EXPECT_EQ(columns_of("[c.*]"), every);
  const auto firsts = columns_of("[]", {"first/*"});  // matches first/twice.y, which first.y logged already
  EXPECT_EQ(std::count(firsts.begin(), firsts.end(), "first/twice.y[0]"), 1);
}

// Without a log of its own: the command line's selectors, a port by name and a pattern over ports.
TEST(LogSelection, TheCommandLineAddsSignals) {
  LoadOptions options;
  options.log_selectors = {"c.y[1]", "*.y"};
  auto g = compile_graph(load_graph_text("clock: {base_period: 0.1, duration: 1}\n"
                                         "blocks:\n  c: {type: sources.constant, params: {value: [1, 2]}}\n"
                                         "  k: {type: math.gain, params: {k: 2}}\nwires: [c.y -> k.u]\n",
                                         "plain.yaml", ".", options));
  std::vector<std::string> names;
  for (const auto& c : g->log_columns) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"c.y[1]", "c.y[0]", "k.y[0]", "k.y[1]"}));
}

TEST(LogSelection, APatternThatMatchesNothingIsAnError) {
  try {
    columns_of("[]", {"robot.*"});
    FAIL() << "accepted";
  } catch (const GraphError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u) << e.what();
    EXPECT_EQ(e.diagnostics()[0].str().rfind("--log robot.*: error: log pattern 'robot.*' matches no output", 0), 0u)
        << e.what();
  }
  try {
    columns_of("[nothing/*]");
    FAIL() << "accepted";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("logs.yaml:2:7: error: log pattern 'nothing/*' matches no output"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace trellis
