// The basic block library, each block on a small graph with a known answer.

#include <gtest/gtest.h>

#include <cmath>

#include "runtime/compiled_graph.h"
#include "runtime/simulator.h"

namespace trellis {
namespace {

std::unique_ptr<CompiledGraph> first_tick(const std::string& yaml) {
  auto g = compile_graph(load_graph_text(yaml, "inline.yaml", "."));
  Simulator sim(*g);
  sim.initialize();
  sim.step();
  return g;
}

std::vector<double> output(const CompiledGraph& g, const std::string& ref_text) {
  std::string why;
  const auto ref = parse_port_ref(ref_text, {}, why);
  const auto [offset, width] = g.resolve_output(*ref);
  return {g.signals.begin() + offset, g.signals.begin() + offset + width};
}

TEST(BasicBlocks, MatrixGainSumProductSaturation) {
  auto g = first_tick(R"(
clock: {base_period: 0.1, duration: 1}
blocks:
  a: {type: sources.constant, params: {value: [1, 2]}}
  b: {type: sources.constant, params: {value: [3, -4]}}
  rotate: {type: math.gain, params: {k: [[0, -1], [1, 0], [1, 1]]}}
  diff: {type: math.sum, params: {signs: "+-"}}
  ratio: {type: math.product, params: {ops: "*/"}}
  clip: {type: math.saturation, params: {lower: [-1, 0], upper: [1, 0.5]}}
wires:
  - a.y -> rotate.u
  - a.y -> diff.u1
  - b.y -> diff.u2
  - a.y -> ratio.u1
  - b.y -> ratio.u2
  - b.y -> clip.u
)");
  EXPECT_EQ(output(*g, "rotate.y"), (std::vector<double>{-2, 1, 3}));
  EXPECT_EQ(output(*g, "diff.y"), (std::vector<double>{-2, 6}));
  EXPECT_EQ(output(*g, "ratio.y"), (std::vector<double>{1.0 / 3.0, -0.5}));
  EXPECT_EQ(output(*g, "clip.y"), (std::vector<double>{1, 0}));
}

// An optional input of inherited width (test.optional_width, tests/runtime/support_blocks_test.cpp) is 0 wide
// when nothing drives it, and as wide as its wire otherwise.
TEST(BasicBlocks, AnUnconnectedOptionalInputOfInheritedWidthIsAbsent) {
  auto g = first_tick(R"(
clock: {base_period: 0.1, duration: 1}
blocks:
  a: {type: sources.constant, params: {value: [1, 2, 3]}}
  absent: {type: test.optional_width}
  wired: {type: test.optional_width, params: {echo: true}}
wires:
  - a.y -> wired.u
)");
  EXPECT_EQ(output(*g, "absent.y"), (std::vector<double>{0, 0}));
  EXPECT_EQ(output(*g, "wired.y"), (std::vector<double>{3, 6}));
  EXPECT_EQ(output(*g, "wired.echo"), (std::vector<double>{1, 2, 3}));
}

TEST(BasicBlocks, MuxDemuxAndWireSlices) {
  auto g = first_tick(R"(
clock: {base_period: 0.1, duration: 1}
blocks:
  a: {type: sources.constant, params: {value: [1, 2, 3]}}
  b: {type: sources.constant, params: {value: [4]}}
  joined: {type: math.mux, params: {widths: [3, 1]}}
  split: {type: math.demux, params: {widths: [1, 3]}}
  middle: {type: math.gain, params: {k: 10}}
wires:
  - a.y -> joined.u1
  - b.y -> joined.u2
  - joined.y -> split.u
  - "joined.y[1:3] -> middle.u"
)");
  EXPECT_EQ(output(*g, "joined.y"), (std::vector<double>{1, 2, 3, 4}));
  EXPECT_EQ(output(*g, "split.y1"), (std::vector<double>{1}));
  EXPECT_EQ(output(*g, "split.y2"), (std::vector<double>{2, 3, 4}));
  EXPECT_EQ(output(*g, "middle.y"), (std::vector<double>{20, 30}));
}

TEST(BasicBlocks, SineStepAndClock) {
  auto g = compile_graph(load_graph_text(R"(
clock: {base_period: 0.25, duration: 1}
blocks:
  wave: {type: sources.sine, params: {amplitude: [2, 1], frequency: [1], phase: [0], bias: [0, 5]}}
  step: {type: sources.step, params: {step_time: 0.5, initial: [1], final: [2]}}
  time: {type: sources.clock}
)",
                                         "inline.yaml", "."));
  Simulator sim(*g);
  sim.initialize();
  sim.step();  // t = 0
  sim.step();  // t = 0.25: a quarter period
  EXPECT_NEAR(output(*g, "wave.y")[0], 2.0, 1e-12);
  EXPECT_NEAR(output(*g, "wave.y")[1], 6.0, 1e-12);
  EXPECT_EQ(output(*g, "step.y")[0], 1.0);
  sim.step();  // t = 0.5
  EXPECT_EQ(output(*g, "step.y")[0], 2.0);
  EXPECT_EQ(output(*g, "time.t")[0], 0.5);
}

TEST(BasicBlocks, UnicycleDisturbanceEntersThroughTheCommandChannels) {
  // Eq. (9): with u = [1, 0] and d = [-1, 0] the robot does not move; d = [0, 0.5] alone only turns it.
  auto g = compile_graph(load_graph_text(R"(
clock: {base_period: 0.1, duration: 2}
blocks:
  command: {type: sources.constant, params: {value: [1, 0]}}
  push: {type: sources.constant, params: {value: [-1, 0.5]}}
  robot: {type: plant.unicycle, params: {initial_pose: [1, 2, 0.3]}}
wires:
  - command.y -> robot.u
  - push.y -> robot.d
)",
                                         "inline.yaml", "."));
  Simulator sim(*g);
  sim.initialize();
  while (sim.step()) {
  }
  const auto pose = output(*g, "robot.pose");
  EXPECT_NEAR(pose[0], 1.0, 1e-9);
  EXPECT_NEAR(pose[1], 2.0, 1e-9);
  EXPECT_NEAR(pose[2], 0.3 + 0.5 * 2.0, 1e-9);
}

}  // namespace
}  // namespace trellis
