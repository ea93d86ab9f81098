// world.obstacles and its motion laws: positions at given times against closed forms.

#include <gtest/gtest.h>

#include <cmath>

#include "blocks/world/obstacles/obstacle_motion.h"
#include "runtime/block_harness.h"
#include "runtime/compiled_graph.h"
#include "runtime/diagnostics.h"
#include "runtime/simulator.h"

namespace trellis {
namespace {

using laws::LinearMotion;
using laws::PathEnd;
using laws::PathMotion;

TEST(WorldObstacleMotion, ConstantVelocityFromItsStartTime) {
  const LinearMotion m{-10.0, 2.6, 1.0, 0.0, 0.6, 38.0};
  auto s = m.at(0.0);
  EXPECT_EQ(s.x, -10.0);
  EXPECT_EQ(s.vx, 0.0);  // waiting
  s = m.at(38.0);
  EXPECT_EQ(s.x, -10.0);
  EXPECT_EQ(s.vx, 1.0);
  s = m.at(61.25);
  EXPECT_DOUBLE_EQ(s.x, -10.0 + 23.25);
  EXPECT_EQ(s.y, 2.6);
  EXPECT_EQ(s.r_safe, 0.6);
  // No drift: the position at t = 10^6 s is exact.
  const LinearMotion slow{5.0, 0.0, 0.35, -0.1, 0.6, 0.0};
  EXPECT_DOUBLE_EQ(slow.at(1e6).x, 5.0 + 0.35e6);
  EXPECT_DOUBLE_EQ(slow.at(1e6).y, -0.1e6);
}

TEST(WorldObstacleMotion, PathStopsLoopsOrReverses) {
  const Eigen::Vector2d pts[] = {{0, 0}, {3, 0}, {3, 4}};  // legs of 3 m and 4 m; closing leg 5 m
  const PathMotion stop(pts, 0.5, 0.6, 2.0, PathEnd::stop);
  EXPECT_DOUBLE_EQ(stop.length(), 7.0);
  auto s = stop.at(1.0);  // before t_start
  EXPECT_EQ(s.x, 0.0);
  EXPECT_EQ(s.vx, 0.0);
  s = stop.at(2.0 + 4.0);  // 2 m along the first leg
  EXPECT_DOUBLE_EQ(s.x, 2.0);
  EXPECT_DOUBLE_EQ(s.vx, 0.5);
  EXPECT_DOUBLE_EQ(s.vy, 0.0);
  s = stop.at(2.0 + 10.0);  // 5 m: 2 m up the second leg
  EXPECT_DOUBLE_EQ(s.x, 3.0);
  EXPECT_DOUBLE_EQ(s.y, 2.0);
  EXPECT_DOUBLE_EQ(s.vy, 0.5);
  s = stop.at(100.0);
  EXPECT_DOUBLE_EQ(s.x, 3.0);
  EXPECT_DOUBLE_EQ(s.y, 4.0);
  EXPECT_EQ(s.vx, 0.0);
  EXPECT_EQ(s.vy, 0.0);

  const PathMotion loop(pts, 1.0, 0.6, 0.0, PathEnd::loop);
  EXPECT_DOUBLE_EQ(loop.length(), 12.0);
  s = loop.at(9.5);  // 2.5 m along the closing leg from (3, 4) to (0, 0)
  EXPECT_NEAR(s.x, 3.0 - 1.5, 1e-12);
  EXPECT_NEAR(s.y, 4.0 - 2.0, 1e-12);
  EXPECT_NEAR(s.vx, -0.6, 1e-12);
  EXPECT_NEAR(s.vy, -0.8, 1e-12);
  s = loop.at(12.0 + 1.0);  // round again
  EXPECT_NEAR(s.x, 1.0, 1e-12);

  const PathMotion back(pts, 1.0, 0.6, 0.0, PathEnd::reverse);
  s = back.at(8.0);  // 7 m out, 1 m back down the second leg
  EXPECT_NEAR(s.x, 3.0, 1e-12);
  EXPECT_NEAR(s.y, 3.0, 1e-12);
  EXPECT_NEAR(s.vy, -1.0, 1e-12);
  s = back.at(14.0 + 0.5);  // back at the start and out again
  EXPECT_NEAR(s.x, 0.5, 1e-12);
  EXPECT_NEAR(s.vx, 1.0, 1e-12);
}

TEST(WorldObstacleMotion, RejectsBadPaths) {
  const Eigen::Vector2d one[] = {{0, 0}};
  EXPECT_THROW(PathMotion(one, 1.0, 0.6, 0.0, PathEnd::stop), std::invalid_argument);
  const Eigen::Vector2d same[] = {{0, 0}, {0, 0}};
  EXPECT_THROW(PathMotion(same, 1.0, 0.6, 0.0, PathEnd::stop), std::invalid_argument);
  const Eigen::Vector2d closed[] = {{0, 0}, {1, 0}, {0, 0}};
  EXPECT_THROW(PathMotion(closed, 1.0, 0.6, 0.0, PathEnd::loop), std::invalid_argument);
  const Eigen::Vector2d ok[] = {{0, 0}, {1, 0}};
  EXPECT_THROW(PathMotion(ok, 0.0, 0.6, 0.0, PathEnd::stop), std::invalid_argument);
  EXPECT_THROW(PathMotion(ok, 1.0, 0.0, 0.0, PathEnd::stop), std::invalid_argument);
}

TEST(WorldObstacles, BlockLaysOutStaticMovingAndPathSlots) {
  BlockHarness b("world.obstacles", R"({
    static: [{x: 10, y: 2.8, r_safe: 0.6}],
    moving: [{x: 5, y: 0, vx: 0.35, vy: 0, r_safe: 0.6, t_start: 0}],
    paths: [{path: 0, x: 0, y: 5}, {path: 0, x: 4, y: 5}],
    path_motion: [{speed: 0.5, r_safe: 0.5, t_start: 1}],
    capacity: 4})");
  EXPECT_EQ(b.declarations().outputs()[0].width, 20);
  b.initialize();
  b.step(4.0);
  const Eigen::VectorXd o = b.output("obstacles");
  const double expected[] = {10, 2.8, 0, 0, 0.6,            // static
                             5 + 0.35 * 4, 0, 0.35, 0, 0.6,  // moving
                             1.5, 5, 0.5, 0, 0.5,            // path: 1.5 m in 3 s
                             0, 0, 0, 0, 0};                 // empty slot
  for (int i = 0; i < 20; ++i) EXPECT_NEAR(o[i], expected[i], 1e-12) << "element " << i;
  EXPECT_EQ(b.output("count")[0], 3.0);
}

TEST(WorldObstacles, WindowsMakeASlotAbsent) {
  BlockHarness b("world.obstacles",
                 "{static: [[1, 2, 0.6], [3, 4, 0.6]], windows: [[1, 10, 20], [1, 30, 40]]}");
  b.initialize();
  for (const auto& [t, present] : std::vector<std::pair<double, bool>>{{0, false}, {10, true}, {19.99, true},
                                                                       {20, false}, {35, true}, {40, false}}) {
    b.step(t);
    EXPECT_EQ(b.output("obstacles")[9], present ? 0.6 : 0.0) << "t = " << t;
    EXPECT_EQ(b.output("obstacles")[4], 0.6);  // slot 0 has no windows: always present
    EXPECT_EQ(b.output("count")[0], present ? 2.0 : 1.0);
  }
}

TEST(WorldObstacles, SceneObstaclesComeFirst) {
  BlockHarness b("world.obstacles", "{scene: graphs/orchards/lido_exp2a.yaml, static: [[0, 0, 0.3]]}");
  b.initialize();
  b.step(50.0);
  const Eigen::VectorXd o = b.output("obstacles");
  ASSERT_EQ(o.size(), 30);
  EXPECT_EQ(o[0], 27.0);  // Obs1 of Exp 2A
  EXPECT_EQ(o[1], 1.8);
  EXPECT_EQ(o[5], -1.2);  // Obs2
  EXPECT_EQ(o[10], 10.0);  // Obs3
  EXPECT_DOUBLE_EQ(o[15], 5.0 + 0.35 * 50);  // moving 1
  EXPECT_DOUBLE_EQ(o[20], -10.0 + 1.0 * 12);  // moving 2 started at 38 s
  EXPECT_EQ(o[22], 1.0);
  EXPECT_EQ(o[29], 0.3);  // the graph's own static obstacle last
  BlockHarness s("world.obstacles", "{scene: graphs/orchards/lido_exp2a.yaml, scene_moving: false}");
  EXPECT_EQ(s.declarations().outputs()[0].width, 15);
}

TEST(WorldObstacles, ParameterErrorsNameTheField) {
  auto message = [](const std::string& yaml) {
    try {
      BlockHarness b("world.obstacles", yaml);
    } catch (const GraphError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{}").find("no obstacles"), std::string::npos) << message("{}");
  EXPECT_NE(message("{static: [[0, 0, 0]]}").find("r_safe = 0"), std::string::npos);
  EXPECT_NE(message("{static: [[0, 0, 1], [1, 1, 1]], capacity: 1}").find("capacity"), std::string::npos);
  EXPECT_NE(message("{paths: [[1, 0, 0], [1, 1, 0]], path_motion: [[1, 0.6, 0]]}").find("path = 1"), std::string::npos);
  EXPECT_NE(message("{paths: [[0, 0, 0]], path_motion: [[1, 0.6, 0]]}").find("at least 2"), std::string::npos);
  EXPECT_NE(message("{static: [[0, 0, 1]], windows: [[1, 0, 1]]}").find("slot"), std::string::npos);
  EXPECT_NE(message("{scene: graphs/orchards/missing.yaml}").find("cannot open"), std::string::npos);
}

TEST(WorldObstacles, StaticAndMovingRowsTakeTheirNames) {
  BlockHarness b("world.obstacles", R"({
    static: [[10, 2.8, 0.6], [20, 0, 0.5], [30, 0, 0.5]], static_names: "Cone, Tree",
    moving: [[5, 0, 0.35, 0, 0.6, 0]], moving_names: Walker,
    path_motion: [[0.5, 0.5, 1]], paths: [[0, 0, 5], [0, 4, 5]], capacity: 6})");
  // A row without a name keeps its kind and index (static2), as does every row when no names are given.
  EXPECT_EQ(b.declarations().outputs()[0].layout.records,
            (std::vector<std::string>{"Cone", "Tree", "static2", "Walker", "path0", "slot5"}));
  BlockHarness scene("world.obstacles", "{scene: graphs/orchards/lido_exp2a.yaml, static: [[0, 0, 0.3]]}");
  EXPECT_EQ(scene.declarations().outputs()[0].layout.records.back(), "static3");  // after the scene's Obs1..Obs3
}

TEST(WorldObstacles, RecordNamesMustDifferAcrossThePort) {
  auto message = [](const std::string& yaml) {
    try {
      BlockHarness b("world.obstacles", yaml);
    } catch (const GraphError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string twice = message("{static: [[0, 0, 1], [1, 1, 1]], static_names: \"A, A\"}");
  EXPECT_NE(twice.find("parameter 'static_names': two obstacles are named 'A'"), std::string::npos) << twice;
  const std::string across = message("{static: [[0, 0, 1]], static_names: Walker, moving: [[1, 1, 0, 0, 1, 0]], "
                                     "moving_names: Walker}");
  EXPECT_NE(across.find("parameter 'moving_names': two obstacles are named 'Walker'"), std::string::npos) << across;
  // A generated name counts too: the clash is blamed on the parameter that gave the other one.
  const std::string generated = message("{static: [[0, 0, 1], [1, 1, 1]], moving: [[1, 1, 0, 0, 1, 0]], "
                                        "moving_names: static1}");
  EXPECT_NE(generated.find("parameter 'moving_names': two obstacles are named 'static1'"), std::string::npos)
      << generated;
  const std::string slot = message("{static: [[0, 0, 1]], static_names: slot1, capacity: 2}");
  EXPECT_NE(slot.find("parameter 'static_names': two obstacles are named 'slot1'"), std::string::npos) << slot;
  const std::string too_many = message("{moving: [[1, 1, 0, 0, 1, 0]], moving_names: \"A, B\"}");
  EXPECT_NE(too_many.find("parameter 'moving_names': 2 names for 1 moving obstacles"), std::string::npos) << too_many;
  const std::string bad = message("{static: [[0, 0, 1]], static_names: \"1st\"}");
  EXPECT_NE(bad.find("parameter 'static_names': '1st' is not a name"), std::string::npos) << bad;
}

// The override a campaign varies: one field of one row of path_motion.
TEST(WorldObstacles, AnOverrideOfOneFieldOfAPathRowChangesItsMotion) {
  const char* graph = R"(
clock: {base_period: 0.5, duration: 5}
blocks:
  obstacles:
    type: world.obstacles
    params:
      paths: [{path: 0, x: 0, y: 5}, {path: 0, x: 10, y: 5}, {path: 1, x: 0, y: 0}, {path: 1, x: 10, y: 0}]
      path_motion: [{speed: 1, r_safe: 0.5, t_start: 0}, {speed: 1, r_safe: 0.5, t_start: 0}]
      path_names: "Walker, Runner"
log: {signals: [obstacles.obstacles]}
)";
  LoadOptions options;
  options.sets = {"obstacles.path_motion[0].speed=0.5", "obstacles.path_motion[1][2]=2"};
  auto g = compile_graph(load_graph_text(graph, "inline.yaml", ".", options));
  Simulator sim(*g);
  sim.initialize();
  for (int i = 0; i < 9; ++i) sim.step();  // the outputs of tick 8, t = 4 s
  std::string why;
  auto at = [&](const std::string& ref) {
    return g->signals[g->resolve_output(*parse_port_ref(ref, {}, why)).first];
  };
  EXPECT_DOUBLE_EQ(at("obstacles.obstacles[Walker].x"), 0.5 * 4.0);
  EXPECT_DOUBLE_EQ(at("obstacles.obstacles[Walker].vx"), 0.5);
  EXPECT_DOUBLE_EQ(at("obstacles.obstacles[Runner].x"), 1.0 * (4.0 - 2.0));  // starts at t = 2 s now
}

}  // namespace
}  // namespace trellis
