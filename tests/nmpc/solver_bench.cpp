// nmpc_bench: closed-loop simulation of the orchard case (serpentine of straight aisles with 180-degree headland
// turns, reference at 0.7 m/s), with and without obstacles (static and moving), reporting the solve-time
// distribution, SQP/QP iterations, statuses, fallbacks and tracking. A benchmark, not a test: timing decides
// nothing here. Usage: nmpc_bench [--rti] [--repeat K]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <time.h>
#include <string>
#include <vector>

#include "blocks/controller/nmpc/solver.h"
#include "tests/nmpc/sim.h"

using namespace trellis::nmpc;

namespace {

struct Tick {
  double solve_us;  // wall clock, as the solver measures it
  double cpu_us;    // thread CPU time around the call (excludes time the thread was preempted)
  int sqp, qp, rows;
  Status status;
  Fallback fallback;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (static_cast<double>(v.size()) - 1.0);
  const auto i = static_cast<std::size_t>(pos);
  const double w = pos - static_cast<double>(i);
  return i + 1 < v.size() ? (1 - w) * v[i] + w * v[i + 1] : v[i];
}

void print_times(const char* label, const std::vector<double>& t) {
  if (t.empty()) {
    std::printf("  %-24s (none)\n", label);
    return;
  }
  double mean = 0.0;
  for (double x : t) mean += x;
  mean /= static_cast<double>(t.size());
  std::printf("  %-24s n %5zu  median %7.1f  mean %7.1f  p90 %7.1f  p99 %7.1f  max %7.1f us\n", label, t.size(),
              percentile(t, 0.5), mean, percentile(t, 0.9), percentile(t, 0.99),
              *std::max_element(t.begin(), t.end()));
}

bool g_trace = false;

double thread_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// duration 0: the whole serpentine plus 2 s.
void run(const char* name, const Params& p, const std::vector<sim::Obstacle>& obstacles, double duration) {
  const sim::Serpentine path(4, 25.0, 2.7, 0.7);
  Solver solver(p);
  Problem pb;
  Eigen::Vector3d x(0.0, 0.0, 0.0);
  Eigen::Vector2d u(0.0, 0.0);
  std::vector<Tick> ticks;
  double max_multiplier = 0.0, worst_soft = 0.0, min_clear_between = 1e9;
  int max_rows = 0, soft_optima = 0;
  double err2 = 0.0, err_max = 0.0, min_clear = 1e9, peak_u = 0.0, peak_r = 0.0, err_straight_max = 0.0;
  const int steps = static_cast<int>(((duration > 0.0 ? duration : path.duration() + 2.0)) / p.sample_time);
  for (int tick = 0; tick < steps; ++tick) {
    const double t = tick * p.sample_time;
    sim::fill_problem(p, path, t, x, u, obstacles, pb);
    const double c0 = thread_cpu_seconds();
    const Result r = solver.solve(pb);
    const double cpu = thread_cpu_seconds() - c0;
    max_rows = std::max(max_rows, r.num_constraints);
    if (r.status == Status::kSolved && r.fallback == Fallback::kNone && r.num_constraints > 0) {
      if (r.max_violation <= 1e-6) {
        max_multiplier = std::max(max_multiplier, solver.qp().lambda_rows().maxCoeff());
      } else {
        ++soft_optima;
        worst_soft = std::max(worst_soft, r.max_violation);
      }
    }
    ticks.push_back({r.solve_time * 1e6, cpu * 1e6, r.sqp_iterations, r.qp_iterations, r.num_constraints, r.status,
                     r.fallback});
    u = r.u0;
    peak_u = std::max(peak_u, std::abs(u(0)));
    peak_r = std::max(peak_r, std::abs(u(1)));
    if (!obstacles.empty()) {  // clearance between the ticks, on a 10 ms grid
      for (int i = 1; i < 10; ++i) {
        const double ti = 0.1 * i * p.sample_time;
        min_clear_between = std::min(min_clear_between, sim::clearance(sim::plant_step(x, u, ti), obstacles, t + ti));
      }
    }
    x = sim::plant_step(x, u, p.sample_time);
    const double tn = t + p.sample_time;
    const sim::RefPoint ref = path.at(tn);
    const double e = (x.head<2>() - ref.x.head<2>()).norm();
    if (g_trace) {
      std::printf("t %6.1f x %7.3f %7.3f %6.3f ref %7.3f %7.3f u %6.3f %6.3f e %6.3f %s %s sqp %d qp %d rows %d "
                  "%.0fus clear %.3f viol %.4f\n",
                  tn, x(0), x(1), x(2), ref.x(0), ref.x(1), u(0), u(1), e, to_string(r.status),
                  to_string(r.fallback), r.sqp_iterations, r.qp_iterations, r.num_constraints, r.solve_time * 1e6,
                  obstacles.empty() ? 0.0 : sim::clearance(x, obstacles, tn), r.max_violation);
    }
    err2 += e * e;
    err_max = std::max(err_max, e);
    if (std::abs(ref.u(1)) < 1e-9 && tn > 10.0) err_straight_max = std::max(err_straight_max, e);
    if (!obstacles.empty()) min_clear = std::min(min_clear, sim::clearance(x, obstacles, tn));
  }
  std::vector<double> all, active, idle, cpu_all, cpu_active;
  std::map<std::string, int> statuses;
  int fallbacks = 0, sqp_max = 0, qp_max = 0;
  double sqp_sum = 0, qp_sum = 0;
  for (const Tick& k : ticks) {
    all.push_back(k.solve_us);
    (k.rows > 0 ? active : idle).push_back(k.solve_us);
    cpu_all.push_back(k.cpu_us);
    if (k.rows > 0) cpu_active.push_back(k.cpu_us);
    statuses[to_string(k.status)]++;
    fallbacks += k.fallback != Fallback::kNone;
    sqp_max = std::max(sqp_max, k.sqp);
    qp_max = std::max(qp_max, k.qp);
    sqp_sum += k.sqp;
    qp_sum += k.qp;
  }
  std::printf("%s  [mode %s, %zu ticks at %.0f Hz]\n", name, to_string(p.mode), ticks.size(), 1.0 / p.sample_time);
  print_times("wall, all ticks", all);
  print_times("cpu,  all ticks", cpu_all);
  if (!obstacles.empty()) {
    print_times("wall, obstacle rows > 0", active);
    print_times("cpu,  obstacle rows > 0", cpu_active);
    print_times("wall, no obstacle rows", idle);
  }
  std::printf("  SQP iterations mean %.2f max %d;  QP (IPM) iterations per call mean %.1f max %d\n",
              sqp_sum / static_cast<double>(ticks.size()), sqp_max, qp_sum / static_cast<double>(ticks.size()), qp_max);
  if (!obstacles.empty()) {
    std::printf("  obstacle rows max %d; largest obstacle multiplier at a converged, feasible solve %.1f (penalty "
                "%.0f); converged solves with a clearance deficit left %d (worst %.3f m)\n",
                max_rows, max_multiplier, p.obstacle_penalty, soft_optima, worst_soft);
  }
  std::printf("  statuses:");
  for (const auto& [s, n] : statuses) std::printf(" %s %d", s.c_str(), n);
  std::printf(";  fallbacks %d (counters: shifted %lld, stop %lld)\n", fallbacks, solver.counters().fallbacks_shifted,
              solver.counters().fallbacks_stop);
  std::printf("  tracking: RMS %.3f m, max %.3f m (max on straights after 10 s: %.3f m); peak |u| %.3f m/s, "
              "|r| %.3f rad/s", std::sqrt(err2 / static_cast<double>(ticks.size())), err_max, err_straight_max,
              peak_u, peak_r);
  if (!obstacles.empty()) {
    std::printf("; min clearance %.3f m at the ticks, %.3f m between them (r_safe %.2f)", min_clear,
                std::min(min_clear, min_clear_between), p.r_safe);
  }
  std::printf("\n\n");
}

// Which lateral cone offsets the printed formulation passes, per horizon: straight line at 0.7 m/s, a cone at
// (5, offset), 25 s of closed loop.
void deadlock_study(Params p) {
  std::printf("deadlock study: straight line at 0.7 m/s, cone at (5 m, offset), 25 s\n");
  std::printf("  %4s %8s %8s %12s %12s %14s\n", "N", "offset", "passed", "min clear", "final x", "cpu median us");
  for (int N : {15, 20, 30}) {
    for (double offset : {0.0, 0.1, 0.2, 0.3, 0.35, 0.4, 0.45, 0.5}) {
      p.horizon = N;
      p.time_budget = std::numeric_limits<double>::infinity();
      Solver solver(p);
      const sim::StraightLine line({0.0, 0.0}, 0.0, 0.7, 40.0);
      const std::vector<sim::Obstacle> obstacles = {{{5.0, offset}, {0.0, 0.0}}};
      Problem pb;
      Eigen::Vector3d x(0.0, 0.0, 0.0);
      Eigen::Vector2d u(0.0, 0.0);
      double min_clear = 1e9;
      std::vector<double> cpu;
      for (int k = 0; k < 250; ++k) {
        sim::fill_problem(p, line, k * p.sample_time, x, u, obstacles, pb);
        const double c0 = thread_cpu_seconds();
        u = solver.solve(pb).u0;
        cpu.push_back((thread_cpu_seconds() - c0) * 1e6);
        x = sim::plant_step(x, u, p.sample_time);
        min_clear = std::min(min_clear, sim::clearance(x, obstacles, 0.0));
      }
      std::printf("  %4d %8.2f %8s %12.3f %12.2f %14.1f\n", N, offset, x(0) > 10.0 ? "yes" : "stuck", min_clear,
                  x(0), percentile(cpu, 0.5));
    }
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  Params p;
  int repeat = 1;
  bool study = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() { return i + 1 < argc ? std::atof(argv[++i]) : 0.0; };
    if (a == "--rti") p.mode = Mode::kRti;
    else if (a == "--trace") g_trace = true;
    else if (a == "--repeat") repeat = static_cast<int>(next());
    else if (a == "--step-tolerance") p.step_tolerance = next();
    else if (a == "--qp-tolerance") p.qp_tolerance = next();
    else if (a == "--max-sqp") p.max_sqp_iterations = static_cast<int>(next());
    else if (a == "--budget") p.time_budget = next();
    else if (a == "--penalty") p.obstacle_penalty = next();
    else if (a == "--deadlock-study") study = true;
    else if (a == "--gauss-newton") p.hessian = HessianKind::kGaussNewton;
    else {
      std::fprintf(stderr,
                   "usage: nmpc_bench [--rti] [--trace] [--repeat K] [--step-tolerance X] [--qp-tolerance X] "
                   "[--max-sqp K] [--budget S] [--penalty W] [--gauss-newton] [--deadlock-study]\n");
      return 2;
    }
  }
  const std::string errors = p.validate();
  if (!errors.empty()) {
    std::fprintf(stderr, "%s\n", errors.c_str());
    return 2;
  }
  // Orchard: 4 aisles of 25 m, 2.7 m apart (five tree rows), reference 0.7 m/s, 180-degree headland turns of
  // radius 1.35 m (they need 0.52 rad/s > r_max). Obstacles after the paper's Exp 2A / Exp 7, placed on this
  // serpentine: static cones in aisles 1 and 2 and at the first headland turn, one obstacle moving along +X at
  // 0.35 m/s in aisle 3 (the robot overtakes it), one at 1.0 m/s towards the robot in aisle 4.
  // "beside": the cones stand 0.45 m off the aisle centre line, so each safe disc (0.6 m) still covers the path.
  // "centred": on the centre line, as in the field (the printed NMPC deadlocks in front of the first cone; only
  // the first aisle is simulated).
  const double off = 0.45;
  const std::vector<sim::Obstacle> beside = {
      {{10.0, off}, {0.0, 0.0}},
      {{26.1, 1.35 + off}, {0.0, 0.0}},
      {{15.0, 2.7 - off}, {0.0, 0.0}},
      {{-24.2, 5.4 + off}, {0.35, 0.0}},
      {{-131.6, 8.1 - off}, {1.0, 0.0}},
  };
  const std::vector<sim::Obstacle> centred = {{{10.0, 0.0}, {0.0, 0.0}}};
  std::printf("nmpc_bench: N %d, T_s %.2f s, N_sub %d, mode %s, Hessian %s, max %d SQP iterations, step tolerance "
              "%.0e, QP tolerance %.0e, budget %.1f ms\n\n",
              p.horizon, p.sample_time, p.substeps, to_string(p.mode), to_string(p.hessian), p.max_sqp_iterations,
              p.step_tolerance, p.qp_tolerance, p.time_budget * 1e3);
  if (study) {
    deadlock_study(p);
    return 0;
  }
  for (int r = 0; r < repeat; ++r) {
    run("orchard, no obstacles", p, {}, 0.0);
    run("orchard, 3 static + 2 moving obstacles beside the centre line", p, beside, 0.0);
    run("first aisle, cone on the centre line (deadlock)", p, centred, 30.0);
  }
  return 0;
}
