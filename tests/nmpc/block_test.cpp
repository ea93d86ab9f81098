// control.nmpc and reference.waypoints_horizon through BlockHarness (built from YAML parameters exactly as the
// loader builds them): the reference window, bounds, the obstacle constraint in closed loop on the exact unicycle,
// obstacle selection, fallbacks and their counts in report(), the width and period checks, parameter errors.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "blocks/controller/reference/waypoint_reference.h"
#include "blocks/controller/nmpc/params.h"
#include "runtime/block_harness.h"
#include "runtime/registry.h"
#include "runtime/diagnostics.h"
#include "runtime/metrics.h"
#include "tests/nmpc/sim.h"

namespace trellis {
namespace {

constexpr int kN = 15;
constexpr int kWindow = 1 + 5 * (kN + 1);
const double kNaN = std::numeric_limits<double>::quiet_NaN();

HarnessOptions options(double period, std::map<std::string, int> widths = {}) {
  HarnessOptions o;
  o.period = period;
  o.input_widths = std::move(widths);
  return o;
}

// Parameters without the wall-clock cap, so that the tests do not depend on the machine's load (a timeout under
// preemption changes the iterate; docs/nmpc.md).
std::string det(const std::string& params) {
  return params == "{}" ? "{enforce_time_budget: false}" : "{enforce_time_budget: false, " + params.substr(1);
}

std::vector<double> vec(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

double metric(const MetricsReport& m, const std::string& name) {
  const MetricsReport::Value* v = m.find(name);
  if (v == nullptr) {
    ADD_FAILURE() << "no metric " << name;
    return kNaN;
  }
  if (const double* d = std::get_if<double>(v)) return *d;
  if (const std::int64_t* i = std::get_if<std::int64_t>(v)) return static_cast<double>(*i);
  ADD_FAILURE() << name << " is not a number";
  return kNaN;
}

// The reference block and the NMPC in closed loop with the exact unicycle, at the controller period (h = t: no
// time scaling). Obstacles: [x, y, vx, vy, r_safe] per slot, moved with their velocity.
struct Loop {
  Loop(const std::string& reference_params, const std::string& nmpc_params, std::vector<double> obstacles0,
       Eigen::Vector3d pose, double period = 0.01)
      : reference("reference.waypoints_horizon", reference_params, options(period)),
        nmpc("control.nmpc", nmpc_params,
             options(period, {{"window", kWindow}, {"obstacles", static_cast<int>(obstacles0.size())}})),
        obstacles(std::move(obstacles0)),
        x(pose),
        dt(period) {
    nmpc.check();
    reference.initialize();
    nmpc.initialize();
  }

  // One tick at time t: the reference at h = t, the NMPC, then the plant over one period.
  void tick(double t, std::int64_t k) {
    reference.set_input("h", {t});
    reference.set_input("rate", {1.0});
    reference.step(t, k);
    std::vector<double> o = obstacles;
    for (std::size_t i = 0; i + 4 < o.size(); i += 5) {
      o[i] += t * o[i + 2];
      o[i + 1] += t * o[i + 3];
    }
    current_obstacles = o;
    nmpc.set_input("pose", {x(0), x(1), x(2)});
    nmpc.set_input("window", vec(reference.output("window")));
    nmpc.set_input("obstacles", o);
    nmpc.step(t, k);
    u = nmpc.output("u");
    x = nmpc::sim::plant_step(x, u, dt);
  }

  // Smallest distance from the robot to the centre of a present obstacle (at the current tick's positions).
  double distance_to_obstacles() const {
    double d = 1e300;
    for (std::size_t i = 0; i + 4 < current_obstacles.size(); i += 5) {
      if (current_obstacles[i + 4] <= 0.0) continue;
      d = std::min(d, std::hypot(x(0) - current_obstacles[i], x(1) - current_obstacles[i + 1]));
    }
    return d;
  }

  MetricsReport report() const {
    MetricsReport m;
    const_cast<BlockHarness&>(nmpc).block().report(m);
    return m;
  }

  BlockHarness reference, nmpc;
  std::vector<double> obstacles, current_obstacles;
  Eigen::Vector3d x;
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
  double dt;
};

const std::string kLine = "{waypoints: [[0, 0], [60, 0]]}";

TEST(WaypointsHorizon, SameOutputsAsReferenceWaypointsAndTheReferenceOverTheHorizon) {
  const std::string params = "{waypoints: [[0, 0], [10, 0], [12, 3], [20, 3]], u_d: 0.7, offset: [1, -2]}";
  BlockHarness horizon("reference.waypoints_horizon", params, options(0.01));
  BlockHarness waypoints("reference.waypoints", params, options(0.01));
  horizon.initialize();
  waypoints.initialize();
  const double h = 14.3, rate = 0.8;
  for (BlockHarness* b : {&horizon, &waypoints}) {
    b->set_input("h", {h});
    b->set_input("rate", {rate});
    b->step(0.0);
  }
  for (const char* port : {"pose_d", "rates", "finished"}) {
    EXPECT_EQ(horizon.output(port), waypoints.output(port)) << port;
  }
  const std::vector<laws::Waypoint> points = {{1, -2}, {11, -2}, {13, 1}, {21, 1}};
  const laws::WaypointReference ref(points, laws::ReferencePathParams{0.7});
  const Eigen::VectorXd w = horizon.output("window");
  ASSERT_EQ(w.size(), kWindow);
  EXPECT_EQ(w[0], 0.1);
  for (int k = 0; k <= kN; ++k) {
    const laws::ReferenceSample s = ref.sample(h + k * 0.1 * rate);
    EXPECT_DOUBLE_EQ(w[1 + 5 * k + 0], s.pose.x) << k;
    EXPECT_DOUBLE_EQ(w[1 + 5 * k + 1], s.pose.y) << k;
    EXPECT_DOUBLE_EQ(w[1 + 5 * k + 2], s.pose.psi) << k;
    EXPECT_DOUBLE_EQ(w[1 + 5 * k + 3], s.u_d * rate) << k;
    EXPECT_DOUBLE_EQ(w[1 + 5 * k + 4], s.r_d * rate) << k;
  }
  EXPECT_NE(w[1 + 5 * kN + 4], 0.0);  // the horizon reaches the turn

  // A non-finite h holds the positions without feed-forward; a frozen reference (rate 0) gives equal stages.
  horizon.set_input("h", {kNaN});
  horizon.step(0.01);
  const Eigen::VectorXd held = horizon.output("window");
  for (int k = 0; k <= kN; ++k) {
    EXPECT_EQ(held[1 + 5 * k], w[1 + 5 * k]);
    EXPECT_EQ(held[1 + 5 * k + 3], 0.0);
    EXPECT_EQ(held[1 + 5 * k + 4], 0.0);
  }
  horizon.set_input("h", {h});
  horizon.set_input("rate", {0.0});
  horizon.step(0.02);
  const Eigen::VectorXd frozen = horizon.output("window");
  for (int k = 0; k <= kN; ++k) {
    EXPECT_EQ(frozen[1 + 5 * k], w[1]);
    EXPECT_EQ(frozen[1 + 5 * k + 3], 0.0);
  }
}

TEST(WaypointsHorizon, HorizonAndStagePeriodSizeTheWindow) {
  HarnessOptions o = options(0.01);
  o.unconnected = {"rate"};
  BlockHarness b("reference.waypoints_horizon", "{waypoints: [[0, 0], [5, 0]], horizon: 4, stage_period: 0.05}", o);
  b.initialize();
  b.set_input("h", {0.0});
  b.step(0.0);
  const Eigen::VectorXd w = b.output("window");
  ASSERT_EQ(w.size(), 1 + 5 * 5);
  EXPECT_EQ(w[0], 0.05);
  EXPECT_NEAR(w[1 + 5 * 4], 0.7 * 4 * 0.05, 1e-9);  // rate 1 when unconnected
  EXPECT_THROW(BlockHarness("reference.waypoints_horizon", "{}"), GraphError);  // no waypoints
}

TEST(NmpcBlock, InputsStayWithinTheBoundsFromTenMetresOffTheReference) {
  // Exp 1's start: the reference begins 10 m to the left of the robot and moves on at 0.7 m/s.
  Loop loop("{waypoints: [[0, 10], [60, 10]]}", det("{}"), {0, 0, 0, 0, 0}, {0.0, 0.0, 0.0});
  double peak_u = 0.0, peak_r = 0.0;
  for (int k = 0; k < 2500; ++k) {
    loop.tick(k * 0.01, k);
    peak_u = std::max(peak_u, std::abs(loop.u(0)));
    peak_r = std::max(peak_r, std::abs(loop.u(1)));
    ASSERT_LE(std::abs(loop.u(0)), 1.0 + 1e-12) << k;
    ASSERT_LE(std::abs(loop.u(1)), 0.5 + 1e-12) << k;
  }
  EXPECT_NEAR(peak_u, 1.0, 1e-9);  // the bound is what limits the approach (Sec. VI-A6)
  EXPECT_NEAR(peak_r, 0.5, 1e-9);
  EXPECT_GT(loop.x(1), 9.0);  // reached the line (the reference is still ahead: 1 m/s against 0.7 m/s)
  const MetricsReport m = loop.report();
  EXPECT_EQ(metric(m, "solver_failures"), 0.0);
  EXPECT_EQ(metric(m, "nmpc_calls"), 2500.0);
  // Every call converges within the 10-iteration cap: with residuals of metres the Gauss-Newton Hessian misses
  // curvature as large as what it keeps, the exact one does not (docs/nmpc.md, 3.1).
  EXPECT_EQ(metric(m, "nmpc_max_iterations"), 0.0);
  EXPECT_LE(metric(m, "nmpc_sqp_iterations_max"), 5.0);
}

TEST(NmpcBlock, TheGaussNewtonHessianStallsOnTheSameApproach) {
  // The cause the exact Hessian removes, pinned down: the same 10 m approach with hessian: gauss_newton converges
  // only linearly while far off, and hundreds of calls stop at the cap (they apply their last, improving iterate).
  Loop loop("{waypoints: [[0, 10], [60, 10]]}", det("{hessian: gauss_newton}"), {0, 0, 0, 0, 0}, {0.0, 0.0, 0.0});
  for (int k = 0; k < 1000; ++k) loop.tick(k * 0.01, k);
  const MetricsReport m = loop.report();
  EXPECT_EQ(metric(m, "solver_failures"), 0.0);
  EXPECT_GT(metric(m, "nmpc_max_iterations"), 100.0);
  RecordProperty("calls_at_iteration_cap", std::to_string(metric(m, "nmpc_max_iterations")));
}

TEST(NmpcBlock, StaticAndMovingObstaclesKeepTheirClearanceInClosedLoop) {
  // A cone 0.45 m beside the line (its 0.6 m safe disc covers the path) and an obstacle coming head-on at
  // 0.35 m/s, 0.3 m beside it; the plant moves every 10 ms while the constraint holds at the 0.1 s knots.
  Loop loop(kLine, det("{}"), {5.0, 0.45, 0, 0, 0.6, 16.0, -0.3, -0.35, 0, 0.6, 0, 0, 0, 0, 0}, {0.0, 0.0, 0.0});
  double closest = 1e300, most_rows = 0;
  for (int k = 0; k < 3000; ++k) {
    loop.tick(k * 0.01, k);
    closest = std::min(closest, loop.distance_to_obstacles());
    most_rows = std::max(most_rows, loop.nmpc.output("constraints")[0]);
    // The applied plan keeps every predicted stage out of the safe discs (within the fallback tolerance).
    const Eigen::VectorXd plan = loop.nmpc.output("plan");
    const double t = k * 0.01;
    for (int s = 1; s <= kN; ++s) {
      const double ts = t + s * 0.1;
      for (std::size_t i = 0; i < 10; i += 5) {
        const double ox = loop.obstacles[i] + ts * loop.obstacles[i + 2];
        const double oy = loop.obstacles[i + 1] + ts * loop.obstacles[i + 3];
        ASSERT_GT(std::hypot(plan[2 * s] - ox, plan[2 * s + 1] - oy), 0.6 - 0.02) << "tick " << k << " stage " << s;
      }
    }
  }
  EXPECT_GT(closest, 0.6 - 0.02);  // clearance between knots too, within 2 cm
  EXPECT_GT(most_rows, 0.0);       // the constraints were active
  EXPECT_GT(loop.x(0), 18.0);      // passed both
  EXPECT_LT(std::abs(loop.x(1)), 0.05);
  const MetricsReport m = loop.report();
  EXPECT_EQ(metric(m, "solver_failures"), 0.0);
  EXPECT_GT(metric(m, "nmpc_calls_with_obstacle_rows"), 0.0);
  EXPECT_LE(metric(m, "nmpc_predicted_clearance_deficit_max_m"), 0.02);
  RecordProperty("min_distance_m", std::to_string(closest));
}

// The warm start (inputs and the obstacle rows' multipliers) and the previous input are declared discrete state
// (runtime/block.h's contract): output() from
// the same state and inputs gives the same command, however often it is called and whatever ran in between.
TEST(NmpcBlock, OutputIsAFunctionOfInputsAndDeclaredState) {
  const std::vector<double> cone = {5.0, 0.45, 0, 0, 0.6};
  Loop loop(kLine, det("{}"), cone, {0.0, 0.0, 0.0});
  for (int k = 0; k < 300; ++k) loop.tick(k * loop.dt, k);  // near the cone: the warm start matters
  BlockHarness& nmpc = loop.nmpc;
  ASSERT_EQ(nmpc.declarations().discrete_states(), 4 + 2 * kN + kN * nmpc::Params{}.max_obstacles);
  const double t = 300 * loop.dt;
  loop.reference.set_input("h", {t});
  loop.reference.step(t, 300);
  const std::vector<double> pose = {loop.x(0), loop.x(1), loop.x(2)};
  const std::vector<double> window = vec(loop.reference.output("window"));
  auto set_inputs = [&] {
    nmpc.set_input("pose", pose);
    nmpc.set_input("window", window);
    nmpc.set_input("obstacles", cone);
  };
  set_inputs();
  const Eigen::VectorXd state = nmpc.discrete_state();
  EXPECT_EQ(state[2], 1.0) << "a plan is held";
  nmpc.output_at(t, 300);
  const Eigen::VectorXd u = nmpc.output("u"), plan = nmpc.output("plan");
  nmpc.output_at(t, 300);  // again, without an update: the same, and the state untouched
  EXPECT_EQ(nmpc.output("u"), u);
  EXPECT_EQ(Eigen::VectorXd(nmpc.discrete_state()), state);
  nmpc.update_at(t, 300);
  for (int k = 301; k < 320; ++k) loop.tick(k * loop.dt, k);  // the state moves on
  EXPECT_NE(Eigen::VectorXd(nmpc.discrete_state()), state);
  nmpc.discrete_state() = state;  // back to the earlier state, with the earlier inputs
  set_inputs();
  nmpc.output_at(t, 300);
  EXPECT_EQ(nmpc.output("u"), u);
  EXPECT_EQ(nmpc.output("plan"), plan);
  // Without the held plan the solve starts from the reference inputs: another state, another iterate.
  Eigen::VectorXd no_plan = state;
  no_plan[2] = 0.0;
  nmpc.discrete_state() = no_plan;
  nmpc.output_at(t, 300);
  EXPECT_NE(nmpc.output("plan"), plan);
}

TEST(NmpcBlock, UsesThePresentObstaclesNearestTheRobot) {
  // Dead ahead at 0.8 m: constrained. Absent slots (r_safe <= 0) and, with max_obstacles 1, a farther one are not.
  auto rows = [](const std::string& params, std::vector<double> obstacles) {
    Loop loop(kLine, det(params), std::move(obstacles), {0.0, 0.0, 0.0});
    loop.tick(0.0, 0);
    return loop.nmpc.output("constraints")[0];
  };
  EXPECT_GT(rows("{}", {0.8, 0, 0, 0, 0.6}), 0.0);
  EXPECT_EQ(rows("{}", {0.8, 0, 0, 0, 0.0}), 0.0);
  EXPECT_EQ(rows("{}", {0.8, 0, 0, 0, -1.0}), 0.0);
  EXPECT_GT(rows("{max_obstacles: 1}", {30, 0, 0, 0, 0.6, 0.8, 0, 0, 0, 0.6}), 0.0);
  EXPECT_EQ(rows("{max_obstacles: 0}", {0.8, 0, 0, 0, 0.6}), 0.0);
  // The slot's own r_safe only marks it present: the constraint radius is the NMPC's r_safe (Table II).
  EXPECT_EQ(rows("{r_safe: 0.6}", {2.5, 0, 0, 0, 3.0}), 0.0);  // beyond reach for 0.6 m (1.5 m + 0.6 m)
}

TEST(NmpcBlock, AFailingSolveFallsBackAndIsCounted) {
  // No QP allowed: every call fails. Without a previous plan the fallback is a stop.
  Loop loop(kLine, det("{max_sqp_iterations: 0}"), {0, 0, 0, 0, 0}, {0.0, 0.5, 0.0});
  for (int k = 0; k < 5; ++k) {
    loop.tick(k * 0.01, k);
    EXPECT_EQ(loop.u, Eigen::Vector2d::Zero());
    EXPECT_EQ(loop.nmpc.output("status")[0], 1.0);    // max_iterations
    EXPECT_EQ(loop.nmpc.output("fallback")[0], 2.0);  // stop
  }
  MetricsReport m = loop.report();
  EXPECT_EQ(metric(m, "solver_failures"), 5.0);
  EXPECT_EQ(metric(m, "nmpc_fallbacks_stop"), 5.0);
  EXPECT_EQ(metric(m, "nmpc_max_iterations"), 5.0);

  // A zero time budget always times out; not enforced, the same problem is solved.
  Loop timed(kLine, "{time_budget: 0}", {0, 0, 0, 0, 0}, {0.0, 0.5, 0.0});
  timed.tick(0.0, 0);
  EXPECT_EQ(timed.nmpc.output("status")[0], 2.0);  // timeout
  EXPECT_EQ(timed.nmpc.output("fallback")[0], 2.0);
  EXPECT_EQ(metric(timed.report(), "solver_failures"), 1.0);
  EXPECT_EQ(metric(timed.report(), "nmpc_timeouts"), 1.0);
  Loop free(kLine, "{time_budget: 0, enforce_time_budget: false}", {0, 0, 0, 0, 0}, {0.0, 0.5, 0.0});
  free.tick(0.0, 0);
  EXPECT_EQ(free.nmpc.output("status")[0], 0.0);
  EXPECT_EQ(metric(free.report(), "solver_failures"), 0.0);
  EXPECT_EQ(metric(free.report(), "nmpc_calls_over_time_budget"), 1.0);  // counted, not enforced
}

TEST(NmpcBlock, AnInvalidReferenceAppliesTheShiftedPlanThenStops) {
  Loop loop(kLine, det("{}"), {0, 0, 0, 0, 0}, {0.0, 0.3, 0.0});
  for (int k = 0; k < 50; ++k) loop.tick(k * 0.01, k);
  ASSERT_EQ(loop.nmpc.output("fallback")[0], 0.0);
  const Eigen::VectorXd plan = loop.nmpc.output("plan");

  // A NaN in the window: invalid input, the previous plan shifted by one call period (0.01 s) is applied.
  Eigen::VectorXd w = loop.reference.output("window");
  w[1 + 5 * 7] = kNaN;
  loop.nmpc.set_input("pose", {loop.x(0), loop.x(1), loop.x(2)});
  loop.nmpc.set_input("window", vec(w));
  loop.nmpc.step(0.5, 50);
  EXPECT_EQ(loop.nmpc.output("status")[0], 5.0);
  EXPECT_EQ(loop.nmpc.output("fallback")[0], 1.0);
  const Eigen::VectorXd u = loop.nmpc.output("u");
  EXPECT_TRUE(u.allFinite());
  EXPECT_GT(u[0], 0.5);  // still driving along its plan

  // A window built for another stage period is invalid input too.
  w = loop.reference.output("window");
  w[0] = 0.05;
  loop.nmpc.set_input("window", vec(w));
  loop.nmpc.step(0.51, 51);
  EXPECT_EQ(loop.nmpc.output("status")[0], 5.0);
  EXPECT_EQ(loop.nmpc.output("fallback")[0], 1.0);

  // A NaN pose cannot be checked against any plan: stop.
  loop.nmpc.set_input("pose", {kNaN, 0.0, 0.0});
  loop.nmpc.set_input("window", vec(loop.reference.output("window")));
  loop.nmpc.step(0.52, 52);
  EXPECT_EQ(loop.nmpc.output("fallback")[0], 2.0);
  EXPECT_EQ(loop.nmpc.output("u"), Eigen::Vector2d::Zero());

  // So is an obstacle that is present but not finite.
  loop.nmpc.set_input("pose", {loop.x(0), loop.x(1), loop.x(2)});
  loop.nmpc.set_input("obstacles", {kNaN, 1.0, 0.0, 0.0, 0.6});
  loop.nmpc.step(0.53, 53);
  EXPECT_EQ(loop.nmpc.output("fallback")[0], 2.0);

  const MetricsReport m = loop.report();
  EXPECT_EQ(metric(m, "solver_failures"), 4.0);
  EXPECT_EQ(metric(m, "nmpc_invalid_inputs"), 4.0);
  EXPECT_EQ(metric(m, "nmpc_fallbacks_shifted"), 2.0);
  EXPECT_EQ(metric(m, "nmpc_fallbacks_stop"), 2.0);
  EXPECT_EQ(metric(m, "nmpc_calls"), 54.0);
  (void)plan;
}

TEST(NmpcBlock, ReportsTheSolveTimeDistribution) {
  Loop loop(kLine, det("{timing_capacity: 20}"), {0, 0, 0, 0, 0}, {0.0, 0.5, 0.2});
  for (int k = 0; k < 30; ++k) loop.tick(k * 0.01, k);
  const MetricsReport m = loop.report();
  EXPECT_GT(metric(m, "solve_time_us_median"), 0.0);
  EXPECT_GE(metric(m, "solve_time_us_p99"), metric(m, "solve_time_us_median"));
  EXPECT_GE(metric(m, "nmpc_solve_time_us_max"), metric(m, "solve_time_us_p99"));
  EXPECT_GT(metric(m, "nmpc_solve_cpu_us_median"), 0.0);
  EXPECT_EQ(metric(m, "nmpc_timing_samples"), 20.0);  // the most recent 20 of 30 calls
  EXPECT_EQ(metric(m, "nmpc_calls"), 30.0);
  EXPECT_GE(metric(m, "nmpc_sqp_iterations_mean"), 1.0);
  EXPECT_GE(metric(m, "nmpc_qp_iterations_max"), metric(m, "nmpc_qp_iterations_mean"));
  EXPECT_EQ(metric(m, "solver_failures"), 0.0);

  // initialize() starts the statistics again (a graph run twice).
  loop.nmpc.initialize();
  loop.tick(0.3, 30);
  EXPECT_EQ(metric(loop.report(), "nmpc_calls"), 1.0);
}

TEST(NmpcBlock, ChecksWidthsAndTheRate) {
  auto harness = [](double period, int window, int obstacles, const std::string& params = "{}") {
    return BlockHarness("control.nmpc", params,
                        options(period, {{"window", window}, {"obstacles", obstacles}}));
  };
  EXPECT_NO_THROW(harness(0.01, kWindow, 5).check());
  EXPECT_NO_THROW(harness(0.1, kWindow, 80).check());
  EXPECT_NO_THROW(harness(1.5, kWindow, 5).check());  // N T_s
  EXPECT_THROW(harness(0.0, kWindow, 5).check(), std::invalid_argument);   // continuous
  EXPECT_THROW(harness(1.6, kWindow, 5).check(), std::invalid_argument);   // longer than the horizon
  EXPECT_THROW(harness(0.01, kWindow - 5, 5).check(), std::invalid_argument);
  EXPECT_THROW(harness(0.01, kWindow, 7).check(), std::invalid_argument);
  EXPECT_THROW(harness(0.01, kWindow, 5 * 65).check(), std::invalid_argument);
  EXPECT_NO_THROW(harness(0.01, 1 + 5 * 21, 5, "{horizon: 20}").check());
  try {
    harness(0.01, kWindow - 5, 5).check();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected 81"), std::string::npos) << e.what();
  }
}

// The block declares the solver's fields as the solver does (nmpc::param_specs()), plus its own four.
TEST(NmpcBlock, DeclaresTheSolversFieldsAsTheSolverDoes) {
  const BlockType* type = Registry::global().find("control.nmpc");
  ASSERT_NE(type, nullptr);
  for (const ParamSpec& spec : nmpc::param_specs()) {
    const auto it = std::find_if(type->params.begin(), type->params.end(),
                                 [&](const ParamSpec& p) { return p.name == spec.name; });
    ASSERT_NE(it, type->params.end()) << spec.name;
    EXPECT_EQ(it->describe_expected(), spec.describe_expected()) << spec.name;
    EXPECT_EQ(it->default_value, spec.default_value) << spec.name;
  }
  EXPECT_EQ(type->params.size(), nmpc::param_specs().size() + 4);
}

TEST(NmpcBlock, InvalidParametersNameTheField) {
  auto message = [](const std::string& params) -> std::string {
    try {
      BlockHarness b("control.nmpc", params, options(0.01, {{"window", kWindow}, {"obstacles", 5}}));
    } catch (const GraphError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message("{w_u: 0, w_r: 0, w_s: 0}").find("w_s"), std::string::npos);
  EXPECT_NE(message("{u_max: 0}").find("u_max"), std::string::npos);
  EXPECT_NE(message("{horizon: 51}").find("horizon"), std::string::npos);
  EXPECT_NE(message("{mode: fast}").find("mode"), std::string::npos);
  EXPECT_EQ(message("{mode: rti, horizon: 20, stage_period: 0.05}"), "");
}

}  // namespace
}  // namespace trellis
