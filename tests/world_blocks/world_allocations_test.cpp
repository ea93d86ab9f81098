// The world blocks allocate nothing while ticks run: every block of this folder in one graph, stepped with
// the C allocator interposed (as tests/runtime/allocations_test.cpp does for the basic blocks).

#include <gtest/gtest.h>

#include <cstddef>

#include "runtime/compiled_graph.h"
#include "tests/support/allocation_counter.h"
#include "runtime/simulator.h"


namespace trellis {
namespace {

const char* kWorld = R"(
clock: {base_period: 0.005, duration: 100}
blocks:
  command: {type: sources.constant, params: {value: [0.7, 0.1]}}
  push: {type: world.disturbance}
  robot: {type: plant.unicycle}
  base: {type: plant.base_limiter}
  obstacles:
    type: world.obstacles
    params:
      scene: graphs/orchards/lido_exp2a.yaml
      paths: [[0, 0, 0], [0, 5, 0], [0, 5, 5]]
      path_motion: [[0.5, 0.6, 1]]
      path_end: reverse
      windows: [[0, 10, 20]]
      capacity: 8
  gnss: {type: sensors.gnss, params: {latency: 0.2, outages: [[30, 31]], float_windows: [[40, 50]]}}
  imu: {type: sensors.imu_heading, params: {outages: [[60, 60.5]]}}
  localisation: {type: estimation.pose_assembly}
  error: {type: monitor.tracking_error}
  clearance: {type: monitor.obstacle_distance}
  rows: {type: monitor.tree_rows, params: {scene: graphs/orchards/lido.yaml}}
  peaks: {type: monitor.limits}
  stick: {type: hmi.stick}
  operator:
    type: hmi.operator_model
    params:
      remnant: 0.02
      intents:
        - {do: pass, when: near, obstacle: Obs1, within: 100, side: left, margin: 0.2}
        - {do: follow, y: 0, heading: 0, duration: 10}
        - {do: shortcut, x: 30, y: 1, side: left, margin: 1, heading: 3.1416}
        - {do: stop, when: time, at: 80, duration: 5}
wires:
  - command.y -> stick.target
  - operator.hand -> stick.hand
  - stick.stick -> operator.stick
  - robot.pose -> operator.pose
  - obstacles.obstacles -> operator.obstacles
  - command.y -> base.command, peaks.u
  - base.u -> robot.u
  - push.d -> robot.d
  - robot.pose -> gnss.pose, imu.pose, rows.pose
  - gnss.position -> localisation.gnss_position
  - gnss.stamp -> localisation.gnss_stamp
  - gnss.valid -> localisation.gnss_valid
  - imu.heading -> localisation.heading
  - imu.stamp -> localisation.imu_stamp
  - imu.valid -> localisation.imu_valid
  - robot.pose[0:2] -> error.position, clearance.position
  - localisation.pose[0:2] -> error.reference
  - obstacles.obstacles -> clearance.obstacles
)";

TEST(WorldAllocations, TwentyThousandTicksOfEveryWorldBlockAllocateNothing) {
  auto graph = compile_graph(load_graph_text(kWorld, "inline.yaml", "."));
  Simulator sim(*graph);
  sim.initialize();
  ASSERT_TRUE(sim.step());
  int ticks = 0;
  const long allocations = testing::count_allocations([&] {
    for (; ticks < 19999 && sim.step(); ++ticks) {
    }
  });
  EXPECT_EQ(ticks, 19999);
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace trellis
