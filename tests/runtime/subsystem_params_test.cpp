// Subsystem parameters: a value that several blocks share is written once, set by the including graph, a -p file
// or --set, and every block that refers to it gets the same value; the listing of a graph's tunables sees them.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "runtime/compiled_graph.h"

namespace trellis {
namespace {

// Two gains that must stay equal, as the joystick map's and the blend's k_jx do.
const char* kShared = R"(
clock: {base_period: 0.01, duration: 1}
params:
  k: {default: 2, unit: "", doc: both gains, range: [0, 10]}
  period: {default: 0.02, unit: s, kind: sample_time, doc: the gains' rate}
blocks:
  c: {type: sources.constant, params: {value: [1]}}
  left: {type: math.gain, params: {k: $k}, sample_time: $period}
  right: {type: math.gain, params: {k: $k}}
  scaled:
    include: graphs/gain_with_param.yaml
    params: {k: $k}
wires:
  - c.y -> left.u, right.u, scaled.u
)";

GraphSpec load(const std::vector<std::string>& sets, const std::vector<std::string>& files = {}) {
  LoadOptions options;
  options.sets = sets;
  options.override_files = files;
  return load_graph_text(kShared, "shared.yaml", "tests/runtime", options);
}

std::string value_of(const GraphSpec& g, const std::string& block, const std::string& param) {
  for (const auto& [name, v] : g.find_block(block)->params) {
    if (name == param) return v.node.Scalar();
  }
  return "(unset)";
}

const SubsystemParamSpec& parameter(const GraphSpec& g, const std::string& path) {
  for (const auto& p : g.parameters) {
    if (p.path == path) return p;
  }
  throw std::runtime_error("no parameter " + path);
}

TEST(SubsystemParams, EveryReferenceTakesTheDefault) {
  const GraphSpec g = load({});
  EXPECT_EQ(value_of(g, "left", "k"), "2");
  EXPECT_EQ(value_of(g, "right", "k"), "2");
  EXPECT_EQ(value_of(g, "scaled/twice", "k"), "2");
  EXPECT_EQ(g.find_block("left")->sample_time->node.Scalar(), "0.02");
  EXPECT_EQ(g.find_block("left")->bound.at("k"), "k");
  EXPECT_EQ(g.find_block("scaled/twice")->bound.at("k"), "k");  // through scaled.k
  EXPECT_EQ(parameter(g, "scaled.k").from, "k");
  EXPECT_EQ(parameter(g, "k").feeds.size(), 3u);
  auto compiled = compile_graph(g);
  EXPECT_EQ(compiled->blocks[compiled->find_block("left")].sample_time, SampleTime::periodic({1, 50}));
}

TEST(SubsystemParams, OneSetChangesEveryBlockAndSaysWhereItWasSet) {
  const GraphSpec g = load({"k=4"});
  EXPECT_EQ(value_of(g, "left", "k"), "4");
  EXPECT_EQ(value_of(g, "right", "k"), "4");
  EXPECT_EQ(value_of(g, "scaled/twice", "k"), "4");
  EXPECT_EQ(parameter(g, "k").value->loc.file, "--set k=4");
}

TEST(SubsystemParams, SettingABlockParameterAParameterFeedsSetsTheParameter) {
  // Setting one of the coupled block parameters cannot make them differ: it sets the parameter they share.
  const GraphSpec g = load({"scaled/twice.k=5"});
  EXPECT_EQ(value_of(g, "left", "k"), "5");
  EXPECT_EQ(value_of(g, "scaled/twice", "k"), "5");
}

TEST(SubsystemParams, ParameterFilesSetThemByInstancePath) {
  const std::string file = (std::filesystem::temp_directory_path() / "trellis_subsystem_params.yaml").string();
  std::ofstream(file) << "k: 3\n";
  const GraphSpec g = load({}, {file});
  EXPECT_EQ(value_of(g, "scaled/twice", "k"), "3");
  EXPECT_EQ(parameter(g, "k").value->loc.line, 1);
}

TEST(SubsystemParams, AnInstanceParameterBoundToAnOuterOneSetsTheOuterOne) {
  // scaled.k takes the graph's k (`params: {k: $k}`), so setting it sets k, and left and right follow.
  const GraphSpec g = load({"scaled.k=7"});
  EXPECT_EQ(value_of(g, "left", "k"), "7");
  EXPECT_EQ(value_of(g, "scaled/twice", "k"), "7");
}

TEST(SubsystemParams, AnInstanceParameterIsSetByItsPath) {
  const GraphSpec g = load_graph_text("clock: {duration: 1}\nblocks:\n  c: {type: sources.constant}\n"
                                      "  scaled: {include: graphs/gain_with_param.yaml}\nwires: [c.y -> scaled.u]\n",
                                      "one.yaml", "tests/runtime", {{}, {"scaled.k=7"}});
  EXPECT_EQ(value_of(g, "scaled/twice", "k"), "7");
  EXPECT_EQ(parameter(g, "scaled.k").default_value->node.Scalar(), "2");
}

TEST(SubsystemParams, AValueOutsideTheDeclaredRangeIsReportedWhereItWasSet) {
  try {
    load({"k=11"});
    FAIL();
  } catch (const GraphError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    EXPECT_EQ(e.diagnostics()[0].where.file, "--set k=11");
    EXPECT_NE(e.diagnostics()[0].message.find("parameter 'k' = 11 is out of its range [0, 10] (it feeds left.k, right.k, "
                                              "scaled/twice.k)"),
              std::string::npos)
        << e.diagnostics()[0].message;
  }
}

TEST(SubsystemParams, ABadValueIsReportedWhereItWasSetNamingTheBlockParameter) {
  try {
    compile_graph(load({"period=sometimes"}));
    FAIL();
  } catch (const GraphError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    EXPECT_EQ(e.diagnostics()[0].where.file, "--set period=sometimes");
    EXPECT_NE(e.diagnostics()[0].message.find("bad sample_time 'sometimes'"), std::string::npos);
  }
}

TEST(SubsystemParams, ShippedControllerSharesItsGainsAndRate) {
  LoadOptions options;
  options.sets = {"controller.k_jx=1.2", "controller.sample_time=0.02", "controller.c=0.75"};
  const GraphSpec g = load_graph("graphs/exp2a.yaml", options);
  EXPECT_EQ(value_of(g, "controller/map", "k_jx"), "1.2");
  EXPECT_EQ(value_of(g, "controller/blend", "k_jx"), "1.2");
  EXPECT_EQ(value_of(g, "controller/tracker/lambda", "c"), "0.75");
  EXPECT_EQ(value_of(g, "controller/tracker/lyap", "guarantee_c"), "0.75");
  for (const char* sampler : {"controller/tracker/pose_in", "controller/obstacles_in", "controller/stick_in"})
    EXPECT_EQ(g.find_block(sampler)->sample_time->node.Scalar(), "0.02") << sampler;
}

TEST(SubsystemParams, ShippedExperimentSetsCOnce) {
  const GraphSpec g = load_graph("graphs/exp2a.yaml");
  EXPECT_EQ(value_of(g, "controller/tracker/lambda", "c"), "0.7");
  EXPECT_EQ(value_of(g, "controller/tracker/lyap", "guarantee_c"), "0.7");
  EXPECT_EQ(parameter(g, "controller.c").value->loc.file, "graphs/exp2a.yaml");
}

TEST(Suggestions, AnOverrideOfABlockInsideASubsystemNamesItsFullPath) {
  LoadOptions options;
  options.sets = {"lyap.k_x=0.8"};
  try {
    load_graph("graphs/exp2a.yaml", options);
    FAIL();
  } catch (const GraphError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    EXPECT_NE(e.diagnostics()[0].message.find("the graph has no block 'lyap' (did you mean 'controller/tracker/lyap'?)"),
              std::string::npos)
        << e.diagnostics()[0].message;
  }
}

TEST(Suggestions, AnUnknownSubsystemParameterSuggestsTheNearest) {
  LoadOptions options;
  options.sets = {"controller.kjx=1.2"};
  try {
    load_graph("graphs/exp2a.yaml", options);
    FAIL();
  } catch (const GraphError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    EXPECT_NE(e.diagnostics()[0].message.find("'controller' is a subsystem; name a block inside it"), std::string::npos);
    EXPECT_NE(e.diagnostics()[0].message.find("(did you mean 'k_jx'?)"), std::string::npos) << e.diagnostics()[0].message;
  }
}

TEST(Suggestions, NearestNamesPreferTheLastPathComponents) {
  const std::vector<std::string> blocks = {"robot", "controller/tracker/lyap", "controller/blend", "tracker_b/lyap"};
  EXPECT_EQ(nearest_names("lyap", blocks), (std::vector<std::string>{"controller/tracker/lyap", "tracker_b/lyap"}));
  EXPECT_EQ(nearest_names("tracker/lyap", blocks), (std::vector<std::string>{"controller/tracker/lyap"}));
  EXPECT_EQ(nearest_names("robt", blocks), (std::vector<std::string>{"robot"}));
  EXPECT_EQ(nearest_names("controller/blnd", blocks), (std::vector<std::string>{"controller/blend"}));
  EXPECT_TRUE(nearest_names("stick", blocks).empty());
  EXPECT_EQ(did_you_mean({"a", "b"}), " (did you mean 'a' or 'b'?)");
  EXPECT_EQ(did_you_mean({}), "");
}

}  // namespace
}  // namespace trellis
