// Scenario tests of the paper's experiments (Sec. VI, Table I): each test loads the real graph file
// (graphs/exp*.yaml), runs it exactly as `trellis run` does (runtime/run.h: run_simulation into a temporary
// directory: signals.csv, metrics.json) and asserts the paper's claims on the graph's own metrics (computed at
// every base tick) and on its logged signals (at the graph's log period). docs/paper.md, "Experiments", has the
// numbers beside the paper's.
//
// Block names inside the controller are the flattened ones ("controller/blend.u"): signals.csv names the blocks
// that compute them.

#include <gtest/gtest.h>

#include <tuple>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "runtime/compiled_graph.h"
#include "runtime/graph_spec.h"
#include "runtime/run.h"

namespace trellis {
namespace {

namespace fs = std::filesystem;

// The logged columns of signals.csv, by name.
class Log {
 public:
  explicit Log(const fs::path& csv) {
    std::ifstream in(csv);
    std::string line;
    if (!std::getline(in, line)) throw std::runtime_error("empty " + csv.string());
    std::vector<std::string> names;
    {
      std::stringstream header(line);
      std::string name;
      while (std::getline(header, name, ',')) names.push_back(name);
    }
    std::vector<std::vector<double>*> cols;
    for (const auto& n : names) cols.push_back(&columns_[n]);
    while (std::getline(in, line)) {
      std::stringstream row(line);
      std::string cell;
      for (std::size_t i = 0; i < cols.size() && std::getline(row, cell, ','); ++i)
        cols[i]->push_back(std::stod(cell));
    }
  }
  const std::vector<double>& operator[](const std::string& name) const {
    const auto it = columns_.find(name);
    if (it == columns_.end()) throw std::runtime_error("signals.csv has no column '" + name + "'");
    return it->second;
  }
  const std::vector<double>& t() const { return (*this)["time"]; }
  std::size_t size() const { return t().size(); }
  // f(i) over the rows with t in [from, until].
  void each(double from, double until, const std::function<void(std::size_t)>& f) const {
    const auto& time = t();
    for (std::size_t i = 0; i < time.size(); ++i)
      if (time[i] >= from - 1e-9 && time[i] <= until + 1e-9) f(i);
  }
  double max_abs(const std::string& n, double from = -1, double until = 1e9) const {
    double m = 0;
    each(from, until, [&](std::size_t i) { m = std::max(m, std::abs((*this)[n][i])); });
    return m;
  }
  double max(const std::string& n, double from = -1, double until = 1e9) const {
    double m = -HUGE_VAL;
    each(from, until, [&](std::size_t i) { m = std::max(m, (*this)[n][i]); });
    return m;
  }
  double min(const std::string& n, double from = -1, double until = 1e9) const {
    double m = HUGE_VAL;
    each(from, until, [&](std::size_t i) { m = std::min(m, (*this)[n][i]); });
    return m;
  }
  double at(const std::string& n, double time) const {
    const auto& tt = t();
    const auto it = std::lower_bound(tt.begin(), tt.end(), time - 1e-9);
    return (*this)[n][it == tt.end() ? tt.size() - 1 : static_cast<std::size_t>(it - tt.begin())];
  }
  // First time in [from, until] at which pred(i) holds, or NaN.
  double first(double from, double until, const std::function<bool(std::size_t)>& pred) const {
    double found = NAN;
    each(from, until, [&](std::size_t i) {
      if (std::isnan(found) && pred(i)) found = t()[i];
    });
    return found;
  }

 private:
  std::map<std::string, std::vector<double>> columns_;
};

struct Experiment {
  RunResult result;
  std::unique_ptr<Log> log;
  fs::path dir;  // removed with the experiment
  Experiment() = default;
  Experiment(Experiment&& o) noexcept : result(std::move(o.result)), log(std::move(o.log)), dir(std::move(o.dir)) {
    o.dir.clear();
  }
  ~Experiment() {
    std::error_code ec;
    if (!dir.empty()) fs::remove_all(dir, ec);
  }
  double metric(const std::string& name) const {
    const MetricsReport::Value* v = result.metrics.find(name);
    if (v == nullptr) throw std::runtime_error("metrics.json has no '" + name + "'");
    if (const double* d = std::get_if<double>(v)) return *d;
    if (const std::int64_t* i = std::get_if<std::int64_t>(v)) return static_cast<double>(*i);
    throw std::runtime_error("metric '" + name + "' is not a number");
  }
  const Log& L() const { return *log; }
};

// Runs graphs/<name>.yaml (with --set style overrides) into a fresh temporary directory.
Experiment run_experiment(const std::string& name, const std::vector<std::string>& sets = {},
                          const std::string& tag = "") {
  LoadOptions options;
  options.sets = sets;
  auto graph =
      compile_graph(load_graph("graphs/" + name + ".yaml", options));  // tests run from the repository root
  Experiment e;
  e.dir = fs::temp_directory_path() /
          ("trellis_experiments_" + std::to_string(::getpid()) + "_" + name + (tag.empty() ? "" : "_" + tag));
  fs::remove_all(e.dir);
  e.result = run_simulation(*graph, e.dir.string());
  e.log = std::make_unique<Log>(e.dir / "signals.csv");
  return e;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The robot's closest approach to obstacle `slot` (5 numbers per slot in obstacles.obstacles) within [from,
// until]: its clearance to the safe circle (m) and the side the robot passed on. side = +1: the obstacle was on
// the robot's left while it passed, i.e. the robot passed on the obstacle's right (in its direction of travel);
// -1: it passed on the left.
struct Pass {
  double t = NAN, clearance = HUGE_VAL;
  int side = 0;
};
// The obstacle at (obstacle_x(i), obstacle_y(i)) at log row i.
Pass closest_pass(const Log& L, const std::function<double(std::size_t)>& obstacle_x,
                  const std::function<double(std::size_t)>& obstacle_y, double from, double until,
                  double r_safe = 0.6) {
  Pass p;
  const auto &x = L["robot.pose[0]"], &y = L["robot.pose[1]"], &psi = L["robot.pose[2]"];
  L.each(from, until, [&](std::size_t i) {
    const double ox = obstacle_x(i), oy = obstacle_y(i);
    const double c = std::hypot(x[i] - ox, y[i] - oy) - r_safe;
    if (c < p.clearance) {
      p.clearance = c;
      p.t = L.t()[i];
      const double cross = std::cos(psi[i]) * (oy - y[i]) - std::sin(psi[i]) * (ox - x[i]);
      p.side = cross > 0 ? +1 : -1;
    }
  });
  return p;
}
// Obstacle `slot` of the logged obstacles.obstacles.
Pass closest_pass(const Log& L, int slot, double from, double until) {
  const auto& ox = L["obstacles.obstacles[" + std::to_string(5 * slot) + "]"];
  const auto& oy = L["obstacles.obstacles[" + std::to_string(5 * slot + 1) + "]"];
  return closest_pass(
      L, [&](std::size_t i) { return ox[i]; }, [&](std::size_t i) { return oy[i]; }, from, until);
}

// An operator holding the stick at rest stops the robot: |u| below a small bound over the hold after a settling
// time, and the automatic share e^{-V_hx} ~ 0 (the hand's compliance leaves u_h = k_jx u_joy, about 0.07 m/s).
void expect_stopped(const Experiment& e, double t_hold, double t_release, const char* what) {
  const double settle = 3.0, ramp = 0.3;  // the scripted grip ramps in and out over 0.2 s
  EXPECT_LT(e.L().max_abs("controller/blend.u[0]", t_hold + settle, t_release - ramp), 0.1) << what;
  EXPECT_LT(e.L().max("controller/blend.weights[0]", t_hold + settle, t_release - ramp), 0.05) << what;
}

// The operator's roll against the automatic turn (Figs. 11, 12, 17): r_joy < 0 while r_m > 0 at some time of
// [from, until], with the operator in command of the yaw (e^{-V_hpsi} < 0.1).
bool roll_opposes_automatic_turn(const Log& L, double from, double until) {
  return !std::isnan(L.first(from, until, [&](std::size_t i) {
    return L["stick.stick[1]"][i] < 0 && L["controller/map.mapped[1]"][i] > 0 &&
           L["controller/blend.weights[1]"][i] < 0.1;
  }));
}

// The log's times while the operator model's intent `index` is active (operator.intent = [index, 1]): the first
// and the last; NaN when it never is.
std::pair<double, double> intent_window(const Log& L, int index) {
  double from = NAN, until = NAN;
  L.each(0, 1e9, [&](std::size_t i) {
    if (L["operator.intent[0]"][i] != index || L["operator.intent[1]"][i] != 1.0) return;
    if (std::isnan(from)) from = L.t()[i];
    until = L.t()[i];
  });
  return {from, until};
}

// The serpentine's end: (0, 8.1) in the simulation experiments (lido_serpentine.csv, the printed coordinates as
// they are) and (0, -8.1) in the field ones (lido_field_serpentine.csv, the printed coordinates read in NED and
// mirrored, y -> -y; docs/paper.md, "The orchard", decision 8).
constexpr double kSimulationEndY = 8.1, kFieldEndY = -8.1;
void expect_completed(const Experiment& e, const char* what, double end_y = kSimulationEndY) {
  EXPECT_GT(e.metric("finished_s"), 0.0) << what << ": the reference never reached its end";
  EXPECT_LT(std::hypot(e.L()["robot.pose[0]"].back(), e.L()["robot.pose[1]"].back() - end_y), 0.5)
      << what << ": the robot did not reach the end of the serpentine";
}

// ---------------------------------------------------------------------------------------------------------------
// Exp 1 (Fig. 8): peaks of several m/s without lambda, inside the bound of (18) with it.
TEST(Experiments, Exp1UnscaledPeaksAreSeveralMetresPerSecondAndTheScaledRunStaysInsideItsBound) {
  const Experiment e = run_experiment("exp1");
  const double u_d = 0.7, k_x = 0.6, k_psi = 1.7, c = 0.7;
  const double u_bound = u_d + k_x * std::sqrt(2 * c);                     // 1.41 m/s (D4)
  const double r_margin = std::sqrt(2 * c * (k_psi * k_psi + u_d * u_d));  // 2.18 rad/s above |r_d|
  // Unscaled (6): paper 5.8 m/s and 6.5 rad/s.
  EXPECT_GT(e.metric("max_abs_u_unscaled"), 4.0);
  EXPECT_GT(e.metric("max_abs_r_unscaled"), 5.0);
  EXPECT_GT(e.metric("max_abs_u_unscaled"), 3 * e.metric("max_abs_u"));
  // Scaled (18), at every base tick (the metric) and pointwise for the yaw rate against r_d.
  EXPECT_LE(e.metric("max_abs_u"), u_bound + 1e-9);
  const Log& L = e.L();
  L.each(0, 1e9, [&](std::size_t i) {
    ASSERT_LE(std::abs(L["tracker_scaled/lyap.u[1]"][i] - L["tracker_scaled/reference.rates[1]"][i]),
              r_margin + 1e-9)
        << "t = " << L.t()[i];
  });
  EXPECT_GT(e.metric("max_abs_u"), 1.0);  // the bound is reached (paper: about 1 m/s)
  // lambda > 1 from the start while V > c, then the law is (6) again.
  EXPECT_GT(L["tracker_scaled/lambda.lambda[0]"].front(), 5.0);
  EXPECT_GT(e.metric("lambda_active_s"), 5.0);
  EXPECT_LT(e.metric("lambda_active_s"), 40.0);
  EXPECT_DOUBLE_EQ(L.at("tracker_scaled/lambda.lambda[0]", 60), 1.0);
  // Both reach the reference; the unscaled robot first ("reached the reference trajectory faster"). On the path
  // the error is below 1 cm (9 mm where the 10 Hz base lags the turns); where the reference stops dead at its end (166.75 s) the base brakes from 0.7 m/s at
  // 3 m/s^2 in 0.1 s updates (0.4, 0.1, 0 m/s: plant.base_limiter) and the robot overshoots by 0.087 m
  // (u_d^2 / (2 a) = 0.082 m of braking distance alone), so the whole-run metric is bounded by that.
  EXPECT_LT(L.max("tracking_scaled.e_xy[0]", 40, 166.7), 0.01);
  EXPECT_LT(L.max("tracking_unscaled.e_xy[0]", 40, 166.7), 0.01);
  EXPECT_LT(e.metric("e_xy_max_after_40s"), 0.1);
  EXPECT_LT(e.metric("e_xy_max_unscaled_after_40s"), 0.1);
  const double t_unscaled =
      L.first(0, 1e9, [&](std::size_t i) { return L["tracking_unscaled.e_xy[0]"][i] < 1.0; });
  const double t_scaled = L.first(0, 1e9, [&](std::size_t i) { return L["tracking_scaled.e_xy[0]"][i] < 1.0; });
  EXPECT_LT(t_unscaled, t_scaled);
}

// Exp 1A (Fig. 9): no time scaling; the operator's stops leave the reference running away, and after a release
// the robot cuts through a tree row.
TEST(Experiments, Exp1aOperatorStopsAndTheRobotShortcutsThroughATreeRowAfterARelease) {
  const Experiment e = run_experiment("exp1a");
  expect_stopped(e, 25, 40, "stop 1");
  expect_stopped(e, 70, 80, "stop 2");
  expect_stopped(e, 140, 160, "stop 3");
  EXPECT_EQ(e.metric("time_scale_active_s"), 0.0);  // the reference keeps evolving
  EXPECT_GT(e.metric("e_xy_at_release1"), 5.0);     // 15 s at 0.7 m/s behind
  EXPECT_GT(e.metric("row_crossings"), 0.0);
  const Log& L = e.L();
  const double t_cross = L.first(0, 1e9, [&](std::size_t i) { return L["rows.crossings[0]"][i] > 0; });
  EXPECT_GT(t_cross, 40.0) << "the first crossing comes after the first release";
}

// Exp 1B (Fig. 10): the same with time scaling and longer stops: the reference waits, no shortcuts.
TEST(Experiments, Exp1bWithTimeScalingTheRobotNeverCrossesATreeRow) {
  const Experiment e = run_experiment("exp1b");
  expect_stopped(e, 25, 50, "stop 1");
  expect_stopped(e, 85, 100, "stop 2");
  expect_stopped(e, 170, 215, "stop 3");
  EXPECT_EQ(e.metric("row_crossings"), 0.0);
  EXPECT_GT(e.metric("min_row_clearance"), 0.5);
  // The reference waits: epsilon ~ 0 and the error below e_max = 4 m through the 45 s stop.
  EXPECT_LT(e.L().at("controller/tracker/time_scale.epsilon[0]", 214), 0.1);
  EXPECT_LT(e.metric("e_xy_max_stop3"), 4.0);
  EXPECT_GT(e.metric("time_scale_active_s"), 50.0);
  expect_completed(e, "exp1b");
}

// An operator holding the stick at rest brings the robot to a stop (Exp 1B's first 25 s hold; the Exp 1A, 1B and 8
// tests assert the same for every hold, without time scaling and in the field re-enactment too): slower than
// 0.1 m/s after 3 s, and less than 2 m travelled in the 21.5 s from then to the release.
TEST(Experiments, OperatorHoldingTheStickAtRestStopsTheRobot) {
  const Experiment e = run_experiment("exp1b", {"clock.duration=60"}, "stop");
  expect_stopped(e, 25, 50, "exp1b, 25-50 s");
  EXPECT_LT(std::hypot(e.L().at("robot.pose[0]", 49.5) - e.L().at("robot.pose[0]", 28),
                       e.L().at("robot.pose[1]", 49.5) - e.L().at("robot.pose[1]", 28)),
            2.0);  // at most the hand's compliance, about 0.07 m/s
}

// Exp 2 (Fig. 11): no CBF; the operator (hmi.operator_model) steers around every obstacle. Each obstacle's
// closest approach is the graph's own metric (monitor.closest_pass: clearance, side +1 = passed on its right).
TEST(Experiments, Exp2TheOperatorSteersAroundEveryObstacleWithoutTheCbf) {
  const Experiment e = run_experiment("exp2");
  const Log& L = e.L();
  EXPECT_EQ(e.metric("cbf_active_s"), 0.0);
  EXPECT_EQ(L.max_abs("controller/cbf.u_o[0]"), 0.0);
  EXPECT_EQ(L.max_abs("controller/cbf.u_o[1]"), 0.0);
  EXPECT_GE(e.metric("min_obstacle_clearance"), 0.0);
  for (const auto& [name, side] : {std::pair{"moving", +1}, std::pair{"obs1", -1}, std::pair{"obs2", -1},
                                   std::pair{"obs3", +1}}) {
    const std::string n = name;
    EXPECT_GE(e.metric(n + "_clearance"), 0.0) << n;
    EXPECT_LT(e.metric(n + "_clearance"), 1.0) << n << ": not an encounter";
    EXPECT_EQ(e.metric(n + "_side"), side) << n;
  }
  // The right-side passes (intents 0 and 8) show the operator's roll against the automatic turn (Fig. 11), while
  // the pass is held (its active window, and the reaction delay after it).
  for (const auto& [name, intent] : {std::pair{"moving obstacle", 0}, std::pair{"Obs3", 8}}) {
    const auto [from, until] = intent_window(L, intent);
    ASSERT_FALSE(std::isnan(from)) << name << ": the pass never started";
    EXPECT_TRUE(roll_opposes_automatic_turn(L, from, until + 0.3)) << name;
  }
  EXPECT_EQ(e.metric("row_crossings"), 0.0);
  expect_completed(e, "exp2");
}

// Exp 2A (Fig. 12): with the CBF. Its automatic avoidances (moving obstacle 1, Obs1, moving obstacle 2) keep the
// clearance (48) >= 0; the operator forces the avoidances of Obs2 and Obs3 to the right.
TEST(Experiments, Exp2aCbfAvoidancesKeepClearanceAndTheOperatorPassesObs2AndObs3OnTheRight) {
  const Experiment e = run_experiment("exp2a");
  const Log& L = e.L();
  EXPECT_GE(e.metric("min_obstacle_clearance"), 0.0);  // every base tick, automatic and manual avoidances
  EXPECT_GE(e.metric("min_dis2obs"), 0.0);
  // Automatic: the stick is released (no grip) while the CBF acts.
  struct Case {
    const char* name;
    int slot;
    double from, until;
  };
  for (const Case& c :
       {Case{"moving obstacle 1", 3, 5, 35}, Case{"Obs1", 0, 35, 50}, Case{"moving obstacle 2", 4, 55, 70}}) {
    const Pass p = closest_pass(L, c.slot, c.from, c.until);
    EXPECT_GE(p.clearance, 0.0) << c.name;
    EXPECT_LT(p.clearance, 1.0) << c.name << ": not an encounter";
    EXPECT_EQ(L.max("operator.hand[0]", c.from, c.until), 0.0) << c.name << ": the operator touched the stick";
    EXPECT_GT(L.max("controller/cbf.active[0]", c.from, c.until), 0.0) << c.name << ": the CBF did not act";
  }
  // The CBF's default side, left, for the obstacle ahead in the same direction and the static one.
  EXPECT_EQ(closest_pass(L, 3, 5, 35).side, -1) << "moving obstacle 1";
  EXPECT_EQ(closest_pass(L, 0, 35, 50).side, -1) << "Obs1";
  // Moving obstacle 2 comes head-on at 1 m/s: the CBF backs the robot off and its turn reverses (D6), so the
  // robot ends up on the obstacle's other side (docs/paper.md, "Experiments", Exp 2A). Only the clearance is
  // claimed. Manual (hmi.operator_model): Obs2 (intent 0, the turn round the row end) and Obs3 (intent 3, the pass)
  // on their right, against the CBF's left turn, with the operator's grip on the roll.
  for (const auto& [name, slot, intent] : {std::tuple{"Obs2", 1, 0}, std::tuple{"Obs3", 2, 3}}) {
    const auto [from, until] = intent_window(L, intent);
    ASSERT_FALSE(std::isnan(from)) << name << ": the operator's intent never started";
    const Pass p = closest_pass(L, slot, from, until + 2);
    EXPECT_EQ(p.side, +1) << name << " passed on the left";
    EXPECT_GE(p.clearance, 0.0) << name;
    EXPECT_GT(L.max("operator.hand[2]", p.t - 1, p.t), 0.0) << name << ": not the operator's pass";
    const std::string n = slot == 1 ? "obs2" : "obs3";  // the graph's metrics, over the whole run
    EXPECT_EQ(e.metric(n + "_side"), 1.0) << name;
    EXPECT_GE(e.metric(n + "_clearance"), 0.0) << name;
  }
  const auto [obs3_from, obs3_until] = intent_window(L, 3);
  EXPECT_TRUE(roll_opposes_automatic_turn(L, obs3_from, obs3_until + 0.3)) << "Obs3";
  EXPECT_EQ(e.metric("row_crossings"), 0.0);
  expect_completed(e, "exp2a");
}

// An obstacle dead ahead in an aisle does not deadlock the CBF with the experiments' tuning: the robot gets past
// it and back onto the reference (Exp 1B's graph with one cone at the aisle centre and no operator).
TEST(Experiments, ObstacleDeadAheadInAnAisleDoesNotDeadlock) {
  const Experiment e =
      run_experiment("exp1b",
                     {"clock.duration=60", "operator.intents=[]", "obstacles.static=[[10, 0, 0.6]]",
                      "controller/cbf.enabled=true", "controller/cbf.K=1.0", "controller/cbf.C=0.2",
                      "controller/cbf.k_cbf=4.0", "controller/cbf.r_max=0.5", "controller/cbf.rate_fraction=0.8"},
                     "dead_ahead");
  const Log& L = e.L();
  const Pass p = closest_pass(
      L, [](std::size_t) { return 10.0; }, [](std::size_t) { return 0.0; }, 0, 60);
  EXPECT_GE(e.metric("min_obstacle_clearance"), 0.0);
  EXPECT_LT(p.clearance, 0.5);
  EXPECT_EQ(p.side, -1);  // the CBF's default side
  const double t_past = L.first(0, 60, [&](std::size_t i) { return L["robot.pose[0]"][i] > 12; });
  EXPECT_LT(t_past, 30.0) << "stuck in front of the cone";
  EXPECT_LT(std::abs(L.at("robot.pose[1]", 35)), 0.1) << "not back on the aisle centre";
  EXPECT_EQ(e.metric("row_crossings"), 0.0);
}

// The same graph gives the same signals.csv, bit for bit (seeded disturbance and sensor noise included).
TEST(Experiments, RunsAreDeterministic) {
  for (const char* name : {"exp2a", "exp8"}) {
    const Experiment a = run_experiment(name, {}, "a");
    const Experiment b = run_experiment(name, {}, "b");
    const std::string sa = read_file(a.dir / "signals.csv");
    EXPECT_GT(sa.size(), 100000u) << name;
    EXPECT_EQ(sa, read_file(b.dir / "signals.csv")) << name;
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Field experiments re-enacted (Sec. VI-B): Table III gains, GNSS/IMU, disturbance C_d = 0.1.

// Exp 5 and 6 (Fig. 15): e_xy about 0.1-0.2 m on the straights (true pose against the reference, RMS over each
// straight; the paper's numbers come from the RTK pose), V never above c = 0.8 (lambda inactive), the serpentine
// completed, no tree row touched.
void expect_field_tracking(const char* name) {
  const Experiment e = run_experiment(name);
  for (const char* m : {"e_xy_rms_straight1", "e_xy_rms_straight2", "e_xy_rms_straight3", "e_xy_rms_straight4"}) {
    EXPECT_GT(e.metric(m), 0.02) << name << " " << m;
    EXPECT_LT(e.metric(m), 0.2) << name << " " << m;
  }
  for (const char* m : {"e_xy_max_straight1", "e_xy_max_straight2", "e_xy_max_straight3", "e_xy_max_straight4"})
    EXPECT_LT(e.metric(m), 0.3) << name << " " << m;
  EXPECT_LT(e.metric("e_xy_max"), 0.4) << name;
  EXPECT_LT(e.metric("V_max"), 0.8) << name;  // "V_1 never exceeded this threshold of c = 0.8"
  EXPECT_EQ(e.metric("lambda_active_s"), 0.0) << name;
  EXPECT_EQ(e.metric("row_crossings"), 0.0) << name;
  EXPECT_GT(e.metric("min_row_clearance"), 0.3) << name;
  EXPECT_EQ(e.metric("pose_stale_s"), 0.0) << name;
  expect_completed(e, name, kFieldEndY);
}
TEST(Experiments, Exp5FieldUnscaledTrackingErrorOnTheStraights) { expect_field_tracking("exp5"); }
TEST(Experiments, Exp6FieldScaledTrackingErrorOnTheStraights) { expect_field_tracking("exp6"); }

// Exp 7 (Fig. 16): the CBF alone passes all four obstacles and completes; the disturbance and the 10 Hz pose
// may push it into a safe circle by less than the field's 0.1 m. The field scene is the printed one read in NED
// (lido_field.yaml), and the CBF turns to the paper's default side, left, so every obstacle ends up on the
// robot's right (side -1), Obs2 passed on the inside of the near turn.
TEST(Experiments, Exp7FieldCbfPassesTheFieldObstaclesAndCompletes) {
  const Experiment e = run_experiment("exp7");
  const Log& L = e.L();
  EXPECT_GT(e.metric("min_obstacle_clearance"), -0.1);
  for (auto [slot, from, until] : {std::tuple{3, 5.0, 35.0}, std::tuple{0, 55.0, 75.0}, std::tuple{1, 75.0, 100.0},
                                   std::tuple{2, 140.0, 175.0}}) {
    const Pass p = closest_pass(L, slot, from, until);
    EXPECT_LT(p.clearance, 1.0) << "slot " << slot << ": not an encounter";
    EXPECT_EQ(p.side, -1) << "slot " << slot;  // turn_side: left, the paper's default
    EXPECT_GT(L.max("controller/cbf.active[0]", from, until), 0.0) << "slot " << slot;
  }
  EXPECT_EQ(e.metric("row_crossings"), 0.0);
  expect_completed(e, "exp7", kFieldEndY);
}

// Exp 8 (Figs. 17-19) on the field scene read in NED (lido_field.yaml): the CBF, turning left, passes the moving
// obstacle, Obs1 and Obs3 on its own; the operator forces Obs2 to the right, round the open outside of the near
// (left) turn, then stops the robot at t = 100 s: the automatic command rises above 1 m/s, lambda scaling and time
// scaling become active. No safe circle is entered, no tree line crossed, and the serpentine is completed.
TEST(Experiments, Exp8FieldSharedControlPassesEveryObstacleStopsAtHundredSecondsAndObs2OnTheRight) {
  const Experiment e = run_experiment("exp8");
  const Log& L = e.L();
  expect_stopped(e, 100, 115, "stop at 100 s");
  EXPECT_GT(e.metric("max_u_a_stop"), 1.0);  // "the surge control increases to u > 1 m/s"
  EXPECT_GT(L.max("controller/tracker/lambda.active[0]", 100, 115), 0.0);      // Fig. 18
  EXPECT_GT(L.max("controller/tracker/time_scale.active[0]", 100, 115), 0.0);  // Fig. 19
  EXPECT_GT(e.metric("e_xy_max_stop"), 2.0);  // "exceeding the chosen threshold of 2 m"
  EXPECT_LT(e.metric("e_xy_max_stop"), 4.0);
  EXPECT_GE(e.metric("min_obstacle_clearance"), 0.0);  // every base tick: "no collision"
  EXPECT_EQ(e.metric("row_crossings"), 0.0);           // "without colliding with tree lines"
  const Pass obs2 = closest_pass(L, 1, 75, 100);
  EXPECT_EQ(obs2.side, +1) << "Obs2 passed on the left";
  EXPECT_GE(obs2.clearance, 0.0);
  EXPECT_GT(L.max("operator.hand[2]", obs2.t - 8, obs2.t + 1), 0.0) << "Obs2: not the operator's pass";
  // On the outside of the near turn: farther from the turn's centre, the end of the middle tree line (0, -4.05),
  // than Obs2 (1.23 m).
  EXPECT_GT(std::hypot(L.at("robot.pose[0]", obs2.t), L.at("robot.pose[1]", obs2.t) + 4.05), std::hypot(1.2, 0.25))
      << "Obs2 passed inside the turn";
  for (auto [slot, from, until] : {std::tuple{3, 5.0, 35.0}, std::tuple{0, 55.0, 75.0}, std::tuple{2, 140.0, 200.0}}) {
    const Pass p = closest_pass(L, slot, from, until);
    EXPECT_LT(p.clearance, 1.0) << "slot " << slot << ": not an encounter";
    EXPECT_EQ(p.side, -1) << "slot " << slot;  // the CBF's left turn
    EXPECT_GE(p.clearance, 0.0) << "slot " << slot;
    EXPECT_GT(L.max("controller/cbf.active[0]", from, until), 0.0) << "slot " << slot << ": the CBF did not act";
    EXPECT_EQ(L.max("operator.hand[0]", from, until), 0.0) << "slot " << slot << ": the operator touched the stick";
  }
  expect_completed(e, "exp8", kFieldEndY);
}

}  // namespace
}  // namespace trellis
