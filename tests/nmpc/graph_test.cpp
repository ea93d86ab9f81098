// The NMPC subsystems (graphs/subsystems/nmpc_tracker.yaml, nmpc_shared_controller.yaml) in closed loop with the
// unicycle plant, through the loader, compiler, scheduler and run_simulation exactly as `trellis run` does:
// straight-line tracking converges at 100 Hz and at the paper's 10 Hz, the one-line swap of the shared controller,
// and (when the experiment graphs exist) exp3 and exp4 run to completion without solver failures.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "runtime/compiled_graph.h"
#include "runtime/run.h"
#include "runtime/simulator.h"

namespace trellis {
namespace {

namespace fs = std::filesystem;

double metric(const MetricsReport& m, const std::string& name) {
  const MetricsReport::Value* v = m.find(name);
  if (v == nullptr) {
    ADD_FAILURE() << "no metric " << name;
    return std::nan("");
  }
  if (const double* d = std::get_if<double>(v)) return *d;
  if (const std::int64_t* i = std::get_if<std::int64_t>(v)) return static_cast<double>(*i);
  ADD_FAILURE() << name << " is not a number";
  return std::nan("");
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs a graph given as text (relative paths from `base_dir`) into a fresh directory; returns its metrics.
MetricsReport run_text(const std::string& yaml, const std::string& name, const std::string& base_dir,
                       std::vector<std::string> sets = {}) {
  LoadOptions o;
  o.sets = std::move(sets);
  auto graph = compile_graph(load_graph_text(yaml, name, base_dir, o));
  const fs::path dir = fs::temp_directory_path() / ("trellis_nmpc_" + name);
  fs::remove_all(dir);
  return run_simulation(*graph, dir.string()).metrics;
}

MetricsReport run_file(const std::string& path, std::vector<std::string> sets = {}) {
  LoadOptions o;
  o.sets = std::move(sets);
  auto graph = compile_graph(load_graph(path, o));
  const fs::path dir = fs::temp_directory_path() / ("trellis_nmpc_" + fs::path(path).stem().string());
  fs::remove_all(dir);
  return run_simulation(*graph, dir.string()).metrics;
}

// A 40 m line, the robot 1 m to the right of its start and turned away by 0.3 rad.
const char* kLineGraph = R"(
name: nmpc_line
clock: {base_period: 0.01, duration: 30}
solver: {type: cvode, method: adams}
blocks:
  robot:
    type: plant.unicycle
    params: {initial_pose: [0, -1, 0.3]}
  tracker:                     # its obstacles input is left unconnected: none
    include: graphs/subsystems/nmpc_tracker.yaml
    params:
      reference.waypoints: [[0, 0], [40, 0]]
      nmpc.enforce_time_budget: false
wires:
  - robot.pose -> tracker.pose
  - tracker.u_lambda -> robot.u
metrics:
  e_xy_last: {signal: "tracker.e_xy[0]", reduce: last}
  e_xy_max_after_15s: {signal: "tracker.e_xy[0]", reduce: max, from: 15}
  max_abs_u: {signal: "tracker.u_lambda[0]", reduce: max_abs}
  max_abs_r: {signal: "tracker.u_lambda[1]", reduce: max_abs}
  lambda_max: {signal: "tracker.lambda[0]", reduce: max}
  status_max: {signal: "tracker.nmpc_status[0]", reduce: max}
)";

TEST(NmpcGraphs, StraightLineTrackingConvergesAt100Hz) {
  const MetricsReport m = run_text(kLineGraph, "line100", ".");
  EXPECT_LT(metric(m, "e_xy_max_after_15s"), 0.05);
  EXPECT_LT(metric(m, "e_xy_last"), 0.01);
  EXPECT_LE(metric(m, "max_abs_u"), 1.0 + 1e-12);
  EXPECT_LE(metric(m, "max_abs_r"), 0.5 + 1e-12);
  EXPECT_EQ(metric(m, "lambda_max"), 1.0);  // no lambda-scaling in the NMPC tracker
  EXPECT_EQ(metric(m, "status_max"), 0.0);  // every call converged
  EXPECT_EQ(metric(m, "solver_failures"), 0.0);
  EXPECT_EQ(metric(m, "nmpc_calls"), 3001.0);  // once per 10 ms tick
  EXPECT_GT(metric(m, "solve_time_us_median"), 0.0);
  RecordProperty("e_xy_max_after_15s", std::to_string(metric(m, "e_xy_max_after_15s")));
}

TEST(NmpcGraphs, StraightLineTrackingConvergesAtThePapers10Hz) {
  const MetricsReport m = run_text(kLineGraph, "line10", ".", {"tracker/nmpc.sample_time=0.1"});
  EXPECT_LT(metric(m, "e_xy_max_after_15s"), 0.05);
  EXPECT_LT(metric(m, "e_xy_last"), 0.01);
  EXPECT_EQ(metric(m, "solver_failures"), 0.0);
  EXPECT_EQ(metric(m, "nmpc_calls"), 301.0);  // once per 0.1 s, the output held in between
}

TEST(NmpcGraphs, LogsAreIdenticalRunToRunWithoutAnEnforcedBudget) {
  LoadOptions o;
  auto a = compile_graph(load_graph_text(kLineGraph, "same", ".", o));
  auto b = compile_graph(load_graph_text(kLineGraph, "same", ".", o));
  const fs::path da = fs::temp_directory_path() / "trellis_nmpc_same_a";
  const fs::path db = fs::temp_directory_path() / "trellis_nmpc_same_b";
  fs::remove_all(da);
  fs::remove_all(db);
  run_simulation(*a, da.string());
  run_simulation(*b, db.string());
  const std::string la = read((da / "signals.csv").string());
  EXPECT_FALSE(la.empty());
  EXPECT_EQ(la, read((db / "signals.csv").string()));
}

// The example of the shared controller (a cone dead ahead, an operator stop) with the NMPC shared controller in
// place of shared_controller.yaml: the one include line changed, nothing else. The NMPC stops at the cone's safe
// circle (the deadlock of the printed formulation, docs/nmpc.md section 2; the example's operator does not steer),
// so the robot must never enter it.
TEST(NmpcGraphs, TheSharedControllerIsSwappedByOneIncludeLine) {
  std::string yaml = read("graphs/examples/shared_control_line.yaml");
  const std::string from = "../subsystems/shared_controller.yaml", to = "../subsystems/nmpc_shared_controller.yaml";
  const auto at = yaml.find(from);
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, from.size(), to);
  // Test instrumentation only: two more metrics, on outputs that only the NMPC controller has.
  const auto metrics = yaml.find("metrics:\n");
  ASSERT_NE(metrics, std::string::npos);
  yaml.insert(metrics + 9,
              "  max_abs_u_nmpc: {signal: \"controller.u_nmpc[0]\", reduce: max_abs}\n"
              "  max_abs_r_nmpc: {signal: \"controller.u_nmpc[1]\", reduce: max_abs}\n"
              "  nmpc_fallback_max: {signal: \"controller.nmpc_fallback[0]\", reduce: max}\n");
  const MetricsReport m =
      run_text(yaml, "swap", "graphs/examples", {"controller/tracker/nmpc.enforce_time_budget=false"});
  EXPECT_EQ(std::get<std::string>(*m.find("status")), "completed");
  EXPECT_EQ(metric(m, "solver_failures"), 0.0);
  EXPECT_GT(metric(m, "min_obstacle_clearance"), -0.02);  // clearance to the 0.6 m safe circle
  EXPECT_LE(metric(m, "max_abs_u_nmpc"), 1.0 + 1e-12);  // the NMPC's bounds (the blend adds the operator's part)
  EXPECT_LE(metric(m, "max_abs_r_nmpc"), 0.5 + 1e-12);
  EXPECT_EQ(metric(m, "nmpc_fallback_max"), 0.0);
  EXPECT_EQ(metric(m, "cbf_active_s"), 0.0);                // the CBF is off: the NMPC does the avoidance
  EXPECT_GT(metric(m, "nmpc_calls_with_obstacle_rows"), 0.0);
}

// Moving obstacles reach the NMPC through nmpc_shared_controller.yaml with their velocities ([x, y, vx, vy, r_safe]
// per slot of world.obstacles, sampled by obstacles_in) and are predicted over the horizon with constant velocity
// (control.nmpc, p_o + k T_s v_o): the campaigns run it on exp7's and exp2a's scenes with obstacles at 0.2-0.5 m/s.
// The example of the swap above with its cone replaced by an obstacle coming head-on at 0.5 m/s, 0.3 m beside the
// line (its safe circle covers the line). Measured with the velocities zeroed in control.nmpc (no prediction):
// the robot enters the safe circle by 4.1 cm and swings 3.7 m off the line; with the prediction -0.3 cm (the
// constraint holds at the 0.1 s knots only) and 1.76 m.
// The base runs at the Husky's 10 Hz (the example's default, docs/paper.md D23), and the NMPC models it
// (base_hold, max_du, max_dr; docs/nmpc.md, 2): without that model the NMPC, which executes each command at once
// in its prediction, entered the circle by 4.9 cm with one solver failure.
TEST(NmpcGraphs, TheSharedControllerPredictsMovingObstacles) {
  std::string yaml = read("graphs/examples/shared_control_line.yaml");
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = yaml.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    yaml.replace(at, from.size(), to);
  };
  replace("../subsystems/shared_controller.yaml", "../subsystems/nmpc_shared_controller.yaml");
  replace("type: sources.constant\n    params: {value: [22, 0, 0, 0, 0.6]}",
          "type: world.obstacles\n    params: {moving: [[30, 0.3, -0.5, 0, 0.6, 0]]}");
  replace("  - obstacles.y -> controller.obstacles", "  - obstacles.obstacles -> controller.obstacles");
  const MetricsReport m = run_text(yaml, "moving", "graphs/examples",
                                   {"controller/tracker/nmpc.enforce_time_budget=false", "clock.duration=50",
                                    "controller/tracker/nmpc.base_hold=true", "controller/tracker/nmpc.max_du=3",
                                    "controller/tracker/nmpc.max_dr=6"});
  EXPECT_EQ(std::get<std::string>(*m.find("status")), "completed");
  EXPECT_EQ(metric(m, "solver_failures"), 0.0);
  EXPECT_GT(metric(m, "nmpc_calls_with_obstacle_rows"), 0.0);
  EXPECT_GT(metric(m, "min_obstacle_clearance"), -0.02);  // to the moving obstacle's 0.6 m safe circle
  EXPECT_LT(metric(m, "e_xy_max_after_20s"), 2.5);         // went round it, not away from where it will be
  RecordProperty("min_obstacle_clearance_m", std::to_string(metric(m, "min_obstacle_clearance")));
  RecordProperty("calls_at_iteration_cap", std::to_string(metric(m, "nmpc_max_iterations")));
}

// Exp 3 (graphs/exp3.yaml, built on exp1.yaml): the first 60 s, the 10 m approach and the first headland turn,
// the part where the SQP works hardest (far off; before the exact Hessian 718 of exp3's 18001 calls stopped at the
// iteration cap, all in these 60 s; docs/nmpc.md section 8). Issue 14's goal: at most 0.1 % of the calls.
TEST(NmpcGraphs, Exp3RunsWithoutSolverFailuresAndWithinTheBounds) {
  const MetricsReport m = run_file("graphs/exp3.yaml", {"clock.duration=60"});
  EXPECT_EQ(std::get<std::string>(*m.find("status")), "completed");
  for (const char* prefix : {"", "paper_rate_"}) {  // the NMPC at 100 Hz and at 10 Hz
    EXPECT_EQ(metric(m, std::string(prefix) + "solver_failures"), 0.0) << prefix;
    EXPECT_EQ(metric(m, std::string(prefix) + "nmpc_fallbacks_stop"), 0.0) << prefix;
  }
  EXPECT_EQ(metric(m, "nmpc_calls"), 6001.0);
  EXPECT_EQ(metric(m, "paper_rate_nmpc_calls"), 601.0);
  EXPECT_LE(metric(m, "max_abs_u"), 1.0 + 1e-9);
  EXPECT_LE(metric(m, "max_abs_r"), 0.5 + 1e-9);
  EXPECT_EQ(metric(m, "limits_exceeded_s"), 0.0);
  EXPECT_EQ(metric(m, "nmpc_fallback_s"), 0.0);
  EXPECT_LT(metric(m, "e_xy_max_after_40s"), 0.2);         // the turn needs 0.52 rad/s > r_max
  EXPECT_LT(metric(m, "e_xy_max_after_40s_nmpc10"), 0.2);
  EXPECT_EQ(metric(m, "lambda_max"), 1.0);
  EXPECT_LE(metric(m, "nmpc_max_iterations"), 0.001 * metric(m, "nmpc_calls"));
  EXPECT_LE(metric(m, "paper_rate_nmpc_max_iterations"), 0.001 * metric(m, "paper_rate_nmpc_calls"));
  RecordProperty("calls_at_iteration_cap", std::to_string(metric(m, "nmpc_max_iterations")));
}

// Exp 4 (graphs/exp4.yaml, exp2.yaml with the NMPC shared controller): up to 180 s, past the last obstacle (the
// reference ends at about 171 s). The operator has the authority while steering around the obstacles, so the
// clearance the monitor sees is the operator's as much as the NMPC's; what the NMPC guarantees is that every plan
// it applies keeps the predicted clearance (within the fallback tolerance) and its inputs within the bounds.
TEST(NmpcGraphs, Exp4RunsWithoutSolverFailuresPastEveryObstacle) {
  const MetricsReport m = run_file("graphs/exp4.yaml", {"clock.duration=180"});
  EXPECT_EQ(std::get<std::string>(*m.find("status")), "completed");
  EXPECT_EQ(metric(m, "solver_failures"), 0.0);
  EXPECT_EQ(metric(m, "nmpc_fallback_s"), 0.0);
  EXPECT_GT(metric(m, "nmpc_calls_with_obstacle_rows"), 0.0);  // the constraints (46) acted
  EXPECT_LE(metric(m, "nmpc_predicted_clearance_deficit_max_m"), 0.02);
  EXPECT_LE(metric(m, "max_abs_u_nmpc"), 1.0 + 1e-9);
  EXPECT_LE(metric(m, "max_abs_r_nmpc"), 0.5 + 1e-9);
  EXPECT_GT(metric(m, "finished_s"), 0.0);  // reached the end of the reference: no deadlock
  EXPECT_EQ(metric(m, "lambda_active_s"), 0.0);
  EXPECT_EQ(metric(m, "cbf_active_s"), 0.0);
  EXPECT_LE(metric(m, "nmpc_max_iterations"), 0.001 * metric(m, "nmpc_calls"));  // issue 14's goal
  RecordProperty("min_obstacle_clearance_m", std::to_string(metric(m, "min_obstacle_clearance")));
  RecordProperty("calls_at_iteration_cap", std::to_string(metric(m, "nmpc_max_iterations")));
}

}  // namespace
}  // namespace trellis
