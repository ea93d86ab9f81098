// Loading graphs: subsystems, overrides from files and the command line, inferred widths and sample times, and
// the resolved graph.yaml that reproduces a run.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "runtime/compiled_graph.h"
#include "runtime/graph_writer.h"
#include "runtime/run.h"
#include "runtime/simulator.h"

namespace trellis {
namespace {

double signal(const CompiledGraph& g, const std::string& ref_text, int element = 0) {
  std::string why;
  const auto ref = parse_port_ref(ref_text, {}, why);
  return g.signals[g.resolve_output(*ref).first + element];
}

void run_ticks(CompiledGraph& g, int ticks) {
  Simulator sim(g);
  sim.initialize();
  for (int i = 0; i < ticks && sim.step(); ++i) {
  }
}

TEST(Subsystems, AreFlattenedWithPrefixedNamesAndInstanceParameters) {
  auto g = compile_graph(load_graph("tests/runtime/graphs/with_subsystem.yaml"));
  EXPECT_GE(g->find_block("first/twice"), 0);
  EXPECT_GE(g->find_block("second/twice"), 0);
  run_ticks(*g, 1);
  // c = [1, 2]; first doubles, second (k = 3) triples.
  EXPECT_DOUBLE_EQ(signal(*g, "first/twice.y", 1), 4.0);
  EXPECT_DOUBLE_EQ(signal(*g, "second/twice.y", 0), 6.0);
  EXPECT_DOUBLE_EQ(signal(*g, "second/twice.y", 1), 12.0);
  // Exported outputs are logged under the internal names.
  ASSERT_EQ(g->log_columns.size(), 4u);
  EXPECT_EQ(g->log_columns[0].name, "second/twice.y[0]");
}

TEST(Overrides, SetAndParameterFilesApplyInOrder) {
  const std::string file = (std::filesystem::temp_directory_path() / "trellis_override_test.yaml").string();
  std::ofstream(file) << "second/twice:\n  k: 5\nc.value: [2, 0]\n";
  LoadOptions options;
  options.override_files = {file};
  options.sets = {"second/twice.k=7", "clock.duration=0.5"};
  auto g = compile_graph(load_graph("tests/runtime/graphs/with_subsystem.yaml", options));
  run_ticks(*g, 1);
  EXPECT_DOUBLE_EQ(signal(*g, "second/twice.y", 0), 2.0 * 2.0 * 7.0);  // the command line wins over the file
  EXPECT_EQ(g->final_tick, 50);
}

TEST(Overrides, SetReachesSampleTimes) {
  LoadOptions options;
  options.sets = {"first/twice.sample_time=0.5"};
  auto g = compile_graph(load_graph("tests/runtime/graphs/with_subsystem.yaml", options));
  EXPECT_EQ(g->blocks[g->find_block("first/twice")].sample_time, SampleTime::periodic({1, 2}));
}

TEST(Subsystems, ExportedOutputsResolveUnderTheInstanceName) {
  auto g = compile_graph(load_graph("tests/runtime/graphs/with_subsystem.yaml"));
  run_ticks(*g, 1);
  EXPECT_DOUBLE_EQ(signal(*g, "second.y", 1), 12.0);
  std::string why;
  EXPECT_EQ(g->resolve_output(*parse_port_ref("second.y[1]", {}, why)).second, 1);
}

TEST(Overrides, NamingASubsystemInsteadOfABlockIsExplained) {
  LoadOptions options;
  options.sets = {"second.k=3"};
  try {
    load_graph("tests/runtime/graphs/with_subsystem.yaml", options);
    FAIL();
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("'second' is a subsystem; name a block inside it, e.g. 'second/<block>.k'"),
              std::string::npos)
        << e.what();
  }
}

TEST(Widths, AreInferredThroughInheritingBlocks) {
  auto g = compile_graph(load_graph_text(R"(
clock: {base_period: 0.1, duration: 1}
blocks:
  c: {type: sources.constant, params: {value: [1, 2, 3]}}
  k: {type: math.gain, params: {k: 2}}
  s: {type: math.saturation, params: {lower: [0], upper: [5]}}
  m: {type: math.gain, params: {k: [[1, 1, 1]]}}
wires:
  - c.y -> k.u
  - k.y -> s.u
  - s.y -> m.u
)",
                                         "inline.yaml", "."));
  const int s = g->find_block("s");
  EXPECT_EQ(g->blocks[s].out_width[0], 3);
  run_ticks(*g, 1);
  EXPECT_DOUBLE_EQ(signal(*g, "m.y"), 2.0 + 4.0 + 5.0);  // 6 saturates at 5
}

TEST(SampleTimes, AreInheritedFromDriversAndSourcesRunAtTheBaseRate) {
  auto g = compile_graph(load_graph_text(R"(
clock: {duration: 1}
blocks:
  fast: {type: sources.clock, sample_time: 0.01}
  slow: {type: math.zero_order_hold, sample_time: {period: 0.1, offset: 0.05}}
  follows_slow: {type: math.gain}
  step: {type: sources.step}
  constant: {type: sources.constant}
  scaled_constant: {type: math.gain}
  mixed: {type: math.sum}
wires:
  - fast.t -> slow.u
  - slow.y -> follows_slow.u
  - constant.y -> scaled_constant.u
  - fast.t -> mixed.u1
  - slow.y -> mixed.u2
)",
                                         "inline.yaml", "."));
  auto st = [&](const char* name) { return g->blocks[g->find_block(name)].sample_time; };
  EXPECT_EQ(g->base_period, (Rational{1, 100}));
  EXPECT_EQ(st("follows_slow"), SampleTime::periodic({1, 20}));  // gcd of period 0.1 and offset 0.05
  EXPECT_EQ(st("step"), SampleTime::periodic({1, 100}));
  EXPECT_EQ(st("scaled_constant"), SampleTime::constant());
  EXPECT_EQ(st("mixed"), SampleTime::periodic({1, 100}));
}

TEST(ResolvedGraph, RunsAgainWithTheSameResult) {
  LoadOptions options;
  options.sets = {"second/twice.k=4"};
  auto g = compile_graph(load_graph("tests/runtime/graphs/with_subsystem.yaml", options));
  const std::string resolved = resolved_graph_yaml(*g);
  auto again = compile_graph(load_graph_text(resolved, "graph.yaml", "."));
  run_ticks(*g, 3);
  run_ticks(*again, 3);
  EXPECT_EQ(g->signals, again->signals);
  EXPECT_EQ(again->blocks.size(), g->blocks.size());
  EXPECT_EQ(resolved_graph_yaml(*again).substr(resolved_graph_yaml(*again).find("name:")),
            resolved.substr(resolved.find("name:")));
}

}  // namespace
}  // namespace trellis

namespace trellis {
namespace {

TEST(BaseGraphs, AVariantRemovesReplacesAndAddsBlocks) {
  auto g = compile_graph(load_graph("tests/runtime/graphs/variant_of_subsystem_graph.yaml"));
  EXPECT_EQ(g->name, "variant");
  EXPECT_LT(g->find_block("second/twice"), 0);  // removed with its wires and log entries
  EXPECT_EQ(g->final_tick, 200);                 // the variant's clock.duration, the base's base period
  Simulator sim(*g);
  sim.initialize();
  sim.step();
  std::string why;
  // The replaced constant [10, 20] still feeds the first scaler (k = 2), whose output the added gain halves.
  EXPECT_DOUBLE_EQ(g->signals[g->resolve_output(*parse_port_ref("halve.y", {}, why)).first + 1], 20.0);
  std::vector<std::string> columns;
  for (const auto& c : g->log_columns) columns.push_back(c.name);
  EXPECT_EQ(columns, (std::vector<std::string>{"first/twice.y[0]", "first/twice.y[1]", "halve.y[0]", "halve.y[1]"}));
}

TEST(BaseGraphs, AVariantRedefinesMetricsAndPlotsOfTheSameName) {
  const std::string base = R"(
clock: {base_period: 0.1, duration: 1}
blocks:
  t: {type: sources.clock}
metrics:
  peak: {signal: t.t, reduce: max}
plots:
  - {file: a.png, title: base, panels: [{series: [t.t]}]}
)";
  const auto dir = std::filesystem::temp_directory_path() / "trellis_variant_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "base.yaml") << base;
  auto g = load_graph_text(R"(
base: base.yaml
metrics:
  peak: {signal: t.t, reduce: mean}
plots:
  - {file: a.png, title: variant, panels: [{series: [t.t]}]}
)",
                           "variant.yaml", dir.string());
  ASSERT_EQ(g.metrics.size(), 1u);
  EXPECT_EQ(g.metrics[0].reduce, "mean");
  ASSERT_EQ(g.plots.size(), 1u);
  EXPECT_EQ(g.plots[0].title, "variant");
}

TEST(BaseGraphs, AVariantRemovesAPlotAndAMetricOfTheBase) {
  const auto dir = std::filesystem::temp_directory_path() / "trellis_variant_remove_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "base.yaml") << R"(
clock: {base_period: 0.1, duration: 1}
blocks:
  t: {type: sources.clock}
metrics:
  peak: {signal: t.t, reduce: max}
  mean: {signal: t.t, reduce: mean}
plots:
  - {file: a.png, title: a, panels: [{series: [t.t]}]}
  - {file: b.png, title: b, panels: [{series: [t.t]}]}
)";
  auto g = load_graph_text("base: base.yaml\nremove: [{plot: a.png}, {metric: peak}]\n", "variant.yaml", dir.string());
  ASSERT_EQ(g.plots.size(), 1u);
  EXPECT_EQ(g.plots[0].file, "b.png");
  ASSERT_EQ(g.metrics.size(), 1u);
  EXPECT_EQ(g.metrics[0].name, "mean");
  EXPECT_NE(g.find_block("t"), nullptr);  // the signals stay

  try {
    load_graph_text("base: base.yaml\nremove: [{plot: c.png}, {metric: peak, plot: b.png}]\n", "variant.yaml",
                    dir.string());
    FAIL();
  } catch (const GraphError& e) {
    ASSERT_EQ(e.diagnostics().size(), 2u) << e.what();
    EXPECT_EQ(e.diagnostics()[0].where.str(), "variant.yaml:2:17");
    EXPECT_NE(std::string(e.what()).find("cannot remove plot 'c.png'"), std::string::npos) << e.what();
    EXPECT_EQ(e.diagnostics()[1].where.str(), "variant.yaml:2:25");
    EXPECT_NE(std::string(e.what()).find("names one block, {plot: FILE} or {metric: NAME}"), std::string::npos)
        << e.what();
  }
}

TEST(BaseGraphs, RemovingAnUnknownBlockIsAnError) {
  try {
    load_graph_text("base: with_subsystem.yaml\nremove: [third]\n", "inline.yaml", "tests/runtime/graphs");
    FAIL();
  } catch (const GraphError& e) {
    EXPECT_EQ(e.diagnostics().at(0).where.str(), "inline.yaml:2:10");
    EXPECT_NE(std::string(e.what()).find("cannot remove 'third'"), std::string::npos) << e.what();
  }
}

TEST(BaseGraphs, ForeverIsForDeploymentOnly) {
  LoadOptions o;
  o.sets = {"clock.duration=forever"};
  auto g = compile_graph(load_graph("tests/runtime/graphs/with_subsystem.yaml", o));
  EXPECT_TRUE(g->runs_forever);
  EXPECT_THROW(run_simulation(*g, (std::filesystem::temp_directory_path() / "trellis_forever").string()), RunError);
}

}  // namespace
}  // namespace trellis

namespace trellis {
namespace {

TEST(Blocks, KnowTheirFlattenedNames) {
  auto g = compile_graph(load_graph("tests/runtime/graphs/with_subsystem.yaml"));
  EXPECT_EQ(g->blocks[g->find_block("second/twice")].block->name(), "second/twice");
}

}  // namespace
}  // namespace trellis
