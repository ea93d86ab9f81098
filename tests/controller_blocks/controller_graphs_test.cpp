// Closed-loop graph tests of the controller subsystems (graphs/subsystems/lyapunov_tracker.yaml and
// shared_controller.yaml) with the unicycle plant, the stick model and the scripted operator, run through the
// runtime exactly as `trellis run` does (loader, compiler, scheduler, CVODE).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "runtime/compiled_graph.h"
#include "runtime/simulator.h"

namespace trellis {
namespace {

// Records chosen signal elements at every base tick. Names are the flattened ones ("controller/blend.u[0]"): a
// compiled graph no longer knows the subsystems' exported names.
class Recorder final : public StepObserver {
 public:
  Recorder(const CompiledGraph& g, const std::vector<std::string>& refs) : g_(g) {
    for (const auto& text : refs) {
      std::string why;
      const auto ref = parse_port_ref(text, {}, why);
      if (!ref) throw std::invalid_argument(text + ": " + why);
      offsets_[text] = g.resolve_output(*ref).first;
      values_[text];
    }
  }
  void on_step(std::int64_t, double t) override {
    t_.push_back(t);
    for (const auto& [name, offset] : offsets_) values_[name].push_back(g_.signals[offset]);
  }
  const std::vector<double>& t() const { return t_; }
  const std::vector<double>& operator[](const std::string& name) const { return values_.at(name); }
  // Reduction of a signal over t in [from, until].
  template <class F>
  double over(const std::string& name, double from, double until, double init, F f) const {
    double acc = init;
    const auto& v = values_.at(name);
    for (std::size_t i = 0; i < t_.size(); ++i)
      if (t_[i] >= from - 1e-9 && t_[i] <= until + 1e-9) acc = f(acc, v[i]);
    return acc;
  }
  double max_abs(const std::string& n, double from = -1, double until = 1e9) const {
    return over(n, from, until, 0.0, [](double a, double v) { return std::max(a, std::abs(v)); });
  }
  double min(const std::string& n, double from = -1, double until = 1e9) const {
    return over(n, from, until, 1e300, [](double a, double v) { return std::min(a, v); });
  }
  double at(const std::string& n, double t) const {
    const auto& v = values_.at(n);
    for (std::size_t i = 0; i < t_.size(); ++i)
      if (t_[i] >= t - 1e-9) return v[i];
    return v.back();
  }
  double last(const std::string& n) const { return values_.at(n).back(); }

 private:
  const CompiledGraph& g_;
  std::map<std::string, int> offsets_;
  std::vector<double> t_;
  std::map<std::string, std::vector<double>> values_;
};

std::unique_ptr<CompiledGraph> compile(const std::string& yaml, std::vector<std::string> sets = {}) {
  LoadOptions o;
  o.sets = std::move(sets);
  return compile_graph(load_graph_text(yaml, "inline.yaml", ".", o));  // tests run from the repository root
}

void run(CompiledGraph& g, Recorder& r) {
  Simulator sim(g);
  sim.add_observer(&r);
  sim.initialize();
  while (sim.step()) {
  }
}

// The tracker alone on the unicycle.
const char* kTracker = R"(
clock: {base_period: 0.01, duration: 40}
blocks:
  robot: {type: plant.unicycle, params: {initial_pose: [0, -2, 0.5]}}
  tracker:
    include: graphs/subsystems/lyapunov_tracker.yaml
    params: {reference.waypoints: [[0, 0], [80, 0]]}
wires:
  - robot.pose -> tracker.pose
  - tracker.u_lambda -> robot.u
)";

// Fig. 3 closed: plant, stick and scripted operator around the shared controller.
const char* kShared = R"(
clock: {base_period: 0.01, duration: 60}
solver: {type: cvode, method: adams}
blocks:
  robot: {type: plant.unicycle, params: {initial_pose: [0, 0, 0]}}
  stick: {type: hmi.stick}
  operator: {type: hmi.scripted_operator}
  obstacles: {type: sources.constant, params: {value: [0, 0, 0, 0, 0]}}
  controller:
    include: graphs/subsystems/shared_controller.yaml
    params: {tracker/reference.waypoints: [[0, 0], [80, 0]]}
wires:
  - robot.pose -> controller.pose
  - obstacles.y -> controller.obstacles
  - stick.stick -> controller.stick
  - controller.mapped -> stick.target
  - operator.hand -> stick.hand
  - controller.u -> robot.u
)";

TEST(ControllerGraphs, SubsystemsCompileWithTheWholeControllerDiscreteAt100Hz) {
  auto g = compile(kShared);
  int controller_blocks = 0;
  for (const CompiledBlock& b : g->blocks) {
    if (b.name.rfind("controller/", 0) != 0) continue;
    ++controller_blocks;
    EXPECT_EQ(b.sample_time.kind, SampleTime::Kind::Periodic) << b.name;
    EXPECT_EQ(b.sample_time.period, Rational::make(1, 100)) << b.name;
  }
  EXPECT_EQ(controller_blocks, 12);
  // The only warning is the gain report of open point 7 (Table III gives up the printed Theorem 2 near lambda = 1).
  ASSERT_EQ(g->warnings.size(), 1u);
  EXPECT_NE(g->warnings[0].find("GIVEN UP for 1 < lambda <= 1.71"), std::string::npos) << g->warnings[0];
}

TEST(ControllerGraphs, UnconnectedRateMeansTheReferenceMovesAtUd) {
  auto g = compile(R"(
clock: {base_period: 0.1, duration: 2}
blocks:
  time: {type: sources.clock}
  reference: {type: reference.waypoints, params: {waypoints: [[0, 0], [0, 10]], u_d: 0.5}}
wires:
  - time.t -> reference.h
)");
  Recorder r(*g, {"reference.pose_d[1]", "reference.rates[0]"});
  run(*g, r);
  EXPECT_NEAR(r.last("reference.pose_d[1]"), 1.0, 1e-9);
  EXPECT_EQ(r.last("reference.rates[0]"), 0.5);
}

TEST(ControllerGraphs, TrackerConvergesOntoAStraightLineFromAnOffset) {
  auto g = compile(kTracker);
  Recorder r(*g, {"tracker/error.e_xy", "tracker/lyap.u[0]", "tracker/lambda.lambda", "tracker/time_scale.epsilon"});
  run(*g, r);
  EXPECT_GT(r.at("tracker/error.e_xy", 0.0), 1.9);
  EXPECT_LT(r.at("tracker/error.e_xy", 20.0), 0.1);
  EXPECT_LT(r.max_abs("tracker/error.e_xy", 30.0), 0.01);
  EXPECT_NEAR(r.last("tracker/lyap.u[0]"), 0.7, 1e-3);
  EXPECT_NEAR(r.last("tracker/time_scale.epsilon"), 1.0, 1e-6);
  RecordProperty("e_xy_at_20s", std::to_string(r.at("tracker/error.e_xy", 20.0)));
}

// Exp 1: reference from (0, 10), robot at the origin, c = 0.7, no time scaling. The lambda-scaled law stays inside
// its bounds |u| <= u_d + k_x sqrt(2c), |r| <= sqrt(2c (k_psi^2 + u_d^2)) (r_d = 0 on a line); the unscaled law (6)
// peaks at several m/s and rad/s (paper: 5.8 m/s, 6.5 rad/s; scaled about 1 m/s and 1 rad/s).
TEST(ControllerGraphs, Exp1LikeStartScaledInputsStayInsideTheBoundUnscaledPeakAtSeveralMetresPerSecond) {
  const std::vector<std::string> exp1 = {"tracker/reference.offset=[0, 10]", "robot.initial_pose=[0, 0, 0]",
                                         "tracker/time_scale.enabled=false", "tracker/lambda.c=0.7",
                                         "tracker/lyap.guarantee_c=0.7", "clock.duration=80"};
  auto scaled = compile(kTracker, exp1);
  std::vector<std::string> unscaled_sets = exp1;
  unscaled_sets.push_back("tracker/lambda.enabled=false");
  auto unscaled = compile(kTracker, unscaled_sets);
  const std::vector<std::string> refs = {"tracker/lyap.u[0]", "tracker/lyap.u[1]", "tracker/error.e_xy", "tracker/lambda.lambda"};
  Recorder rs(*scaled, refs), ru(*unscaled, refs);
  run(*scaled, rs);
  run(*unscaled, ru);
  const double u_bound = 0.7 + 0.6 * std::sqrt(2 * 0.7);
  const double r_bound = std::sqrt(2 * 0.7 * (1.7 * 1.7 + 0.7 * 0.7));
  EXPECT_LE(rs.max_abs("tracker/lyap.u[0]"), u_bound + 1e-9);
  EXPECT_LE(rs.max_abs("tracker/lyap.u[1]"), r_bound + 1e-9);
  EXPECT_GT(rs.max_abs("tracker/lambda.lambda"), 5.0);
  EXPECT_GT(ru.max_abs("tracker/lyap.u[0]"), 4.0);
  EXPECT_GT(ru.max_abs("tracker/lyap.u[1]"), 4.0);
  EXPECT_LT(rs.last("tracker/error.e_xy"), 0.05);
  EXPECT_LT(ru.last("tracker/error.e_xy"), 0.05);
  RecordProperty("scaled_peak_u", std::to_string(rs.max_abs("tracker/lyap.u[0]")));
  RecordProperty("scaled_peak_r", std::to_string(rs.max_abs("tracker/lyap.u[1]")));
  RecordProperty("unscaled_peak_u", std::to_string(ru.max_abs("tracker/lyap.u[0]")));
  RecordProperty("unscaled_peak_r", std::to_string(ru.max_abs("tracker/lyap.u[1]")));
}

// Exp 1B in small: the operator holds the stick at rest from 10 s to 30 s. With the chosen k_s = 50 the robot stops
// (it creeps only by the modelled hand's compliance), the reference waits (time scaling), and after the release
// the robot resumes and catches up. With Table III's k_s = 5 the held robot only slows down (docs/paper.md D17).
TEST(ControllerGraphs, OperatorHoldingTheStickAtRestStopsTheRobotAndReleasingResumes) {
  const std::string hold = "operator.timeline=[{t_start: 10, t_end: 30, pitch: 0, roll: 0, grip: 1}]";
  auto g = compile(kShared, {hold});
  auto g5 = compile(kShared, {hold, "controller/blend.k_s=5"});
  const std::vector<std::string> refs = {"controller/blend.u[0]", "robot.pose[0]", "controller/tracker/error.e_xy", "controller/blend.weights[0]",
                                         "controller/tracker/time_scale.epsilon", "controller/tracker/time_scale.active"};
  Recorder r(*g, refs), r5(*g5, refs);
  run(*g, r);
  run(*g5, r5);
  EXPECT_NEAR(r.at("controller/blend.u[0]", 9.0), 0.7, 0.01);  // tracking before the hold
  EXPECT_LT(r.max_abs("controller/blend.u[0]", 11.0, 29.5), 0.1);  // stopped (< 0.1 m/s) from 1 s after the grip
  const double travelled = r.at("robot.pose[0]", 29.5) - r.at("robot.pose[0]", 11.0);
  EXPECT_LT(travelled, 1.5);
  EXPECT_LT(r.max_abs("controller/blend.weights[0]", 11.0, 29.5), 0.01);  // e^{-V_hx} ~ 0, as in the paper's plots
  EXPECT_LT(r.min("controller/tracker/time_scale.epsilon", 20.0, 30.0), 0.1);         // the reference waits for the robot
  EXPECT_LT(r.max_abs("controller/tracker/error.e_xy", 0.0, 30.0), 4.0);
  EXPECT_GT(r.at("controller/blend.u[0]", 33.0), 0.5);  // resumes after the release
  EXPECT_LT(r.last("controller/tracker/error.e_xy"), 0.2);      // and is back on the reference
  // Table III's k_s = 5: the held robot keeps moving.
  EXPECT_GT(r5.min("controller/blend.u[0]", 11.0, 29.5), 0.1);
  const double travelled5 = r5.at("robot.pose[0]", 29.5) - r5.at("robot.pose[0]", 11.0);
  EXPECT_GT(travelled5, 3.0 * travelled);
  RecordProperty("held_distance_ks50", std::to_string(travelled));
  RecordProperty("held_distance_ks5", std::to_string(travelled5));
  RecordProperty("held_peak_speed_ks50", std::to_string(r.max_abs("controller/blend.u[0]", 11.0, 29.5)));
}

// y of the robot where it comes abeam of x = x0.
double y_abeam(const Recorder& r, double x0) {
  const auto& x = r["robot.pose[0]"];
  const auto& y = r["robot.pose[1]"];
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] >= x0) return y[i];
  return std::nan("");
}

const char* kObstacleAhead = "obstacles.value=[12, 0, 0, 0, 0.6]";

// The obstacle dead ahead on the path: no deadlock, passed on the preferred side, never inside the safe circle.
TEST(ControllerGraphs, ObstacleDeadAheadIsPassedOnThePreferredSideWithoutDeadlock) {
  for (const std::string side : {"left", "right"}) {
    auto g = compile(kShared, {kObstacleAhead, "controller/cbf.turn_side=" + side, "clock.duration=80"});
    Recorder r(*g, {"robot.pose[0]", "robot.pose[1]", "controller/cbf.clearance", "controller/cbf.active",
                    "controller/tracker/error.e_xy"});
    run(*g, r);
    const double y = y_abeam(r, 12.0);
    if (side == "left") EXPECT_GT(y, 0.6);
    else EXPECT_LT(y, -0.6);
    EXPECT_GE(r.min("controller/cbf.clearance"), 0.0);
    EXPECT_GT(r.last("robot.pose[0]"), 40.0);  // well past the obstacle
    EXPECT_LT(r.last("controller/tracker/error.e_xy"), 0.1);
    EXPECT_EQ(r.last("controller/cbf.active"), 0.0);
    RecordProperty("y_abeam_" + side, std::to_string(y));
    RecordProperty("min_clearance_" + side, std::to_string(r.min("controller/cbf.clearance")));
  }
}

// Exp 2A's point: the CBF prefers the left, the operator steers right (a roll to the right, then a slight right
// roll held while passing; pitch follows the force feedback) and the robot passes on the right, still never
// inside the safe circle (the CBF's surge part keeps acting on the unheld pitch axis).
TEST(ControllerGraphs, OperatorRollForcesTheAvoidanceToTheSideTheCbfWouldNotChoose) {
  auto g = compile(kShared, {kObstacleAhead, "controller/cbf.turn_side=left", "clock.duration=80",
                             "operator.roll_timeline=[[6.5, 8, -0.25, 1], [8, 30, -0.03, 1]]"});
  Recorder r(*g, {"robot.pose[0]", "robot.pose[1]", "controller/cbf.clearance", "controller/blend.weights[1]",
                  "controller/tracker/error.e_xy"});
  run(*g, r);
  const double y = y_abeam(r, 12.0);
  EXPECT_LT(y, -0.6);
  EXPECT_GE(r.min("controller/cbf.clearance"), 0.0);
  EXPECT_GT(r.last("robot.pose[0]"), 40.0);
  EXPECT_LT(r.last("controller/tracker/error.e_xy"), 0.1);
  EXPECT_LT(r.min("controller/blend.weights[1]", 9.0, 25.0), 0.01);  // the operator has the yaw axis
  RecordProperty("y_abeam", std::to_string(y));
  RecordProperty("min_clearance", std::to_string(r.min("controller/cbf.clearance")));
}

// The stick model under the solver settings docs/paper.md recommends: a firm hand pushes both axes against
// a full-deflection target into the end stops and lets go. CVODE (Adams, BDF), ERK and RK4 at 2 ms agree and
// the deflection stays at the stops.
TEST(ControllerGraphs, StickModelAgreesAcrossTheRecommendedSolverSettings) {
  const char* graph = R"(
clock: {base_period: 0.01, duration: 3}
blocks:
  target: {type: sources.constant, params: {value: [1.0, -0.9]}}
  operator:
    type: hmi.scripted_operator
    params: {ramp: 0.2, timeline: [{t_start: 1, t_end: 2, pitch: 1, roll: 1, grip: 1}]}
  stick: {type: hmi.stick}
wires:
  - target.y -> stick.target
  - operator.hand -> stick.hand
)";
  struct Run {
    std::vector<double> pitch, roll;
    double max_q = 0.0;
  };
  auto simulate = [&](std::vector<std::string> sets) {
    auto g = compile(graph, std::move(sets));
    const int xc = g->blocks[g->find_block("stick")].xc_offset;
    Recorder rec(*g, {"stick.stick[0]", "stick.stick[1]"});
    Run out;
    Simulator sim(*g);
    sim.add_observer(&rec);
    sim.initialize();
    while (sim.step()) out.max_q = std::max({out.max_q, std::abs(g->xc[xc]), std::abs(g->xc[xc + 2])});
    out.pitch = rec["stick.stick[0]"];
    out.roll = rec["stick.stick[1]"];
    return out;
  };
  const Run bdf = simulate({"solver.method=bdf", "solver.rtol=1e-9", "solver.atol=1e-11"});
  for (const auto& sets : std::vector<std::vector<std::string>>{
           {"solver.method=adams"}, {"solver.method=bdf"}, {"solver.type=erk"}, {"solver.type=rk4", "solver.substeps=5"}}) {
    const Run r = simulate(sets);
    double diff = 0.0;
    for (std::size_t i = 0; i < r.pitch.size(); ++i)
      diff = std::max({diff, std::abs(r.pitch[i] - bdf.pitch[i]), std::abs(r.roll[i] - bdf.roll[i])});
    EXPECT_LT(diff, 1e-3) << sets.back();
    EXPECT_LT(r.max_q, 1.01) << sets.back();  // held at the end stop
    EXPECT_GT(r.max_q, 0.99) << sets.back();
  }
  EXPECT_NEAR(bdf.roll.back(), -0.9, 1e-3);  // released: back on its target
  EXPECT_NEAR(bdf.roll[150], (1000 * -0.9 + 20000 * 1.0) / 21000.0, 1e-3);  // held: the predicted equilibrium
}

TEST(ControllerGraphs, AnObstacleVectorThatIsNotFivePerObstacleIsAGraphError) {
  try {
    compile(kShared, {"obstacles.value=[1, 2, 3, 4, 5, 6, 7]"});
    FAIL();
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("'obstacles' is 7 wide"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace trellis
