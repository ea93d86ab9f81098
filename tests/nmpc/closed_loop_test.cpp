// Closed-loop behaviour of the NMPC on the exact unicycle plant: straight-line convergence from an offset start,
// circle tracking, a headland turn sharper than the yaw-rate bound, obstacles on the path (static and moving)
// avoided with clearance r_safe at every tick, and the dead-ahead deadlock of the printed formulation (the robot
// stops at the safe distance). Deterministic: the time budget is unlimited and timing is never checked.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "blocks/controller/nmpc/solver.h"
#include "tests/nmpc/sim.h"

namespace trellis::nmpc {
namespace {

struct Log {
  std::vector<double> t, error, heading_error, clearance, speed;
  std::vector<Eigen::Vector3d> x;
  std::vector<Eigen::Vector2d> u;
  int not_solved = 0, fallbacks = 0;
  double max_error_after(double t0) const {
    double e = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] >= t0) e = std::max(e, error[i]);
    }
    return e;
  }
  double max_heading_error_after(double t0) const {
    double e = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] >= t0) e = std::max(e, heading_error[i]);
    }
    return e;
  }
  double min_clearance() const {
    double c = std::numeric_limits<double>::infinity();
    for (double v : clearance) c = std::min(c, v);
    return c;
  }
};

Params deterministic() {
  Params p;
  p.time_budget = std::numeric_limits<double>::infinity();
  return p;
}

Log simulate(const Params& p, const sim::Path& path, Eigen::Vector3d x, double duration,
             const std::vector<sim::Obstacle>& obstacles = {}) {
  Solver solver(p);
  Problem pb;
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
  Log log;
  const double dt = p.call_period > 0.0 ? p.call_period : p.sample_time;
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    sim::fill_problem(p, path, t, x, u, obstacles, pb);
    const Result r = solver.solve(pb);
    log.not_solved += r.status != Status::kSolved;
    log.fallbacks += r.fallback != Fallback::kNone;
    u = r.u0;
    EXPECT_LE(std::abs(u(0)), p.u_max + 1e-12);
    EXPECT_LE(std::abs(u(1)), p.r_max + 1e-12);
    x = sim::plant_step(x, u, dt);
    const sim::RefPoint ref = path.at(t + dt);
    log.t.push_back(t + dt);
    log.x.push_back(x);
    log.u.push_back(u);
    log.speed.push_back(std::abs(u(0)));
    log.error.push_back((x.head<2>() - ref.x.head<2>()).norm());
    log.heading_error.push_back(std::abs(sim::wrap(x(2) - ref.x(2))));
    log.clearance.push_back(obstacles.empty() ? std::numeric_limits<double>::infinity()
                                              : sim::clearance(x, obstacles, t + dt));
  }
  return log;
}

TEST(NmpcClosedLoop, StraightLineFromAnOffsetStartConverges) {
  const Params p = deterministic();
  const sim::StraightLine line({0.0, 0.0}, 0.0, 0.7, 30.0);
  const Log log = simulate(p, line, {0.0, 1.0, -0.4}, 25.0);
  // The lateral error decays exponentially with a time constant of about 4 s (the Table II weights trade position
  // against input tracking, as the paper notes in Sec. VI-A7).
  EXPECT_GT(log.error.front(), 0.9);
  EXPECT_LT(log.max_error_after(12.0), 0.05);
  EXPECT_LT(log.max_error_after(20.0), 0.01);
  EXPECT_LT(log.max_heading_error_after(20.0), 0.01);
  EXPECT_EQ(log.fallbacks, 0);
  RecordProperty("max_error_after_12s_m", std::to_string(log.max_error_after(12.0)));
  RecordProperty("max_error_after_20s_m", std::to_string(log.max_error_after(20.0)));
}

TEST(NmpcClosedLoop, RealTimeIterationModeAlsoConverges) {
  Params p = deterministic();
  p.mode = Mode::kRti;
  const sim::StraightLine line({0.0, 0.0}, 0.0, 0.7, 30.0);
  const Log log = simulate(p, line, {0.0, 1.0, -0.4}, 25.0);
  EXPECT_LT(log.max_error_after(20.0), 0.01);
  EXPECT_EQ(log.fallbacks, 0);
}

TEST(NmpcClosedLoop, SolvingFasterThanTheSampleTimeShiftsTheWarmStartByTheCallPeriod) {
  // Called at 50 Hz with T_s = 0.1 s: the warm start is shifted by a fifth of a stage per call.
  Params p = deterministic();
  p.call_period = 0.02;
  const sim::StraightLine line({0.0, 0.0}, 0.0, 0.7, 30.0);
  const Log log = simulate(p, line, {0.0, 1.0, -0.4}, 25.0);
  EXPECT_LT(log.max_error_after(20.0), 0.01);
  EXPECT_EQ(log.fallbacks, 0);
}

TEST(NmpcClosedLoop, CircleIsTracked) {
  const Params p = deterministic();
  const sim::Circle circle({0.0, 0.0}, 2.0, 0.7, 40.0);  // r_d = 0.35 rad/s
  const Log log = simulate(p, circle, {0.0, -0.3, 0.2}, 36.0);
  EXPECT_LT(log.max_error_after(10.0), 0.03);
  EXPECT_LT(log.max_heading_error_after(10.0), 0.03);
  RecordProperty("max_error_after_10s_m", std::to_string(log.max_error_after(10.0)));
}

TEST(NmpcClosedLoop, HeadlandTurnSharperThanTheYawRateBoundIsRecovered) {
  // A 180-degree turn of radius 1.35 m at 0.7 m/s needs r = 0.52 rad/s > r_max = 0.5: the robot turns at the bound,
  // runs wide by a few centimetres, and is back on the next aisle.
  const Params p = deterministic();
  const sim::Serpentine path(2, 10.0, 2.7, 0.7);  // turn from t = 14.3 s to 20.3 s
  const Log log = simulate(p, path, {0.0, 0.0, 0.0}, 34.0);
  double peak_r = 0.0, max_error = 0.0;
  for (std::size_t i = 0; i < log.t.size(); ++i) {
    peak_r = std::max(peak_r, std::abs(log.u[i](1)));
    max_error = std::max(max_error, log.error[i]);
  }
  EXPECT_NEAR(peak_r, p.r_max, 1e-9);
  EXPECT_LT(max_error, 0.3);
  EXPECT_LT(log.max_error_after(28.0), 0.03);
  RecordProperty("max_error_m", std::to_string(max_error));
}

TEST(NmpcClosedLoop, StaticObstacleOnThePathIsAvoidedWithClearanceAtEveryTick) {
  // The cone is 0.35 m beside the reference line, so its safe disc (0.6 m) covers the path.
  const Params p = deterministic();
  const sim::StraightLine line({0.0, 0.0}, 0.0, 0.7, 40.0);
  const std::vector<sim::Obstacle> obstacles = {{{5.0, 0.35}, {0.0, 0.0}}};
  const Log log = simulate(p, line, {0.0, 0.0, 0.0}, 30.0, obstacles);
  EXPECT_GT(log.min_clearance(), p.r_safe - 0.02);
  EXPECT_GT(log.x.back()(0), 15.0);          // passed it
  EXPECT_LT(log.max_error_after(22.0), 0.05);  // and is back on the line
  double min_y = 0.0;
  for (const auto& x : log.x) min_y = std::min(min_y, x(1));
  EXPECT_LT(min_y, -0.2);  // went round on the free side
  RecordProperty("min_clearance_m", std::to_string(log.min_clearance()));
}

TEST(NmpcClosedLoop, MovingObstaclesAreAvoidedWithClearanceAtEveryTick) {
  // One obstacle comes head-on at 0.35 m/s, 0.3 m beside the line; one crosses the path.
  const Params p = deterministic();
  const sim::StraightLine line({0.0, 0.0}, 0.0, 0.7, 40.0);
  const std::vector<sim::Obstacle> obstacles = {{{9.0, -0.3}, {-0.35, 0.0}}, {{12.0, 3.0}, {0.0, -0.3}}};
  const Log log = simulate(p, line, {0.0, 0.0, 0.0}, 35.0, obstacles);
  EXPECT_GT(log.min_clearance(), p.r_safe - 0.02);
  EXPECT_GT(log.x.back()(0), 18.0);
  RecordProperty("min_clearance_m", std::to_string(log.min_clearance()));
}

TEST(NmpcClosedLoop, DeadAheadObstacleDeadlocksSafely) {
  // With N = 15 (1.5 s) and r_max = 0.5 rad/s the printed formulation cannot plan around a cone dead ahead: the
  // robot stops at the safe distance and stays there (docs/nmpc.md, "deadlock"). It never enters the safe disc.
  const Params p = deterministic();
  const sim::StraightLine line({0.0, 0.0}, 0.0, 0.7, 40.0);
  const std::vector<sim::Obstacle> obstacles = {{{5.0, 0.0}, {0.0, 0.0}}};
  const Log log = simulate(p, line, {0.0, 0.0, 0.0}, 20.0, obstacles);
  EXPECT_GT(log.min_clearance(), p.r_safe - 0.02);
  EXPECT_LT(log.x.back()(0), 5.0 - p.r_safe + 0.02);
  EXPECT_LT(log.speed.back(), 0.01);
}

}  // namespace
}  // namespace trellis::nmpc
