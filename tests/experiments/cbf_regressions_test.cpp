// Regression graphs of the failures of the paper's CBF that issue 14 found (docs/paper.md D24, D25, D26), each run
// with the repaired law (the default), with one repair switched off, and with the law before the repair, which
// must reproduce the failure: so each test also fails if its graph no longer shows what it guards against.

#include <gtest/gtest.h>

#include <string>
#include <variant>
#include <vector>

#include "runtime/compiled_graph.h"
#include "runtime/graph_spec.h"
#include "runtime/run.h"

namespace trellis {
namespace {

// The run's metrics (metrics.json without writing it) for the graph file with --set style overrides.
MetricsReport run(const std::string& file, const std::vector<std::string>& sets) {
  LoadOptions options;
  options.sets = sets;
  auto graph = compile_graph(load_graph(file, options));  // tests run from the repository root
  return run_for_metrics(*graph).metrics;
}

double metric(const MetricsReport& m, const std::string& name) {
  const MetricsReport::Value* v = m.find(name);
  if (v == nullptr) throw std::runtime_error("no metric '" + name + "'");
  if (const double* d = std::get_if<double>(v)) return *d;
  if (const std::int64_t* i = std::get_if<std::int64_t>(v)) return static_cast<double>(*i);
  throw std::runtime_error("metric '" + name + "' is not a number");
}

const std::vector<std::string> kPrintedLaw = {"controller/cbf.stall_repair=false",
                                              "controller/cbf.yaw_precedence=false"};

// D25: Exp 2A with the scripted operator's Obs2 manoeuvre 0.2 s late leaves the robot on Obs2's safe circle with
// the cone 68 degrees to its left. The law of D7-D9 stands there (the turning term into the cone against the
// tracker's yaw, u = 0 on the circle) for about a minute and again at Obs3 until the end. The stall repair alone
// (yaw precedence off) gets it past both and home, with no cancellation left to hide.
TEST(CbfRegressions, Exp2aLateManoeuvreDoesNotStallOnTheSafeCircle) {
  const std::string graph = "tests/experiments/graphs/exp2a_late.yaml";
  for (const auto& sets : {std::vector<std::string>{}, std::vector<std::string>{"controller/cbf.yaw_precedence=false"}}) {
    const std::string what = sets.empty() ? "repaired" : "stall repair only";
    const MetricsReport m = run(graph, sets);
    EXPECT_GT(metric(m, "finished_s"), 100.0) << what << ": stalled (the reference ends at 167 s of 300)";
    EXPECT_LT(metric(m, "cbf_active_s"), 20.0) << what;
    EXPECT_EQ(metric(m, "cbf_cancelling_s"), 0.0) << what;
    EXPECT_GE(metric(m, "min_obstacle_clearance"), 0.0) << what;
    EXPECT_EQ(metric(m, "row_crossings"), 0.0) << what;
  }
  const MetricsReport printed = run(graph, kPrintedLaw);
  EXPECT_EQ(metric(printed, "finished_s"), 0.0) << "the graph no longer reproduces the stall";
  EXPECT_GT(metric(printed, "cbf_active_s"), 100.0);
  EXPECT_GT(metric(printed, "cbf_cancelling_s"), 60.0) << "D24's detector misses the stall";
}

// D24: a figure-eight reference with a cone on its right-turning lobe and the block defaults. Without yaw
// precedence the CBF's left turn and the tracker's right turn cancel and the robot creeps in front of the cone
// for the rest of the run ('cancelling' sees it); with it the robot passes on the left and finishes the figure.
TEST(CbfRegressions, FigureEightConeDoesNotCreep) {
  const std::string graph = "graphs/examples/figure_eight_cone.yaml";
  const MetricsReport m = run(graph, {});
  EXPECT_GT(metric(m, "finished_s"), 30.0) << "creeping (120 s run)";
  EXPECT_LT(metric(m, "cbf_active_s"), 45.0);  // the printed turn: 96 s
  EXPECT_EQ(metric(m, "cbf_cancelling_s"), 0.0);
  EXPECT_GE(metric(m, "min_obstacle_clearance"), 0.0);
  for (const auto& sets : {kPrintedLaw, std::vector<std::string>{"controller/cbf.yaw_precedence=false"}}) {
    const MetricsReport creeping = run(graph, sets);
    EXPECT_EQ(metric(creeping, "finished_s"), 0.0) << "the graph no longer reproduces the creep";
    EXPECT_GT(metric(creeping, "cbf_active_s"), 80.0);
    EXPECT_GT(metric(creeping, "cbf_cancelling_s"), 60.0) << "D24's detector misses the creep";
  }
}

// D26: run 47 of graphs/campaigns/robust_exp2a.yaml (its draws below; 2026-12-16 on main). The first moving
// obstacle overtakes the robot while it is nearly broadside to it (L_gB_0 near its floor), and the unbounded surge
// of (32) spikes to 88 m/s for single ticks; the base executes 1 m/s of it and the robot enters the obstacle's safe
// circle by 0.034 m. Bounded by the base's surge, the command stays at its tracker's size and the robot stays out.
TEST(CbfRegressions, Exp2aMovingObstacleSurgeSpikeIsBounded) {
  const std::vector<std::string> run47 = {
      "obstacles.scene=\"\"",
      "obstacles.static=[{x: 26.895913960834207, y: 1.6535963788232142, r_safe: 0.6}, "
      "{x: -1.36701589012867, y: 3.6015864244420497, r_safe: 0.6}, "
      "{x: 10.102680885478746, y: 7.803555440747093, r_safe: 0.6}]",
      "obstacles.static_names=Obs1, Obs2, Obs3",
      "seed=1429185674540936",
      "operator.reaction_delay=0.65",
      "controller/tracker/lyap.k_x=0.42029375342238984",
      "controller/tracker/lyap.k_psi=1.502667780036088",
      "obstacles.paths[0].x=4.955127473181778",
      "obstacles.paths[0].y=0.16581801875157964",
      "obstacles.paths[1].y=0.16581801875157964",
      "obstacles.paths[2].x=-9.9149173971946",
      "obstacles.paths[2].y=2.7031791871432587",
      "obstacles.paths[3].y=2.7031791871432587"};
  const MetricsReport m = run("graphs/exp2a.yaml", run47);
  EXPECT_GE(metric(m, "moving1_clearance"), 0.0);
  EXPECT_LT(metric(m, "max_abs_u"), 1.5);  // the tracker's own peak (1.2 m/s), no spike
  EXPECT_GT(metric(m, "finished_s"), 0.0);
  std::vector<std::string> unbounded = run47;
  unbounded.push_back("controller/cbf.surge_limit=1e9");
  const MetricsReport spike = run("graphs/exp2a.yaml", unbounded);
  EXPECT_GT(metric(spike, "max_abs_u"), 10.0) << "the graph no longer reproduces the spike";
  EXPECT_LT(metric(spike, "moving1_clearance"), 0.0) << "the graph no longer reproduces the entry";
}

}  // namespace
}  // namespace trellis
