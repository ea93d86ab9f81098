// The field experiments' orchard (graphs/orchards/lido_field*.{yaml,csv}): the paper's printed field coordinates
// read in Fig. 3's NED frame (x north, y east, z down) and converted into our Fig. 2 frame (X forward, Y left,
// Z up) by y -> -y (docs/paper.md, "The orchard", decision 8). The simulation scenes (lido.yaml, lido_rows.yaml)
// keep the printed numbers as they are. These tests check that the field files are exactly that mirror, and that
// the mirror puts the field obstacles where the paper's field narrative needs them for the CBF's default side,
// left: Obs3 passed on its wide side, Obs2 inside the near (left) turn, with the open outside to the right.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/library/waypoint_csv.h"
#include "blocks/controller/reference/waypoint_reference.h"
#include "blocks/world/scene/orchard_geometry.h"
#include "blocks/world/scene/orchard_scene.h"

namespace trellis::laws {
namespace {

void expect_mirror(const Scene& field, const Scene& printed, const std::string& what) {
  ASSERT_EQ(field.tree_rows.size(), printed.tree_rows.size()) << what;
  for (std::size_t i = 0; i < field.tree_rows.size(); ++i) {
    EXPECT_EQ(field.tree_rows[i].a, Eigen::Vector2d(printed.tree_rows[i].a.x(), -printed.tree_rows[i].a.y())) << what;
    EXPECT_EQ(field.tree_rows[i].b, Eigen::Vector2d(printed.tree_rows[i].b.x(), -printed.tree_rows[i].b.y())) << what;
  }
  ASSERT_EQ(field.aisle_centres.size(), printed.aisle_centres.size()) << what;
  for (std::size_t i = 0; i < field.aisle_centres.size(); ++i)
    EXPECT_EQ(field.aisle_centres[i], -printed.aisle_centres[i]) << what;
  const auto same_mirrored = [&](const std::vector<SceneObstacle>& f, const std::vector<SceneObstacle>& p) {
    ASSERT_EQ(f.size(), p.size()) << what;
    for (std::size_t i = 0; i < f.size(); ++i) {
      EXPECT_EQ(f[i].name, p[i].name) << what;
      EXPECT_EQ(f[i].x, p[i].x) << what << " " << f[i].name;
      EXPECT_EQ(f[i].y, -p[i].y) << what << " " << f[i].name;
      EXPECT_EQ(f[i].vx, p[i].vx) << what << " " << f[i].name;
      EXPECT_EQ(f[i].vy, -p[i].vy) << what << " " << f[i].name;
      EXPECT_EQ(f[i].radius, p[i].radius) << what << " " << f[i].name;
      EXPECT_EQ(f[i].safe_radius, p[i].safe_radius) << what << " " << f[i].name;
      EXPECT_EQ(f[i].t_start, p[i].t_start) << what << " " << f[i].name;
    }
  };
  same_mirrored(field.obstacles, printed.obstacles);
  same_mirrored(field.moving_obstacles, printed.moving_obstacles);
  EXPECT_EQ(field.reference, "lido_field_serpentine.csv") << what;
}

TEST(FieldFrame, FieldScenesAreThePrintedScenesMirrored) {
  expect_mirror(load_scene("graphs/orchards/lido_field.yaml"), load_scene("graphs/orchards/lido.yaml"), "lido_field");
  expect_mirror(load_scene("graphs/orchards/lido_field_rows.yaml"), load_scene("graphs/orchards/lido_rows.yaml"),
                "lido_field_rows");
}

TEST(FieldFrame, FieldSerpentineIsThePrintedOneMirrored) {
  const auto field = read_waypoints_csv("graphs/orchards/lido_field_serpentine.csv");
  const auto printed = read_waypoints_csv("graphs/orchards/lido_serpentine.csv");
  ASSERT_EQ(field.size(), printed.size());
  for (std::size_t i = 0; i < field.size(); ++i) {
    EXPECT_EQ(field[i].x, printed[i].x) << i;
    EXPECT_EQ(field[i].y, -printed[i].y) << i;
  }
}

// Where the robot, driving the field reference, meets a static obstacle: the obstacle's side (+1 on the robot's
// left) and the free width between the obstacle's safe circle and the nearest tree on each side of the robot.
struct Encounter {
  int side = 0;          // +1: the obstacle lies to the left of the path
  double turn = 0;       // the reference's curvature there [1/m], > 0 = left turn
  double gap_left = 0;   // safe circle to the nearest tree point on the robot's left [m]
  double gap_right = 0;  // ... on its right
};
Encounter encounter(const WaypointReference& ref, const Scene& scene, const SceneObstacle& o) {
  double best = std::numeric_limits<double>::infinity();
  ReferenceSample at;
  for (double s = 0; s <= ref.length(); s += 0.01) {
    const ReferenceSample r = ref.sample_at_arc_length(s);
    const double d = std::hypot(r.pose.x - o.x, r.pose.y - o.y);
    if (d < best) {
      best = d;
      at = r;
    }
  }
  const Eigen::Vector2d centre(o.x, o.y);
  const Eigen::Vector2d left(-std::sin(at.pose.psi), std::cos(at.pose.psi));
  Encounter e;
  e.side = left.dot(centre - Eigen::Vector2d(at.pose.x, at.pose.y)) > 0 ? +1 : -1;
  e.turn = at.curvature;
  e.gap_left = e.gap_right = std::numeric_limits<double>::infinity();
  for (const Segment& line : scene.tree_rows) {
    // The nearest point of the tree line to the cone, and which side of the robot it lies on.
    const Eigen::Vector2d ab = line.b - line.a;
    const double t = std::clamp((centre - line.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector2d tree = line.a + t * ab;
    const double gap = (tree - centre).norm() - o.safe_radius;
    if (left.dot(tree - centre) > 0)
      e.gap_left = std::min(e.gap_left, gap);
    else
      e.gap_right = std::min(e.gap_right, gap);
  }
  return e;
}

const SceneObstacle& named(const Scene& scene, const std::string& name) {
  for (const auto& o : scene.obstacles)
    if (o.name == name) return o;
  throw std::runtime_error("no obstacle " + name);
}

// The CBF's default side, left, then passes the obstacle with the gap on the robot's left. Half the robot is
// 0.5 m, so a gap below 0.5 m cannot be passed without the footprint over a tree line.
TEST(FieldFrame, NedReadingPutsTheFieldObstaclesWhereTheNarrativeNeedsThem) {
  const Scene scene = load_scene("graphs/orchards/lido_field.yaml");
  const WaypointReference ref(read_waypoints_csv("graphs/orchards/lido_field_serpentine.csv"),
                              ReferencePathParams{0.7});
  // The first headland turn is a right turn (the second aisle lies on the robot's right, y < 0).
  EXPECT_LT(ref.sample_at_arc_length(26.0 + 0.5 * 1.35 * std::numbers::pi).curvature, 0.0);
  // Obs3: 0.4 m to the robot's right; passed on the left, its wide side, 1.15 m against 0.35 m on the right.
  const Encounter obs3 = encounter(ref, scene, named(scene, "Obs3"));
  EXPECT_EQ(obs3.side, -1);
  EXPECT_NEAR(obs3.gap_left, 1.15, 1e-9);
  EXPECT_NEAR(obs3.gap_right, 0.35, 1e-9);
  // Obs2: inside the near turn, which is a left turn; the left pass is the inside, between the safe circle and the
  // last tree of the middle line (0.63 m, 0.13 m of slack for half the robot), the right pass the open outside.
  const Encounter obs2 = encounter(ref, scene, named(scene, "Obs2"));
  EXPECT_GT(obs2.turn, 0.5);
  EXPECT_EQ(obs2.side, +1);
  EXPECT_NEAR(obs2.gap_left, std::hypot(1.2, 0.25) - 0.6, 1e-9);
  EXPECT_GT(obs2.gap_right, 2.0);  // the headland: no tree line out there
  // Obs1: 0.1 m to the robot's left; the left pass keeps 0.65 m to the tree line (0.15 m of slack).
  const Encounter obs1 = encounter(ref, scene, named(scene, "Obs1"));
  EXPECT_EQ(obs1.side, +1);
  EXPECT_NEAR(obs1.gap_left, 0.65, 1e-9);
  EXPECT_NEAR(obs1.gap_right, 0.85, 1e-9);
}

}  // namespace
}  // namespace trellis::laws
