// The scheduler: exact multi-rate timing, zero-order hold, the continuous solver against analytic solutions,
// RK4 against CVODE, and bit-identical logs.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "runtime/compiled_graph.h"
#include "runtime/run.h"
#include "runtime/simulator.h"
#include "tests/runtime/solver_test_graphs.h"

namespace trellis {
namespace {

namespace fs = std::filesystem;

std::unique_ptr<CompiledGraph> compile_text(const std::string& yaml, const LoadOptions& options = {}) {
  return compile_graph(load_graph_text(yaml, "inline.yaml", ".", options));
}

double signal(const CompiledGraph& g, const std::string& ref_text, int element = 0) {
  std::string why;
  const auto ref = parse_port_ref(ref_text, {}, why);
  return g.signals[g.resolve_output(*ref).first + element];
}

// Runs to the final tick; the signals then hold the outputs of the final tick.
void run_to_end(CompiledGraph& g) {
  Simulator sim(g);
  sim.initialize();
  while (sim.step()) {
  }
}

const char* kCircle = R"(
clock: {base_period: 0.01, duration: 100}
solver: {type: cvode, method: adams, rtol: 1.0e-11, atol: 1.0e-13}
blocks:
  command: {type: sources.constant, params: {value: [1.0, 0.5]}}
  robot: {type: plant.unicycle, params: {initial_pose: [0, 0, 0]}}
wires:
  - command.y -> robot.u
)";

// Constant u and r drive a circle of radius R = u / r: x = R sin(r t), y = R (1 - cos(r t)), psi = r t.
void expect_on_circle(const CompiledGraph& g, double tolerance) {
  const double u = 1.0, r = 0.5, t = 100.0, radius = u / r;
  EXPECT_NEAR(signal(g, "robot.pose", 0), radius * std::sin(r * t), tolerance);
  EXPECT_NEAR(signal(g, "robot.pose", 1), radius * (1.0 - std::cos(r * t)), tolerance);
  EXPECT_NEAR(signal(g, "robot.pose", 2), std::remainder(r * t, 2 * M_PI), tolerance);
}

TEST(Solver, CvodeAdamsFollowsTheAnalyticCircleFor100Seconds) {
  auto g = compile_text(kCircle);
  run_to_end(*g);
  expect_on_circle(*g, 1e-6);
}

TEST(Solver, CvodeBdfFollowsTheAnalyticCircle) {
  LoadOptions o;
  o.sets = {"solver.method=bdf"};
  auto g = compile_text(kCircle, o);
  run_to_end(*g);
  expect_on_circle(*g, 1e-6);
}

TEST(Solver, Rk4FollowsTheAnalyticCircle) {
  LoadOptions o;
  o.sets = {"solver.type=rk4"};
  auto g = compile_text(kCircle, o);
  run_to_end(*g);
  // RK4's global error at h = 0.01 s: about h^4 times the path length, far below a micrometre.
  expect_on_circle(*g, 1e-8);
}

TEST(Solver, Rk4AndCvodeAgreeOnASmoothlyVaryingCommand) {
  const char* graph = trellis::testing::kSmoothlyVaryingCommandGraph;
  auto cvode = compile_text(graph);
  LoadOptions o;
  o.sets = {"solver.type=rk4"};
  auto rk4 = compile_text(graph, o);
  run_to_end(*cvode);
  run_to_end(*rk4);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(signal(*cvode, "robot.pose", i), signal(*rk4, "robot.pose", i), 1e-7) << i;
  EXPECT_GT(std::fabs(signal(*cvode, "robot.pose", 1)), 1.0);  // it really went somewhere
}

TEST(Solver, RestartsWhereADiscreteInputJumps) {
  // A step at 0.505 s lands on the first base tick at or after it, 0.51 s; the integral of the held step is
  // then exactly 1 - 0.51 at t = 1. Integrating across the jump without a restart would smear it.
  auto g = compile_text(R"(
clock: {base_period: 0.01, duration: 1}
solver: {type: cvode, rtol: 1.0e-10, atol: 1.0e-12}
blocks:
  step: {type: sources.step, params: {step_time: 0.505}}
  area: {type: math.integrator}
wires:
  - step.y -> area.u
)");
  Simulator sim(*g);
  sim.initialize();
  while (sim.step()) {
  }
  EXPECT_NEAR(signal(*g, "area.y"), 0.49, 1e-9);
  EXPECT_EQ(sim.integrator_stats().resets, 2);  // the start, and the step
}

TEST(Scheduler, ZeroOrderHoldKeepsDiscreteOutputsBetweenHits) {
  auto g = compile_text(R"(
clock: {base_period: 0.01, duration: 1}
blocks:
  time: {type: sources.clock}
  held: {type: math.zero_order_hold, sample_time: 0.1}
wires:
  - time.t -> held.u
)");
  Simulator sim(*g);
  sim.initialize();
  for (int k = 0; k <= 15; ++k) sim.step();  // ticks 0..15, last at t = 0.15
  EXPECT_DOUBLE_EQ(signal(*g, "time.t"), 0.15);
  EXPECT_DOUBLE_EQ(signal(*g, "held.y"), 0.1);
}

TEST(Scheduler, UnitDelayDelaysByOneSamplePeriod) {
  auto g = compile_text(R"(
clock: {base_period: 0.1, duration: 1}
blocks:
  time: {type: sources.clock}
  before: {type: math.unit_delay, params: {initial: [-1]}}
wires:
  - time.t -> before.u
)");
  Simulator sim(*g);
  sim.initialize();
  sim.step();
  EXPECT_DOUBLE_EQ(signal(*g, "before.y"), -1.0);
  sim.step();
  EXPECT_DOUBLE_EQ(signal(*g, "before.y"), 0.0);
  sim.step();
  EXPECT_DOUBLE_EQ(signal(*g, "before.y"), 0.1);
}

TEST(Scheduler, MultiRateHitsAreExactOverTenMillionTicks) {
  // Rates 1/100 s, 1/10 s offset 1/20 s, and 1/3 s share the base period 1/300 s. After 10^7 base ticks every
  // counter has exactly the number of hits the rationals predict, and the last hit times are the exact decimal
  // (or thirds) values: no accumulated drift.
  auto g = compile_text(R"(
clock: {duration: 100000/3}
blocks:
  fast: {type: test.counter, sample_time: 0.01}
  offset: {type: test.counter, sample_time: {period: 0.1, offset: 0.05}}
  thirds: {type: test.counter, sample_time: 1/3}
)");
  ASSERT_EQ(g->base_period, (Rational{1, 300}));
  ASSERT_EQ(g->final_tick, 10'000'000);
  run_to_end(*g);
  const std::int64_t n = g->final_tick;
  // A counter's output at its last hit shows the hits before it; add that hit.
  EXPECT_EQ(signal(*g, "fast.y", 0) + 1, static_cast<double>(n / 3 + 1));
  EXPECT_EQ(signal(*g, "offset.y", 0) + 1, static_cast<double>((n - 15) / 30 + 1));
  EXPECT_EQ(signal(*g, "thirds.y", 0) + 1, static_cast<double>(n / 100 + 1));
  EXPECT_EQ(signal(*g, "thirds.y", 1), 100000.0 / 3.0);
  EXPECT_EQ(signal(*g, "fast.y", 1), 33333.33);
  EXPECT_EQ(signal(*g, "offset.y", 1), 33333.25);
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Run, SameGraphGivesIdenticalLogs) {
  const char* graph = R"(
clock: {base_period: 0.01, duration: 20}
blocks:
  surge: {type: sources.sine, params: {amplitude: [0.3], frequency: [0.1], bias: [0.8]}}
  turn: {type: sources.step, params: {step_time: 5, initial: [0], final: [0.4]}}
  command: {type: math.mux, params: {widths: [1, 1]}}
  robot: {type: plant.unicycle}
wires:
  - surge.y -> command.u1
  - turn.y -> command.u2
  - command.y -> robot.u
log: {signals: [robot.pose, command.y]}
)";
  const fs::path base = fs::temp_directory_path() / "trellis_determinism";
  fs::remove_all(base);
  auto first = compile_text(graph);
  auto second = compile_text(graph);
  run_simulation(*first, (base / "a").string());
  run_simulation(*second, (base / "b").string());
  const std::string a = read_file(base / "a" / "signals.csv");
  EXPECT_EQ(a, read_file(base / "b" / "signals.csv"));
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 2002);  // header and 2001 rows
  EXPECT_EQ(a.substr(0, a.find('\n')), "time,robot.pose[0],robot.pose[1],robot.pose[2],command.y[0],command.y[1]");
  // The resolved graph.yaml of the run reproduces it.
  auto again = compile_graph(load_graph((base / "a" / "graph.yaml").string()));
  run_simulation(*again, (base / "c").string());
  EXPECT_EQ(a, read_file(base / "c" / "signals.csv"));
}

// A division by zero: the quotient is infinite at t = 1 s, and the run stops there with an error that names the
// block and output (before the solver would choke on it); the log keeps ticks 0 .. 99 and metrics.json says
// "failed".
TEST(Run, ANonFiniteOutputStopsTheRunAndIsNamed) {
  auto g = compile_text(R"(
clock: {base_period: 0.01, duration: 5}
blocks:
  one: {type: sources.constant, params: {value: [1]}}
  divisor: {type: sources.step, params: {step_time: 1, initial: [1], final: [0]}}
  surge: {type: math.product, params: {ops: "*/"}}
  turn: {type: sources.constant, params: {value: [0.5]}}
  command: {type: math.mux, params: {widths: [1, 1]}}
  robot: {type: plant.unicycle}
wires:
  - one.y -> surge.u1
  - divisor.y -> surge.u2
  - surge.y -> command.u1
  - turn.y -> command.u2
  - command.y -> robot.u
log: {signals: [robot.pose]}
)");
  const fs::path dir = fs::temp_directory_path() / "trellis_non_finite";
  fs::remove_all(dir);
  try {
    run_simulation(*g, dir.string());
    FAIL() << "the run went through an infinite signal";
  } catch (const RunError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("block 'surge' output 'y' = [inf] is not finite at t = 1 s"), std::string::npos) << what;
  }
  const std::string log = read_file(dir / "signals.csv");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1 + 100) << "the header and ticks 0 .. 99";
  const std::string metrics = read_file(dir / "metrics.json");
  EXPECT_NE(metrics.find("\"status\": \"failed\""), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("block 'surge' output 'y'"), std::string::npos) << metrics;
}

TEST(Run, ComputesDeclaredMetrics) {
  auto g = compile_text(R"(
clock: {base_period: 0.1, duration: 10}
blocks:
  time: {type: sources.clock}
  wave: {type: sources.sine, params: {amplitude: [2], frequency: [0.25]}}
  late: {type: sources.step, params: {step_time: 4, initial: [0], final: [1]}}
metrics:
  t_max: {signal: time.t, reduce: max}
  t_mean: {signal: time.t, reduce: mean}
  wave_peak: {signal: "wave.y[0]", reduce: max_abs}
  late_seconds: {signal: late.y, reduce: time_nonzero}
  late_rises: {signal: late.y, reduce: count_rising}
  t_window_min: {signal: time.t, reduce: min, from: 2.5}
)");
  const fs::path dir = fs::temp_directory_path() / "trellis_metrics";
  const RunResult r = run_simulation(*g, dir.string());
  auto value = [&](const char* name) { return std::get<double>(*r.metrics.find(name)); };
  EXPECT_DOUBLE_EQ(value("t_max"), 10.0);
  EXPECT_NEAR(value("t_mean"), 5.0, 1e-12);
  EXPECT_NEAR(value("wave_peak"), 2.0, 1e-12);
  EXPECT_NEAR(value("late_seconds"), 0.1 * 61, 1e-12);  // ticks 4.0 .. 10.0
  EXPECT_EQ(std::get<std::int64_t>(*r.metrics.find("late_rises")), 1);
  EXPECT_NEAR(value("t_window_min"), 2.5, 1e-12);  // the window includes its start
  EXPECT_EQ(std::get<std::int64_t>(*r.metrics.find("ticks")), 101);
  EXPECT_TRUE(fs::exists(dir / "metrics.json"));
}

// A `while:` gate: only the samples where the gate signal holds count, from `after` seconds after it opened, and a
// gate that closes and opens again waits `after` again. The window: open on [2, 6) and [8, 10].
TEST(Run, AMetricWithAWhileGateCountsOnlyTheSamplesWhereTheGateHolds) {
  auto g = compile_text(R"(
clock: {base_period: 0.1, duration: 10}
blocks:
  time: {type: sources.clock}
  one: {type: sources.constant, params: {value: [1]}}
  opens: {type: sources.step, params: {step_time: 2, initial: [0], final: [1]}}
  closes: {type: sources.step, params: {step_time: 6, initial: [0], final: [-1]}}
  reopens: {type: sources.step, params: {step_time: 8, initial: [0], final: [1]}}
  window: {type: math.sum, params: {signs: "+++"}}
  pair: {type: sources.step, params: {step_time: 4, initial: [0, 1], final: [2, 1]}}
wires:
  - opens.y -> window.u1
  - closes.y -> window.u2
  - reopens.y -> window.u3
metrics:
  open_s: {signal: "one.y[0]", reduce: time_nonzero, while: "window.y[0]"}
  open_first: {signal: time.t, reduce: min, while: "window.y[0]"}
  settled_s: {signal: "one.y[0]", reduce: time_nonzero, while: {signal: "window.y[0]", after: 1}}
  settled_first: {signal: time.t, reduce: min, while: {signal: "window.y[0]", after: 1}}
  settled_late_first: {signal: time.t, reduce: min, from: 7, while: {signal: "window.y[0]", after: 1}}
  pair_first: {signal: time.t, reduce: min, while: {signal: pair.y, equals: [2, 1]}}
  never: {signal: time.t, reduce: max, while: {signal: pair.y, equals: [2, 0]}}
)");
  const fs::path dir = fs::temp_directory_path() / "trellis_metric_gates";
  const RunResult r = run_simulation(*g, dir.string());
  auto value = [&](const char* name) { return std::get<double>(*r.metrics.find(name)); };
  EXPECT_NEAR(value("open_s"), 0.1 * (40 + 21), 1e-12);     // ticks 2.0 .. 5.9 and 8.0 .. 10.0
  EXPECT_NEAR(value("open_first"), 2.0, 1e-12);
  EXPECT_NEAR(value("settled_s"), 0.1 * (30 + 11), 1e-12);  // 3.0 .. 5.9 and 9.0 .. 10.0
  EXPECT_NEAR(value("settled_first"), 3.0, 1e-12);
  EXPECT_NEAR(value("settled_late_first"), 9.0, 1e-12);     // from 7 s: the gate of 8 s, settled at 9 s
  EXPECT_NEAR(value("pair_first"), 4.0, 1e-12);             // both elements equal from the step on
  EXPECT_TRUE(std::isnan(value("never"))) << "no sample: no value";
}

}  // namespace
}  // namespace trellis
