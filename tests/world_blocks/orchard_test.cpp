// The orchard description (graphs/orchards/): the scene files load, their geometry is what docs/paper.md
// ("The orchard") says, the serpentine reference stays in the aisles, and every obstacle coordinate of Sec. VI
// sits where the documented reading puts it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "blocks/world/scene/orchard_geometry.h"
#include "blocks/world/scene/orchard_scene.h"
#include "blocks/library/waypoint_csv.h"
#include "blocks/controller/reference/waypoint_reference.h"

namespace trellis::laws {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSpacing = 2.7, kTurnRadius = 1.35, kFarX = 26.0, kNearX = 0.0;
const double kAisles[] = {0.0, 2.7, 5.4, 8.1};

// Distance from p to the designed serpentine: four straights x in [0, 26] and three semicircles of radius 1.35.
double distance_to_design(const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const double y : kAisles) best = std::min(best, point_segment_distance(p, {{kNearX, y}, {kFarX, y}}));
  struct Arc {
    Eigen::Vector2d centre;
    double side;  // +1: the half x >= centre.x, -1: x <= centre.x
  };
  for (const Arc& a : {Arc{{kFarX, 1.35}, 1}, Arc{{kNearX, 4.05}, -1}, Arc{{kFarX, 6.75}, 1}}) {
    const Eigen::Vector2d d = p - a.centre;
    if (a.side * d.x() >= 0) {
      best = std::min(best, std::abs(d.norm() - kTurnRadius));
    } else {
      best = std::min({best, (p - a.centre - Eigen::Vector2d(0, kTurnRadius)).norm(),
                       (p - a.centre + Eigen::Vector2d(0, kTurnRadius)).norm()});
    }
  }
  return best;
}

struct ReferenceTrace {
  std::vector<ReferenceSample> samples;  // every 1 cm of arc length
  double length = 0;
};

const ReferenceTrace& serpentine() {
  static const ReferenceTrace trace = [] {
    const auto points = read_waypoints_csv("graphs/orchards/lido_serpentine.csv");
    const WaypointReference ref(points, ReferencePathParams{0.7});
    ReferenceTrace t;
    t.length = ref.length();
    for (double s = 0; s <= ref.length(); s += 0.01) t.samples.push_back(ref.sample_at_arc_length(s));
    return t;
  }();
  return trace;
}

// Closest approach of the reference to a point: distance and arc length there.
std::pair<double, double> closest(const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity(), at = 0;
  for (const auto& s : serpentine().samples) {
    const double d = std::hypot(s.pose.x - p.x(), s.pose.y - p.y());
    if (d < best) {
      best = d;
      at = s.s;
    }
  }
  return {best, at};
}

// Closest approach of the undelayed reference (moving at u_d = 0.7 m/s from t = 0) to a moving obstacle.
struct Meeting {
  double distance, time;
  Eigen::Vector2d where;
};
Meeting meeting(const SceneObstacle& o) {
  Meeting m{std::numeric_limits<double>::infinity(), 0, {0, 0}};
  for (const auto& s : serpentine().samples) {
    const double t = s.s / 0.7;
    const double ox = o.x + (t >= o.t_start ? o.vx * (t - o.t_start) : 0.0);
    const double oy = o.y + (t >= o.t_start ? o.vy * (t - o.t_start) : 0.0);
    const double d = std::hypot(s.pose.x - ox, s.pose.y - oy);
    if (d < m.distance) m = {d, t, {s.pose.x, s.pose.y}};
  }
  return m;
}

const SceneObstacle& named(const std::vector<SceneObstacle>& list, const std::string& name) {
  for (const auto& o : list)
    if (o.name == name) return o;
  throw std::runtime_error("no obstacle " + name);
}

TEST(WorldOrchard, SceneFilesLoadWithTheDocumentedRows) {
  for (const char* file : {"graphs/orchards/lido_rows.yaml", "graphs/orchards/lido.yaml",
                           "graphs/orchards/lido_exp2a.yaml"}) {
    const Scene scene = load_scene(file);
    ASSERT_EQ(scene.tree_rows.size(), 5u) << file;
    const double lines[] = {-1.35, 1.35, 4.05, 6.75, 9.45};
    for (std::size_t i = 0; i < 5; ++i) {
      const Segment& s = scene.tree_rows[i];
      EXPECT_EQ(s.a.y(), lines[i]);
      EXPECT_EQ(s.b.y(), lines[i]);
      EXPECT_EQ(s.a.x(), 0.0);
      EXPECT_DOUBLE_EQ((s.b - s.a).norm(), 25.0);  // five 25 m rows (Sec. V-C)
      if (i > 0) {
        EXPECT_NEAR(s.a.y() - scene.tree_rows[i - 1].a.y(), kSpacing, 1e-12);  // 2.7 m (Sec. V-C, VI-B4)
      }
    }
    ASSERT_EQ(scene.aisle_centres.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_NEAR(scene.aisle_centres[i], 0.5 * (lines[i] + lines[i + 1]), 1e-12);
      EXPECT_NEAR(scene.aisle_centres[i], kAisles[i], 1e-12);
    }
    EXPECT_EQ(scene.reference, "lido_serpentine.csv");
  }
}

TEST(WorldOrchard, ConeAtAnAisleCentreLeaves1p25MetresToEachLine) {
  // Sec. VI-B4: 0.2 m cone, tree lines 2.7 m apart -> 1.25 m from the cone's edge to each line; the 1 m wide
  // robot fits there, and passing on the safe circle (0.6 m = cone 0.1 + half the robot 0.5) leaves 0.25 m.
  const Scene scene = load_scene("graphs/orchards/lido.yaml");
  for (const auto& o : scene.obstacles) {
    EXPECT_EQ(o.radius, 0.1);
    EXPECT_EQ(o.safe_radius, 0.6);
  }
  const double edge_to_line = kSpacing / 2 - 0.1;
  EXPECT_NEAR(edge_to_line, 1.25, 1e-12);
  const Eigen::Vector2d cone(12.0, 2.7);
  EXPECT_NEAR(circle_clearance(cone, 0.1, scene.tree_rows[1]), 1.25, 1e-12);
  EXPECT_NEAR(circle_clearance(cone, 0.1, scene.tree_rows[2]), 1.25, 1e-12);
  EXPECT_GT(edge_to_line, 1.0);  // the 1 m robot fits beside it
  EXPECT_NEAR(rectangle_clearance({12.0, 2.7 - 0.6, 0.0}, 1.0, 1.0, scene.tree_rows[1]), 0.25, 1e-12);
}

TEST(WorldOrchard, SerpentineFollowsTheDesignInsideTheAisles) {
  const ReferenceTrace& ref = serpentine();
  EXPECT_NEAR(ref.length, 4 * 26.0 + 3 * kPi * kTurnRadius, 0.05);  // 116.72 m
  const ReferenceSample& first = ref.samples.front();
  EXPECT_EQ(first.pose.x, 0.0);
  EXPECT_EQ(first.pose.y, 0.0);
  EXPECT_NEAR(first.pose.psi, 0.0, 1e-9);  // starts at the origin heading +X (Fig. 7)
  const Scene scene = load_scene("graphs/orchards/lido_rows.yaml");
  double worst = 0, min_clearance = std::numeric_limits<double>::infinity();
  Pose2 tightest;
  std::vector<double> sides(scene.tree_rows.size());
  for (std::size_t i = 0; i < sides.size(); ++i)
    sides[i] = side_of(scene.tree_rows[i], {first.pose.x, first.pose.y});
  int crossings = 0;
  for (std::size_t k = 0; k < ref.samples.size(); ++k) {
    const Pose2& p = ref.samples[k].pose;
    worst = std::max(worst, distance_to_design({p.x, p.y}));
    for (const Segment& line : scene.tree_rows) {
      const double c = rectangle_clearance(p, 1, 1, line);
      if (c < min_clearance) {
        min_clearance = c;
        tightest = p;
      }
    }
    if (k > 0) {
      const Pose2& q = ref.samples[k - 1].pose;
      crossings += count_crossings(scene.tree_rows, {q.x, q.y}, {p.x, p.y}, sides);
    }
  }
  EXPECT_EQ(crossings, 0);
  EXPECT_LT(worst, 0.02) << "the spline through the waypoints strays from the straights and semicircles";
  // A 1 m x 1 m robot on the reference keeps 0.85 m from the lines on the straights; the tightest place is the
  // exit of the near turn into the third aisle, where its front left corner passes the first tree of the line
  // y = 6.75 at 0.79 m (robot at about (-0.37, 5.35), heading 0.27 rad).
  EXPECT_NEAR(min_clearance, 0.788, 0.005) << "at (" << tightest.x << ", " << tightest.y << ", " << tightest.psi << ")";
  EXPECT_LT(tightest.x, 0.0);
}

TEST(WorldOrchard, FieldObstaclesLieOnTheReferenceInOrder) {
  // Sec. VI: "three static obstacles ... on the reference trajectory". Each is within its 0.6 m safe circle of
  // the path, so the robot has to avoid it, and the robot meets the moving obstacle first, then Obs1, 2, 3.
  const Scene scene = load_scene("graphs/orchards/lido.yaml");
  const auto [d1, s1] = closest({10, 2.8});
  const auto [d2, s2] = closest({-1.2, 3.8});
  const auto [d3, s3] = closest({10, 7.7});
  EXPECT_NEAR(named(scene.obstacles, "Obs1").y, 2.8, 0);
  EXPECT_NEAR(d1, 0.1, 0.01);    // second aisle, 0.1 m off its centre
  EXPECT_NEAR(d2, 0.124, 0.01);  // near headland turn
  EXPECT_NEAR(d3, 0.4, 0.01);    // fourth aisle, 0.4 m off its centre (on the robot's left going -X)
  for (const double d : {d1, d2, d3}) EXPECT_LT(d, 0.6);
  EXPECT_LT(s1, s2);
  EXPECT_LT(s2, s3);
  ASSERT_EQ(scene.moving_obstacles.size(), 1u);
  const Meeting m = meeting(scene.moving_obstacles[0]);
  EXPECT_LT(m.distance, 0.05);
  EXPECT_NEAR(m.time, 5.0 / 0.35, 0.1);  // 0.7 t = 5 + 0.35 t
  EXPECT_LT(m.time * 0.7, s1);           // first
  EXPECT_NEAR(m.where.y(), 0.0, 1e-9);   // in the first aisle
}

TEST(WorldOrchard, Exp2aObstaclesAreMetInThePrintedOrder) {
  // Sec. VI-A5: first the 0.35 m/s obstacle (same direction), then Obs1 at the end of the first row, then the
  // 1 m/s obstacle (towards the robot), then Obs2 and Obs3.
  const Scene scene = load_scene("graphs/orchards/lido_exp2a.yaml");
  const auto [d1, s1] = closest({27, 1.8});
  EXPECT_NEAR(d1, 0.253, 0.01);  // on the far turn, inside the path: within the safe circle
  const Meeting m1 = meeting(named(scene.moving_obstacles, "Moving1"));
  const Meeting m2 = meeting(named(scene.moving_obstacles, "Moving2"));
  const auto [d2, s2] = closest({-1.2, 3.8});
  const auto [d3, s3] = closest({10, 7.7});
  EXPECT_LT(m1.distance, 0.05);
  EXPECT_LT(m2.distance, 0.15);  // y = 2.6: 0.1 m off the second aisle's centre
  EXPECT_LT(m1.time, s1 / 0.7);
  EXPECT_LT(s1 / 0.7, m2.time);
  EXPECT_LT(m2.time, s2 / 0.7);
  EXPECT_LT(s2, s3);
  // Moving obstacle 2 meets the robot head-on in the middle of the second aisle.
  EXPECT_NEAR(m2.where.y(), 2.7, 1e-6);
  EXPECT_GT(m2.where.x(), 5.0);
  EXPECT_LT(m2.where.x(), 20.0);
  // While it waits at (-10, 2.6) it is far from everything the robot drives.
  EXPECT_GT(closest({-10, 2.6}).first, 8.0);
}

TEST(WorldOrchard, Exp2aFirstMovingObstacleCannotStartAtZeroFive) {
  // The printed start (0, 5) on y = 5 (the third aisle) at 0.35 m/s along +X: the robot reaches that aisle
  // after 86 s, when the obstacle has left the rows (x > 26), so it is never met, let alone first. Its closest
  // approach is 2.3 m, across the tree line y = 4.05, while the robot drives the second aisle.
  SceneObstacle literal{"literal", 0, 5, 0.35, 0, 0.1, 0.6, 0};
  const Meeting m = meeting(literal);
  EXPECT_NEAR(m.distance, 2.3, 0.01);
  EXPECT_NEAR(m.where.y(), 2.7, 1e-6);
  EXPECT_GT(0.35 * (2 * 26.0 + 2 * kPi * kTurnRadius) / 0.7, 26.0);  // x of the obstacle when the robot enters y = 5.4
  SceneObstacle read{"read", 5, 0, 0.35, 0, 0.1, 0.6, 0};
  EXPECT_LT(meeting(read).distance, 0.05);
}

TEST(WorldOrchard, Experiment1ReferenceIsTheSerpentineShiftedToStartAt0_10) {
  const auto lido = read_waypoints_csv("graphs/orchards/lido_serpentine.csv");
  const auto exp1 = read_waypoints_csv("graphs/orchards/serpentine_exp1.csv");
  ASSERT_EQ(lido.size(), exp1.size());
  for (std::size_t i = 0; i < lido.size(); ++i) {
    EXPECT_NEAR(exp1[i].x, lido[i].x, 1e-12);
    EXPECT_NEAR(exp1[i].y, lido[i].y + 10.0, 1e-9);
  }
  EXPECT_EQ(exp1.front().x, 0.0);
  EXPECT_EQ(exp1.front().y, 10.0);
}

TEST(WorldOrchard, SceneErrorsSayWhere) {
  try {
    parse_scene("tree_rows:\n  - [0, 1, 2]\n", "bad.yaml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:2:5"), std::string::npos) << e.what();
  }
  try {
    parse_scene("obstacles:\n  - {name: a, x: 1, y: 2, r: 3}\n", "bad.yaml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown obstacle key 'r'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_scene("obstacles:\n  - {x: 1, y: nope}\n", "bad.yaml"), SceneError);
  EXPECT_THROW(load_scene("graphs/orchards/none.yaml"), SceneError);
}

}  // namespace
}  // namespace trellis::laws
