// monitor.tracking_error (47), monitor.obstacle_distance (48), monitor.tree_rows, monitor.limits.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>

#include "blocks/monitor/monitors.h"
#include "blocks/world/scene/orchard_geometry.h"
#include "runtime/block_harness.h"

namespace trellis {
namespace {

constexpr double kPi = std::numbers::pi;
using laws::Segment;

TEST(WorldTrackingError, Eq47) {
  BlockHarness b("monitor.tracking_error");
  b.initialize();
  b.set_input("position", {4.0, 6.0});
  b.set_input("reference", {1.0, 2.0});
  b.step(0.0);
  EXPECT_DOUBLE_EQ(b.output("e_xy")[0], 5.0);
  EXPECT_EQ(b.output("error")[0], 3.0);
  EXPECT_EQ(b.output("error")[1], 4.0);
  EXPECT_DOUBLE_EQ(laws::position_error_norm(0, 0, -1e-3, 0), 1e-3);
  EXPECT_TRUE(std::isnan(laws::position_error_norm(std::nan(""), 0, 0, 0)));
}

TEST(WorldObstacleDistance, ClearanceIsNegativeInsideAndQHasItsSign) {
  BlockHarness b("monitor.obstacle_distance", "{}", {.input_widths = {{"obstacles", 15}}});
  b.initialize();
  // Two present obstacles and an absent slot (r_safe = 0) right at the robot.
  b.set_input("obstacles", {0, 0, 0, 0, 0.6, 3, 0, 0.35, 0, 0.6, 0.5, 0, 0, 0, 0});
  b.set_input("active", {1.0});
  b.set_input("position", {0.5, 0.0});  // 0.1 m inside obstacle 0's safe circle
  b.step(0.0);
  EXPECT_NEAR(b.output("clearance")[0], -0.1, 1e-15);
  EXPECT_NEAR(b.output("q")[0], 0.25 - 0.36, 1e-15);
  EXPECT_NEAR(b.output("dis2obs")[0], 0.25 - 0.36, 1e-15);
  EXPECT_EQ(b.output("nearest")[0], 0.0);
  b.set_input("position", {2.0, 0.0});  // 0.4 m outside obstacle 1's
  b.step(0.1);
  EXPECT_EQ(b.output("nearest")[0], 1.0);
  EXPECT_NEAR(b.output("clearance")[0], 0.4, 1e-15);
  EXPECT_NEAR(b.output("q")[0], 0.4 * (0.4 + 2 * 0.6), 1e-15);  // q = c (c + 2 r)
  b.set_input("active", {0.0});
  b.step(0.2);
  EXPECT_EQ(b.output("dis2obs")[0], 0.0);  // (48): 0 while I <= J
  EXPECT_NEAR(b.output("clearance")[0], 0.4, 1e-15);
  b.set_input("position", {0.6, 0.0});  // on the circle: all three are 0
  b.set_input("active", {1.0});
  b.step(0.3);
  EXPECT_NEAR(b.output("clearance")[0], 0.0, 1e-15);
  EXPECT_NEAR(b.output("dis2obs")[0], 0.0, 1e-15);
}

TEST(WorldObstacleDistance, NearestIsBySmallestClearance) {
  // With unequal radii the obstacle with the smallest clearance need not have the smallest q.
  const double o[] = {2.0, 0, 0, 0, 1.5,   // d = 2, c = 0.5, q = 1.75
                      -1.2, 0, 0, 0, 0.6}; // d = 1.2, c = 0.6, q = 1.08
  const auto n = laws::nearest_obstacle({0, 0}, o);
  EXPECT_EQ(n.index, 0);
  EXPECT_NEAR(n.clearance, 0.5, 1e-15);
  EXPECT_NEAR(n.q, 1.75, 1e-15);
}

TEST(WorldObstacleDistance, NoObstaclePresentAndNonFiniteInput) {
  BlockHarness b("monitor.obstacle_distance", "{}", {.input_widths = {{"obstacles", 10}}});
  b.initialize();
  b.set_input("obstacles", {1, 1, 0, 0, 0, std::nan(""), 0, 0, 0, 0.6});
  b.set_input("active", {1.0});
  b.set_input("position", {0.0, 0.0});
  b.step(0.0);
  EXPECT_TRUE(std::isinf(b.output("clearance")[0]));
  EXPECT_EQ(b.output("dis2obs")[0], 0.0);
  EXPECT_EQ(b.output("nearest")[0], -1.0);
  b.set_input("obstacles", {1, 1, 0, 0, 0.6, 0, 0, 0, 0, 0});
  b.set_input("position", {std::nan(""), 0.0});
  b.step(0.1);  // NaN out, no crash
  EXPECT_TRUE(std::isnan(b.output("clearance")[0]));
}

// ---- tree rows ----

const Segment kLines[] = {{{0, -1.35}, {25, -1.35}}, {{0, 1.35}, {25, 1.35}}};

int crossings_along(const std::vector<Eigen::Vector2d>& path) {
  double sides[2] = {0, 0};
  for (int i = 0; i < 2; ++i) sides[i] = laws::side_of(kLines[i], path.front());
  int n = 0;
  for (std::size_t k = 1; k < path.size(); ++k) n += laws::count_crossings(kLines, path[k - 1], path[k], sides);
  return n;
}

std::vector<Eigen::Vector2d> line(Eigen::Vector2d a, Eigen::Vector2d b, int steps) {
  std::vector<Eigen::Vector2d> p;
  for (int k = 0; k <= steps; ++k) p.push_back(a + (b - a) * (static_cast<double>(k) / steps));
  return p;
}

std::vector<Eigen::Vector2d> join(std::vector<std::vector<Eigen::Vector2d>> parts) {
  std::vector<Eigen::Vector2d> p;
  for (auto& part : parts) p.insert(p.end(), part.begin(), part.end());
  return p;
}

TEST(WorldTreeRows, CrossingCountsOnScriptedPaths) {
  EXPECT_EQ(crossings_along(line({-5, 0}, {30, 0}, 350)), 0);  // along the aisle and beyond the rows
  EXPECT_EQ(crossings_along(join({line({10, 0}, {10, 2}, 20), line({10, 2}, {12, 0}, 20)})), 2);  // out and back
  // Stopping exactly on the line for a while, then going on: one crossing.
  EXPECT_EQ(crossings_along(join({line({10, 1.0}, {10, 1.35}, 7), line({10, 1.35}, {10, 1.35}, 5),
                                   line({10, 1.35}, {10, 2.0}, 13)})),
            1);
  // Stopping on the line and coming back: none.
  EXPECT_EQ(crossings_along(join({line({10, 1.0}, {10, 1.35}, 7), line({10, 1.35}, {10, 1.0}, 7)})), 0);
  // Round the end of the row (headland turn): none.
  EXPECT_EQ(crossings_along(join({line({24, 0.9}, {26, 0.9}, 20), line({26, 0.9}, {26, 1.8}, 9),
                                   line({26, 1.8}, {24, 1.8}, 20)})),
            0);
  // One long tick across both lines: two.
  EXPECT_EQ(crossings_along({{10, -2}, {10, 2}}), 2);
  // Through the last tree (the segment's end point): counts.
  EXPECT_EQ(crossings_along({{25, 1.0}, {25, 1.7}}), 1);
  // Crossing the extension of a line beyond its end: none.
  EXPECT_EQ(crossings_along({{26, 1.0}, {26, 1.7}}), 0);
}

TEST(WorldTreeRows, BlockCountsOncePerCrossing) {
  BlockHarness b("monitor.tree_rows", "{tree_rows: [[0, -1.35, 25, -1.35], [0, 1.35, 25, 1.35]]}");
  b.initialize();
  const auto path = join({line({5, 0}, {5, 1.35}, 9), line({5, 1.35}, {5, 1.35}, 3), line({5, 1.35}, {5, 2.0}, 5),
                          line({5, 2.0}, {5, -2.0}, 40)});
  std::vector<double> counts;
  for (std::size_t k = 0; k < path.size(); ++k) {
    b.set_input("pose", {path[k].x(), path[k].y(), kPi / 2});
    b.step(0.1 * static_cast<double>(k), static_cast<std::int64_t>(k));
    counts.push_back(b.output("crossings")[0]);
  }
  EXPECT_EQ(counts.back(), 3.0);  // up through 1.35, down through 1.35 and -1.35
  for (std::size_t k = 1; k < counts.size(); ++k) EXPECT_LE(counts[k] - counts[k - 1], 1.0);
}

TEST(WorldTreeRows, FootprintClearance) {
  BlockHarness rect("monitor.tree_rows", "{tree_rows: [[0, 1.35, 25, 1.35]]}");
  BlockHarness circ("monitor.tree_rows", "{tree_rows: [[0, 1.35, 25, 1.35]], footprint: circle}");
  rect.initialize();
  circ.initialize();
  auto at = [&](BlockHarness& b, double x, double y, double psi) {
    b.set_input("pose", {x, y, psi});
    b.step(0.0);
    return b.output("clearance")[0];
  };
  EXPECT_NEAR(at(rect, 10, 0, 0), 0.85, 1e-12);  // aisle centre: 1.35 - 0.5
  EXPECT_NEAR(at(circ, 10, 0, 0), 0.85, 1e-12);
  EXPECT_NEAR(at(rect, 10, 0, kPi / 4), 1.35 - std::sqrt(0.5), 1e-12);  // a corner leads
  EXPECT_NEAR(at(circ, 10, 0, kPi / 4), 0.85, 1e-12);
  EXPECT_NEAR(at(rect, 10, 1.0, 0), -0.15, 1e-12);  // overlapping: minus the depth
  EXPECT_NEAR(at(rect, 27, 1.35, 0), 1.5, 1e-12);    // beyond the end of the row
  EXPECT_NEAR(at(circ, 27, 1.35, 0), 1.5, 1e-12);
}

TEST(WorldTreeRows, RectangleClearanceMatchesDenseSampling) {
  std::mt19937_64 rng(17);  // the test's own inputs; the law is deterministic
  std::uniform_real_distribution<double> u(-3, 3), a(-kPi, kPi);
  for (int trial = 0; trial < 500; ++trial) {
    const laws::Pose2 pose{u(rng), u(rng), a(rng)};
    const Segment s{{u(rng), u(rng)}, {u(rng), u(rng)}};
    const double exact = laws::rectangle_clearance(pose, 1.0, 0.6, s);
    double sampled = std::numeric_limits<double>::infinity();
    const double c = std::cos(pose.psi), sn = std::sin(pose.psi);
    for (int k = 0; k <= 20000; ++k) {
      const Eigen::Vector2d p = s.a + (s.b - s.a) * (k / 20000.0);
      const Eigen::Vector2d q(c * (p.x() - pose.x) + sn * (p.y() - pose.y), -sn * (p.x() - pose.x) + c * (p.y() - pose.y));
      sampled = std::min(sampled, laws::box_signed_distance(q, 0.5, 0.3));
    }
    EXPECT_LE(exact, sampled + 1e-12) << trial;
    EXPECT_NEAR(exact, sampled, 5e-4) << trial;
  }
}

TEST(WorldTreeRows, NeedsTreeLinesOrAnOpenField) {
  EXPECT_ANY_THROW(BlockHarness("monitor.tree_rows", "{}"));
  // A scene without a tree_rows key (obstacles only) is not taken for an open field.
  const std::filesystem::path obstacles_only = std::filesystem::temp_directory_path() / "trellis_obstacles_only.yaml";
  std::ofstream(obstacles_only) << "obstacles: [{name: cone, x: 1, y: 0}]\n";
  EXPECT_ANY_THROW(BlockHarness("monitor.tree_rows", "{scene: '" + obstacles_only.string() + "'}"));
  // `tree_rows: []` is one: no line to touch or cross.
  BlockHarness b("monitor.tree_rows", "{scene: graphs/orchards/open_field.yaml}");
  b.initialize();
  for (int k = 0; k < 3; ++k) {
    b.set_input("pose", {0.0, 2.0 * k, kPi / 2});
    b.step(0.1 * k, k);
  }
  EXPECT_EQ(b.output("clearance")[0], std::numeric_limits<double>::infinity());
  EXPECT_EQ(b.output("nearest_row")[0], -1.0);
  EXPECT_EQ(b.output("crossings")[0], 0.0);
}

// ---- limits ----

TEST(WorldLimits, FlagsAndUtilisation) {
  BlockHarness b("monitor.limits", "{u_max: 1.0, r_max: 2.0}");
  b.initialize();
  b.set_input("u", {-1.2, 1.0});
  b.step(0.0);
  EXPECT_EQ(b.output("exceeded")[0], 1.0);
  EXPECT_EQ(b.output("exceeded")[1], 0.0);
  EXPECT_DOUBLE_EQ(b.output("utilisation")[0], 1.2);
  EXPECT_DOUBLE_EQ(b.output("utilisation")[1], 0.5);
  b.set_input("u", {1.0, -2.5});  // at the limit is not over it
  b.step(0.1);
  EXPECT_EQ(b.output("exceeded")[0], 0.0);
  EXPECT_EQ(b.output("exceeded")[1], 1.0);
}

}  // namespace
}  // namespace trellis
