// The filter's guarantee in closed loop: seeded random orchard and open-field scenes, the ideal unicycle (exact
// arcs) behind a limiter at the Husky's limits, driven by operators who command full speed straight ahead, at the
// nearest obstacle, into the nearest row, or at random. The robot's centre must never enter a safe circle and its
// 1 m x 1 m footprint never touch a row (checked independently of the barriers, at five points of every tick).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "blocks/controller/safety/filter.h"
#include "tests/safety/filter_test_util.h"

namespace trellis::laws {
namespace {

using testing::Rng;

constexpr double kPeriod = 0.01;      // the controller's 100 Hz
constexpr double kBasePeriod = 0.1;   // the Husky base's 10 Hz hold, the period the graphs' filter runs at

enum class Operator { straight, at_obstacle, at_row, random };

struct Scene {
  std::vector<Obstacle> obstacles;  // at t = 0; each moves with its velocity
  std::vector<RowSegment> rows;
  Pose2 start;
};

struct Outcome {
  double min_clearance = kInf;  // min over time and obstacles of |centre - o| - r_safe [m]
  int overlaps = 0;             // checks at which the footprint touched a row
  int backups = 0;              // ticks on the backup
  VelocityCommand last;         // the command at the end
  double travelled = 0.0;       // path length of the centre [m]
};

Obstacle at_time(const Obstacle& o, double t) {
  Obstacle m = o;
  m.x += o.vx * t;
  m.y += o.vy * t;
  return m;
}

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// The operator's command: full speed, steering (2 rad/s per rad of heading error, saturated) toward its goal.
VelocityCommand operator_command(Operator op, const Scene& s, const Pose2& p, double t, double period, Rng& rng,
                                 VelocityCommand& held) {
  const auto toward = [&](double heading) {
    return VelocityCommand{1.0, std::clamp(4.0 * wrap(heading - p.psi), -2.0, 2.0)};
  };
  switch (op) {
    case Operator::straight:
      return {1.0, 0.0};
    case Operator::at_obstacle: {
      double best = kInf, heading = p.psi;
      for (const Obstacle& o0 : s.obstacles) {
        const Obstacle o = at_time(o0, t);
        const double d = std::hypot(o.x - p.x, o.y - p.y);
        if (d < best) best = d, heading = std::atan2(o.y - p.y, o.x - p.x);
      }
      return toward(heading);
    }
    case Operator::at_row: {
      double best = kInf, heading = p.psi;
      for (const RowSegment& r : s.rows) {
        const double dx = r.x1 - r.x0, dy = r.y1 - r.y0, len2 = dx * dx + dy * dy;
        const double k = std::clamp(((p.x - r.x0) * dx + (p.y - r.y0) * dy) / len2, 0.0, 1.0);
        const double qx = r.x0 + k * dx, qy = r.y0 + k * dy, d = std::hypot(qx - p.x, qy - p.y);
        if (d < best) best = d, heading = std::atan2(qy - p.y, qx - p.x);
      }
      return toward(heading);
    }
    case Operator::random:
      if (rng.uniform(0, 1) < period / 1.5) held = {rng.uniform(-1, 1), rng.uniform(-2, 2)};
      return held;
  }
  return {};
}

Outcome run(const Scene& s, Operator op, unsigned seed, double duration, double period = kPeriod) {
  const FilterParams p;
  Rng rng(seed);
  Outcome out;
  Pose2 pose = s.start;
  VelocityCommand previous, held{1.0, 0.0};
  ObstacleSet set;
  const int ticks = static_cast<int>(std::lround(duration / period));
  for (int k = 0; k < ticks; ++k) {
    const double t = k * period;
    set.count = 0;
    for (const Obstacle& o : s.obstacles) set.push(at_time(o, t));
    const VelocityCommand desired = operator_command(op, s, pose, t, period, rng, held);
    const FilterOutput f = safety_filter(pose, desired, previous, set, s.rows, p, period);
    out.backups += f.backup ? 1 : 0;
    const VelocityCommand executed = testing::limited(f.command, previous, p, period);
    for (int sub = 1; sub <= 5; ++sub) {
      const double dt = period * sub / 5.0;
      const Pose2 q = testing::unicycle_arc(pose, executed, dt);
      for (const Obstacle& o0 : s.obstacles) {
        const Obstacle o = at_time(o0, t + dt);
        out.min_clearance = std::min(out.min_clearance, std::hypot(q.x - o.x, q.y - o.y) - o.r_safe);
      }
      for (const RowSegment& r : s.rows) out.overlaps += testing::footprint_overlaps(q, p.length, p.width, r) ? 1 : 0;
    }
    out.travelled += std::abs(executed.u) * period;
    pose = testing::unicycle_arc(pose, executed, period);
    previous = executed;
  }
  out.last = previous;
  return out;
}

// Five 25 m tree rows 2.7 m apart (the LIDO aisles), 2-6 static cones with 0.6 m safe circles in the aisles and
// headlands, the robot at rest in an aisle heading roughly along it.
Scene orchard(Rng& rng) {
  Scene s;
  for (int i = 0; i < 5; ++i) s.rows.push_back({0, 1.35 - 2.7 * i, 25, 1.35 - 2.7 * i});
  const int aisle = rng.integer(0, 3);
  s.start = {rng.uniform(2, 20), -2.7 * aisle + rng.uniform(-0.3, 0.3),
             (rng.uniform(0, 1) < 0.5 ? 0.0 : M_PI) + rng.uniform(-0.3, 0.3)};
  const int n = rng.integer(2, 6);
  while (static_cast<int>(s.obstacles.size()) < n) {
    const Obstacle o{rng.uniform(-3, 28), rng.uniform(-11, 3), 0, 0, 0.6};
    if (std::hypot(o.x - s.start.x, o.y - s.start.y) > 1.2) s.obstacles.push_back(o);
  }
  return s;
}

// An open field with 3-8 cones and 1-2 obstacles crossing at 0.2-0.5 m/s (below the robot's 1 m/s) that start
// out of reach, 4-8 m away, on straight paths that keep 2.5 m from every cone over the run: the robot has room to
// give way (docs/safety.md, the guarantee's assumptions; a cone beside a moving obstacle's path can pin the robot).
Scene open_field(Rng& rng) {
  Scene s;
  s.start = {0, 0, rng.uniform(-M_PI, M_PI)};
  const int n = rng.integer(3, 8);
  while (static_cast<int>(s.obstacles.size()) < n) {
    const Obstacle o{rng.uniform(-8, 8), rng.uniform(-8, 8), 0, 0, rng.uniform(0.3, 0.8)};
    if (std::hypot(o.x, o.y) > 1.5) s.obstacles.push_back(o);
  }
  const std::size_t cones = s.obstacles.size();
  const auto clear_of_cones = [&](const Obstacle& m) {
    for (double t = 0; t <= 30.0; t += 0.1)
      for (std::size_t i = 0; i < cones; ++i)
        if (std::hypot(m.x + m.vx * t - s.obstacles[i].x, m.y + m.vy * t - s.obstacles[i].y) < 2.5) return false;
    return true;
  };
  for (int m = rng.integer(1, 2); m > 0;) {
    const double a = rng.uniform(-M_PI, M_PI), d = rng.uniform(4, 8), speed = rng.uniform(0.2, 0.5);
    const double heading = a + M_PI + rng.uniform(-0.5, 0.5);  // roughly toward the robot's start
    const Obstacle o{d * std::cos(a), d * std::sin(a), speed * std::cos(heading), speed * std::sin(heading), 0.6};
    if (clear_of_cones(o)) s.obstacles.push_back(o), --m;
  }
  return s;
}

void expect_safe(const Outcome& o, const char* family, int n, Operator op) {
  EXPECT_GE(o.min_clearance, -1e-9) << family << " scene " << n << ", operator " << static_cast<int>(op);
  EXPECT_EQ(o.overlaps, 0) << family << " scene " << n << ", operator " << static_cast<int>(op);
}

void expect_orchard_scenes_safe(double period, unsigned seed) {
  Rng rng(seed);
  int backups = 0;
  double travelled = 0.0;
  for (int n = 0; n < 40; ++n) {
    const Scene s = orchard(rng);
    for (const Operator op : {Operator::straight, Operator::at_obstacle, Operator::at_row, Operator::random}) {
      const Outcome o = run(s, op, 100 + n, 20.0, period);
      expect_safe(o, "orchard", n, op);
      backups += o.backups;
      travelled += o.travelled;
    }
  }
  // The robot does move: the filter is not safe by standing still.
  EXPECT_GT(travelled / 160, 3.0);
  ::testing::Test::RecordProperty("backup_ticks", backups);
}

TEST(FilterClosedLoop, OrchardScenesNeverEnterASafeCircleOrTouchARow) { expect_orchard_scenes_safe(kPeriod, 2026); }

// The same with the filter at the base's period, each command held 0.1 s (the graphs' configuration).
TEST(FilterClosedLoop, OrchardScenesAtTheBasesPeriodNeverEnterASafeCircleOrTouchARow) {
  expect_orchard_scenes_safe(kBasePeriod, 2028);
}

TEST(FilterClosedLoop, OpenFieldScenesWithMovingObstaclesNeverEnterASafeCircle) {
  Rng rng(2027);
  for (int n = 0; n < 60; ++n) {
    const Scene s = open_field(rng);
    for (const Operator op : {Operator::straight, Operator::at_obstacle, Operator::random}) {
      expect_safe(run(s, op, 200 + n, 30.0), "open field", n, op);
    }
  }
}

// An aisle closed by a cone whose safe circle spans it: the robot, commanded at full speed into it, slides
// along the circle and the row until no way past is left, and ends stopped in front of it and safe (at the
// base's period, the graphs' configuration: at 100 Hz one period's rate step from rest, 0.03 m/s, is below the
// least motion that counts as a way past, docs/safety.md "Liveness").
TEST(FilterClosedLoop, WithNoPassageTheRobotEndsStoppedAndSafe) {
  Scene s;
  s.rows = {{0, 1.35, 25, 1.35}, {0, -1.35, 25, -1.35}};
  s.obstacles = {{10, 0, 0, 0, 0.9}};
  s.start = {2, 0, 0};
  const Outcome o = run(s, Operator::straight, 1, 30.0, kBasePeriod);
  expect_safe(o, "closed aisle", 0, Operator::straight);
  EXPECT_NEAR(o.last.u, 0.0, 1e-9);
  EXPECT_NEAR(o.last.r, 0.0, 1e-9);
  EXPECT_GT(o.travelled, 6.0);  // it drove most of the way before stopping
}

}  // namespace
}  // namespace trellis::laws
