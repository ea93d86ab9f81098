// Benchmark (not a test): the safety filter's cost per control tick with 10 obstacles (two of them moving) and 5
// tree rows, the orchard of orchards/lido_field.yaml, along a closed-loop run in which an operator drives at full
// speed at the nearest obstacle (so that constraints are active and the backup is exercised). Prints the mean
// cost per tick of each of 20 batches and their median. Results in docs/performance.md.
//   build/tests/safety/safety_filter_bench

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "blocks/controller/safety/filter.h"
#include "tests/safety/filter_test_util.h"

namespace {

using namespace trellis::laws;

// One measurement with the filter at period T (each command held T).
void bench(double T) {
  const FilterParams p;
  std::vector<RowSegment> rows;
  for (int i = 0; i < 5; ++i) rows.push_back({0, 1.35 - 2.7 * i, 25, 1.35 - 2.7 * i});
  testing::Rng rng(6);
  std::vector<Obstacle> start;
  for (int i = 0; i < 8; ++i) start.push_back({rng.uniform(2, 23), -2.7 * rng.integer(0, 3) + rng.uniform(-0.3, 0.3), 0, 0, 0.6});
  start.push_back({5, 0, 0.35, 0, 0.6});
  start.push_back({20, -5.4, -0.3, 0, 0.6});
  // The operator's command at time t: the obstacles moved to t (into `set`), full yaw towards the nearest one.
  auto aim_at_nearest = [&start](const Pose2& pose, double t, double speed, ObstacleSet& set) {
    set.count = 0;
    double best = 1e9, heading = 0.0;
    for (const Obstacle& o : start) {
      Obstacle m = o;
      m.x += o.vx * t;
      m.y += o.vy * t;
      set.push(m);
      const double d = std::hypot(m.x - pose.x, m.y - pose.y);
      if (d < best) best = d, heading = std::atan2(m.y - pose.y, m.x - pose.x);
    }
    const double err = std::atan2(std::sin(heading - pose.psi), std::cos(heading - pose.psi));
    return VelocityCommand{speed, std::clamp(4.0 * err, -2.0, 2.0)};
  };
  constexpr int kBatches = 20, kTicks = 20000;
  std::vector<double> per_tick;
  long backups = 0, active = 0;
  double sink = 0.0;
  for (int b = 0; b < kBatches; ++b) {
    Pose2 pose{1.0, -2.7 * (b % 4), 0.0};
    VelocityCommand previous;
    ObstacleSet set;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < kTicks; ++k) {
      const int restart = static_cast<int>(30.0 / T);  // each obstacle's time, restarted every 30 s
      const double t = (k % restart) * T;
      if (k % restart == 0) pose = {1.0, -2.7 * (b % 4), 0.0}, previous = {};
      const VelocityCommand desired = aim_at_nearest(pose, t, 1.0, set);
      const FilterOutput f = safety_filter(pose, desired, previous, set, rows, p, T);
      backups += f.backup;
      active += f.active > 0;
      sink += f.command.u;
      pose = testing::unicycle_arc(pose, f.command, T);
      previous = f.command;
    }
    const auto t1 = std::chrono::steady_clock::now();
    // The plant step and the operator are in the loop; their cost is measured apart below and subtracted.
    per_tick.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / kTicks);
  }
  // The loop without the filter (same operator, plant and obstacle updates), to subtract.
  std::vector<double> loop_only;
  for (int b = 0; b < kBatches; ++b) {
    Pose2 pose{1.0, 0.0, 0.0};
    ObstacleSet set;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < kTicks; ++k) {
      const double t = (k % static_cast<int>(30.0 / T)) * T;
      const VelocityCommand desired = aim_at_nearest(pose, t, 0.3, set);
      sink += desired.r;
      pose = testing::unicycle_arc(pose, desired, T);
      if (std::abs(pose.x) > 30) pose = {1.0, 0.0, 0.0};
    }
    const auto t1 = std::chrono::steady_clock::now();
    loop_only.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / kTicks);
  }
  std::vector<double> sorted = per_tick, loop_sorted = loop_only;
  std::sort(sorted.begin(), sorted.end());
  std::sort(loop_sorted.begin(), loop_sorted.end());
  const double median = 0.5 * (sorted[kBatches / 2 - 1] + sorted[kBatches / 2]);
  const double loop_median = 0.5 * (loop_sorted[kBatches / 2 - 1] + loop_sorted[kBatches / 2]);
  std::printf("safety filter at T = %.2f s, 10 obstacles (2 moving) + 5 rows = 40 barriers (up to 160 half-planes), "
              "%d batches x %d ticks\n",
              T, kBatches, kTicks);
  std::printf("loop with filter: median %.3f us/tick (min %.3f, max %.3f)\n", median, sorted.front(), sorted.back());
  std::printf("loop without filter: median %.3f us/tick\n", loop_median);
  std::printf("filter: %.3f us/tick (median difference)\n", median - loop_median);
  std::printf("ticks with an active constraint: %.1f %%, on backup: %.2f %% (checksum %.3f)\n",
              100.0 * active / (kBatches * kTicks), 100.0 * backups / (kBatches * kTicks), sink);
}

}  // namespace

int main() {
  bench(0.1);   // the base's period, at which the graphs run the filter
  bench(0.01);  // the controller's 100 Hz
  return 0;
}
