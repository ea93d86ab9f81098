// solver.type erk (ARKODE's ERKStep): every Butcher table offered follows an analytic solution to its tolerance,
// the solver is reset where a held input jumps, its statistics are reported, a failure names its cause as
// CVODE's does, and its logs are bit-identical from run to run.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "runtime/compiled_graph.h"
#include "runtime/registry.h"
#include "runtime/run.h"
#include "runtime/simulator.h"
#include "runtime/solver_names.h"
#include "tests/runtime/solver_test_graphs.h"

namespace trellis {
namespace {

namespace fs = std::filesystem;

std::unique_ptr<CompiledGraph> compile_text(const std::string& yaml, std::vector<std::string> sets = {}) {
  LoadOptions options;
  options.sets = std::move(sets);
  return compile_graph(load_graph_text(yaml, "inline.yaml", ".", options));
}

double signal(const CompiledGraph& g, const std::string& ref_text, int element = 0) {
  std::string why;
  const auto ref = parse_port_ref(ref_text, {}, why);
  return g.signals[g.resolve_output(*ref).first + element];
}

IntegratorStats run_to_end(CompiledGraph& g) {
  Simulator sim(g);
  sim.initialize();
  while (sim.step()) {
  }
  EXPECT_STREQ(sim.integrator_name(), name_of(kSolverTypes, g.solver.type));
  return sim.integrator_stats();
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Written for CVODE Adams, as the graphs in graphs/ are: one --set switches it to erk. Major steps of 1 s, so
// that the step sizes (and the error) are the tolerances' doing, not the major steps'.
const char* kCircle = R"(
clock: {base_period: 1, duration: 100}
solver: {type: cvode, method: adams}
blocks:
  command: {type: sources.constant, params: {value: [1.0, 0.5]}}
  robot: {type: plant.unicycle, params: {initial_pose: [0, 0, 0]}}
wires:
  - command.y -> robot.u
)";

// Constant u and r drive a circle of radius R = u / r: x = R sin(r t), y = R (1 - cos(r t)), psi = r t.
double distance_from_the_circle(const CompiledGraph& g) {
  const double u = 1.0, r = 0.5, t = 100.0, radius = u / r;
  return std::hypot(signal(g, "robot.pose", 0) - radius * std::sin(r * t),
                    signal(g, "robot.pose", 1) - radius * (1.0 - std::cos(r * t)));
}

class ErkTable : public ::testing::TestWithParam<const char*> {};

TEST_P(ErkTable, FollowsTheAnalyticCircleToItsTolerance) {
  const std::string table = std::string("solver.table=") + GetParam();
  auto loose = compile_text(kCircle, {"solver.type=erk", table, "solver.rtol=1e-6", "solver.atol=1e-8"});
  auto tight = compile_text(kCircle, {"solver.type=erk", table, "solver.rtol=1e-10", "solver.atol=1e-12"});
  const IntegratorStats loose_stats = run_to_end(*loose);
  const IntegratorStats tight_stats = run_to_end(*tight);
  // 100 s on a circle of 2 m: the global error stays within a few hundred times the relative tolerance.
  EXPECT_LT(distance_from_the_circle(*loose), 1e-4);
  EXPECT_LT(distance_from_the_circle(*tight), 1e-8);
  // The tolerances, not the major steps, decide: a tighter one takes more steps and is more accurate.
  EXPECT_GT(tight_stats.steps, 2 * loose_stats.steps);
  EXPECT_LT(distance_from_the_circle(*tight), distance_from_the_circle(*loose) / 100);
}

INSTANTIATE_TEST_SUITE_P(EveryTable, ErkTable,
                         ::testing::Values("bogacki_shampine", "zonneveld", "cash_karp", "dormand_prince"),
                         [](const ::testing::TestParamInfo<const char*>& table) { return std::string(table.param); });

TEST(ErkSolver, AgreesWithATightCvodeOnASmoothlyVaryingCommand) {
  const char* graph = trellis::testing::kSmoothlyVaryingCommandGraph;
  auto cvode = compile_text(graph);
  auto erk = compile_text(graph, {"solver.type=erk", "solver.rtol=1e-6", "solver.atol=1e-8"});
  run_to_end(*cvode);
  run_to_end(*erk);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(signal(*erk, "robot.pose", i), signal(*cvode, "robot.pose", i), 1e-7) << i;
  EXPECT_GT(std::fabs(signal(*cvode, "robot.pose", 1)), 1.0);  // it really went somewhere
}

// The clock held every 0.1 s is a staircase, whose integral at t = 1 s is 0.1 * (0 + 0.1 + ... + 0.9) = 0.45.
// Every explicit Runge-Kutta method integrates a constant exactly, but only if it restarts at each jump: it
// reuses the derivative at the end of a step as the first stage of the next, and that derivative is the old
// step's. ERKStepReset discards it.
const char* kStaircase = R"(
clock: {base_period: 0.01, duration: 1}
solver: {type: erk}
blocks:
  time: {type: sources.clock}
  held: {type: math.zero_order_hold, sample_time: 0.1}
  area: {type: math.integrator}
wires:
  - time.t -> held.u
  - held.y -> area.u
)";

TEST(ErkSolver, ResetsWhereAHeldInputJumps) {
  auto g = compile_text(kStaircase);
  const IntegratorStats stats = run_to_end(*g);
  EXPECT_NEAR(signal(*g, "area.y"), 0.45, 1e-14);
  EXPECT_EQ(stats.resets, 10);  // the start and the jumps at 0.1, ..., 0.9 s
}

// Each table's derivative evaluations per step: its stages but the first, which is the derivative at the end of
// the step before, plus that one where it is not a stage (the last stage of Bogacki-Shampine and Dormand-Prince
// is; Zonneveld's and Cash-Karp's lie inside the step).
struct TableCost {
  const char* table;
  int evaluations_per_step;
};

class ErkTableCost : public ::testing::TestWithParam<TableCost> {};

TEST_P(ErkTableCost, ReportsStepsEvaluationsAndResets) {
  auto g = compile_text(kStaircase, {std::string("solver.table=") + GetParam().table});
  const fs::path dir = fs::temp_directory_path() / (std::string("trellis_erk_stats_") + GetParam().table);
  fs::remove_all(dir);
  run_simulation(*g, dir.string());
  const std::string metrics = read_file(dir / "metrics.json");
  EXPECT_NE(metrics.find("\"solver\": \"erk\""), std::string::npos) << metrics;
  auto number = [&](const std::string& key) {
    const std::size_t at = metrics.find("\"" + key + "\": ");
    EXPECT_NE(at, std::string::npos) << key;
    return std::stol(metrics.substr(at + key.size() + 4));
  };
  const long steps = number("solver_steps"), evaluations = number("solver_derivative_evaluations");
  EXPECT_EQ(number("solver_resets"), 10);
  // It stops at every major step, so at least one step per interval (100). A reset evaluates the first stage
  // once more; a constant integrand never fails the error test. Beyond that, only the estimate of the very first
  // step size (ARKODE's arkHin, a few evaluations) counts.
  EXPECT_GE(steps, 100);
  const long expected = GetParam().evaluations_per_step * steps + 10;
  EXPECT_GE(evaluations, expected);
  EXPECT_LE(evaluations, expected + 4);
}

INSTANTIATE_TEST_SUITE_P(EveryTable, ErkTableCost,
                         ::testing::Values(TableCost{"bogacki_shampine", 3}, TableCost{"zonneveld", 5},
                                           TableCost{"cash_karp", 6}, TableCost{"dormand_prince", 6}),
                         [](const ::testing::TestParamInfo<TableCost>& cost) { return std::string(cost.param.table); });

// x' = 1 before t = 0.505 s, NaN after; y = x. The NaN appears inside the solver's interval 0.5 .. 0.51 s, where
// no output check can see it first.
class NanRateBlock final : public Block {
 public:
  NanRateBlock(const Params&, Declarations& d) {
    y_ = d.output("y", 1, "the state");
    d.continuous_states(1);
    d.sample_time(SampleTime::continuous(), false);
  }
  void output(const Tick&) override { out(y_) = state(); }
  void derivatives(const Tick& tick) override {
    derivative()[0] = tick.t < 0.505 ? 1.0 : std::numeric_limits<double>::quiet_NaN();
  }

 private:
  OutputPort y_;
};

TRELLIS_REGISTER_BLOCK((BlockType{"test.nan_rate", "Test block whose state's rate is NaN from t = 0.505 s.", "", {},
                                  factory_of<NanRateBlock>()}));

std::string failure_of(const std::string& type) {
  auto g = compile_text("clock: {base_period: 0.01, duration: 1}\nsolver: {type: " + type +
                        "}\nblocks:\n  g: {type: test.nan_rate}\nlog: {signals: [g.y]}\n");
  const fs::path dir = fs::temp_directory_path() / ("trellis_erk_nan_" + type);
  fs::remove_all(dir);
  try {
    run_simulation(*g, dir.string());
  } catch (const RunError& e) {
    EXPECT_EQ(read_file(dir / "signals.csv").find("nan"), std::string::npos) << "only finite rows are logged";
    return e.what();
  }
  return "the run went through a NaN derivative";
}

TEST(ErkSolver, ANonFiniteDerivativeFailsAsUnderCvode) {
  const std::string cvode = failure_of("cvode");
  const std::string erk = failure_of("erk");
  // Both solvers shrink their steps towards 0.505 s until they give up. The error names the derivative that was
  // not finite, with the time of the first evaluation that saw it (a trial time from 0.505 s on), then the
  // solver's own account in parentheses.
  for (const std::string& error : {cvode, erk}) {
    const std::string named = "at t = 0.500000 s (tick 50): the derivative of the continuous state of 'g' = [nan] "
                              "is not finite at t = ";
    const std::size_t at = error.find(named);
    ASSERT_NE(at, std::string::npos) << error;
    const double t = std::stod(error.substr(at + named.size()));
    EXPECT_GE(t, 0.505) << error;
    EXPECT_LT(t, 1.0) << error;  // CVODE, which sets no stop time, may try a step past 0.51 s first
  }
  EXPECT_NE(cvode.find(" s (CVODE failed integrating from t = 0.500000 s to 0.510000 s: CV_TOO_MUCH_WORK"),
            std::string::npos)
      << cvode;
  EXPECT_NE(erk.find(" s (ARKODE ERKStep failed integrating from t = 0.500000 s to 0.510000 s: ARK_TOO_MUCH_WORK"),
            std::string::npos)
      << erk;
}

TEST(ErkSolver, TheSameGraphGivesIdenticalLogsAndItsGraphYamlReproducesThem) {
  const char* graph = R"(
clock: {base_period: 0.01, duration: 20}
solver: {type: erk, table: cash_karp}
blocks:
  surge: {type: sources.sine, params: {amplitude: [0.3], frequency: [0.1], bias: [0.8]}}
  turn: {type: sources.step, params: {step_time: 5, initial: [0], final: [0.4]}}
  command: {type: math.mux, params: {widths: [1, 1]}}
  robot: {type: plant.unicycle}
wires:
  - surge.y -> command.u1
  - turn.y -> command.u2
  - command.y -> robot.u
log: {signals: [robot.pose]}
)";
  const fs::path base = fs::temp_directory_path() / "trellis_erk_determinism";
  fs::remove_all(base);
  run_simulation(*compile_text(graph), (base / "a").string());
  run_simulation(*compile_text(graph), (base / "b").string());
  const std::string a = read_file(base / "a" / "signals.csv");
  EXPECT_EQ(a, read_file(base / "b" / "signals.csv"));
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 2002);  // header and 2001 rows
  const std::string resolved = read_file(base / "a" / "graph.yaml");
  EXPECT_NE(resolved.find("type: erk"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("table: cash_karp"), std::string::npos) << resolved;
  run_simulation(*compile_graph(load_graph((base / "a" / "graph.yaml").string())), (base / "c").string());
  EXPECT_EQ(a, read_file(base / "c" / "signals.csv"));
}

}  // namespace
}  // namespace trellis
