// One fault, one error: a block that cannot be built is reported where it was written, and what only follows from
// it (inputs it would have fed "not connected", widths that cannot be inferred through it) is not reported.

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "runtime/compiled_graph.h"

namespace trellis {
namespace {

// Every diagnostic of compiling the graph, as "file:line:column: error: message".
std::vector<std::string> errors_of(const std::function<GraphSpec()>& load) {
  try {
    compile_graph(load());
  } catch (const GraphError& e) {
    std::vector<std::string> all;
    for (const Diagnostic& d : e.diagnostics()) all.push_back(d.str());
    return all;
  }
  return {};
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// exp2a's tracker gain out of its range: the tracker fails, and the CBF and the blend it feeds say nothing.
TEST(ErrorCascade, AParameterOutOfRangeIsTheOnlyError) {
  const auto errors = errors_of([] {
    return load_graph("graphs/exp2a.yaml", LoadOptions{{}, {"controller/tracker/lyap.k_x=-1"}});
  });
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_EQ(errors[0].rfind("--set controller/tracker/lyap.k_x=-1: error: block 'controller/tracker/lyap'", 0), 0u)
      << errors[0];
  EXPECT_NE(errors[0].find("k_x"), std::string::npos) << errors[0];
}

// A waypoint file that cannot be read: one error, at the value that names it.
TEST(ErrorCascade, AnUnreadableWaypointFileIsTheOnlyError) {
  const auto errors = errors_of([] {
    return load_graph("graphs/exp2a.yaml", LoadOptions{{}, {"controller/tracker/reference.file=no_such_waypoints.csv"}});
  });
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_EQ(errors[0].rfind("--set controller/tracker/reference.file=no_such_waypoints.csv: error: ", 0), 0u)
      << errors[0];
  EXPECT_NE(errors[0].find("no_such_waypoints.csv"), std::string::npos) << errors[0];
}

// An unknown type at the head of a chain of blocks whose widths follow their inputs: the type is the only error
// (not k1.u "not connected", nor k2.u's width "cannot be inferred").
TEST(ErrorCascade, AnUnknownBlockTypeIsTheOnlyError) {
  const auto errors = errors_of([] {
    return load_graph_text("clock: {base_period: 0.01, duration: 1}\n"
                           "blocks:\n"
                           "  source: {type: sources.constnat, params: {value: [1, 0]}}\n"
                           "  k1: {type: math.gain, params: {k: 2}}\n"
                           "  k2: {type: math.gain, params: {k: 0.5}}\n"
                           "  robot: {type: plant.unicycle}\n"
                           "wires:\n"
                           "  - source.y -> k1.u\n"
                           "  - k1.y -> k2.u\n"
                           "  - k2.y -> robot.u\n",
                           "cascade.yaml", ".");
  });
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_EQ(errors[0].rfind("cascade.yaml:3:18: error: unknown block type 'sources.constnat'", 0), 0u) << errors[0];
}

// What does not follow from the failure is still reported: an input nothing is wired to at all.
TEST(ErrorCascade, AnIndependentUnconnectedInputIsStillReported) {
  const auto errors = errors_of([] {
    return load_graph_text("clock: {base_period: 0.01, duration: 1}\n"
                           "blocks:\n"
                           "  source: {type: sources.constnat, params: {value: [1, 0]}}\n"
                           "  k1: {type: math.gain, params: {k: 2}}\n"
                           "  robot: {type: plant.unicycle}\n"
                           "wires:\n"
                           "  - source.y -> k1.u\n",
                           "cascade.yaml", ".");
  });
  ASSERT_EQ(errors.size(), 2u) << joined(errors);
  EXPECT_NE(errors[0].find("unknown block type 'sources.constnat'"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("cascade.yaml:5:3: error: input 'robot.u'"), std::string::npos) << errors[1];
  EXPECT_NE(errors[1].find("is not connected"), std::string::npos) << errors[1];
}

}  // namespace
}  // namespace trellis
