// The world blocks in small graphs: sensor rates, pose assembly and staleness, the disturbance driving the
// plant deterministically, tree-row crossings and obstacle clearances of a scripted drive.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "tests/world_blocks/world_test_util.h"

namespace trellis {
namespace {

using world_test::compile_inline;
using world_test::signal;

const char* kSensorGraph = R"(
clock: {base_period: 0.005, duration: 5}
seed: 3
blocks:
  command: {type: sources.constant, params: {value: [0.5, 0.2]}}
  robot: {type: plant.unicycle, params: {initial_pose: [1, 2, 0.3]}}
  gnss: {type: sensors.gnss, params: {lever_arm: [0.2, 0.05], outages: [[2, 3]]}}
  imu: {type: sensors.imu_heading}
  localisation: {type: estimation.pose_assembly, params: {lever_arm: [0.2, 0.05]}}
wires:
  - command.y -> robot.u
  - robot.pose -> gnss.pose, imu.pose
  - gnss.position -> localisation.gnss_position
  - gnss.stamp -> localisation.gnss_stamp
  - imu.heading -> localisation.heading
  - imu.stamp -> localisation.imu_stamp
  - imu.valid -> localisation.imu_valid
)";

TEST(WorldGraphs, SensorRatesPoseAssemblyAndStaleness) {
  auto g = compile_inline(kSensorGraph);
  Simulator sim(*g);
  sim.initialize();
  std::vector<double> last_gnss, last_imu;
  int gnss_changes = 0, imu_changes = 0, stale_ticks = 0, assembled = 0;
  while (sim.step()) {
    const std::int64_t k = sim.next_tick() - 1;
    const double t = 0.005 * static_cast<double>(k);
    const auto gnss = signal(*g, "gnss.position");
    const auto imu = signal(*g, "imu.heading");
    if (!last_gnss.empty() && gnss != last_gnss) {
      ++gnss_changes;
      EXPECT_EQ(k % 20, 0) << "the GNSS output changes only at its 10 Hz hits, t = " << t;
    }
    if (!last_imu.empty() && imu != last_imu) ++imu_changes;
    last_gnss = gnss;
    last_imu = imu;
    if (k % 20 == 0) {  // the assembly's hits
      const auto truth = signal(*g, "robot.pose");
      const auto pose = signal(*g, "localisation.pose");
      const bool stale = signal(*g, "localisation.stale")[0] != 0.0;
      // GNSS fixes stop at t = 2 (outage [2, 3)); the last one was at 1.9, and 0.25 s is allowed.
      const bool expect_stale = t > 1.9 + 0.25 + 1e-9 && t < 3.0 - 1e-9;
      EXPECT_EQ(stale, expect_stale) << "t = " << t;
      stale_ticks += stale;
      if (!stale) {
        ++assembled;
        EXPECT_LT(std::hypot(pose[0] - truth[0], pose[1] - truth[1]), 0.1) << "t = " << t;  // 5 sigma of 0.02
        EXPECT_LT(std::abs(std::remainder(pose[2] - truth[2], 2 * std::numbers::pi)), 0.01);
        const bool outage = t > 2.0 - 1e-9 && t < 3.0 - 1e-9;
        EXPECT_NEAR(signal(*g, "localisation.gnss_age")[0], outage ? t - 1.9 : 0.0, 1e-9) << "t = " << t;
        EXPECT_EQ(signal(*g, "localisation.imu_age")[0], 0.0);
      }
    }
  }
  EXPECT_EQ(stale_ticks, 8);  // t = 2.2 .. 2.9
  EXPECT_GT(assembled, 40);
  // Hits at 0.1 .. 4.9 s after the first (the loop sees ticks up to 4.995 s): 49 new fixes minus 10 in the outage.
  EXPECT_EQ(gnss_changes, 49 - 10);
  EXPECT_GT(imu_changes, 990);       // 200 Hz
}

// The final pose, and the largest ||d||^2 seen on the way.
std::pair<std::vector<double>, double> final_pose(const std::string& yaml) {
  auto g = compile_inline(yaml);
  Simulator sim(*g);
  sim.initialize();
  double peak = 0.0;
  while (sim.step()) {
    const auto d = signal(*g, "push.d");
    peak = std::max(peak, d[0] * d[0] + d[1] * d[1]);
  }
  return {signal(*g, "robot.pose"), peak};
}

std::string disturbed_graph(int seed) {
  return R"(
clock: {base_period: 0.01, duration: 20}
seed: )" + std::to_string(seed) +
         R"(
blocks:
  command: {type: sources.constant, params: {value: [0.7, 0]}}
  push: {type: world.disturbance, params: {C_d: 0.1}}
  robot: {type: plant.unicycle}
wires:
  - command.y -> robot.u
  - push.d -> robot.d
)";
}

TEST(WorldGraphs, DisturbanceDrivesThePlantDeterministically) {
  const auto [a, peak] = final_pose(disturbed_graph(1));
  const auto b = final_pose(disturbed_graph(1)).first;
  const auto c = final_pose(disturbed_graph(2)).first;
  EXPECT_EQ(a, b);  // bit-identical for one seed
  EXPECT_NE(a, c);  // the graph seed reaches the block
  EXPECT_GT(std::hypot(a[0] - 14.0, a[1]), 1e-3);  // undisturbed it would be at (14, 0)
  EXPECT_LE(peak, 0.1 * (1 + 1e-14));               // Eq. (10)
  EXPECT_GT(peak, 0.0);
}

TEST(WorldGraphs, DriveAcrossTheOrchardCountsEveryRowAndMeasuresClearance) {
  // Straight across all five tree lines at x = 10.05, past Obs1 (10, 2.8) of the field set at 0.05 m.
  auto g = compile_inline(R"(
clock: {base_period: 0.01, duration: 15}
blocks:
  command: {type: sources.constant, params: {value: [1.0, 0]}}
  robot: {type: plant.unicycle, params: {initial_pose: [10.05, -3, 1.5707963267948966]}}
  obstacles: {type: world.obstacles, params: {scene: graphs/orchards/lido.yaml, scene_moving: false}}
  rows: {type: monitor.tree_rows, params: {scene: graphs/orchards/lido.yaml}}
  clearance: {type: monitor.obstacle_distance}
wires:
  - command.y -> robot.u
  - robot.pose -> rows.pose
  - robot.pose[0:2] -> clearance.position
  - obstacles.obstacles -> clearance.obstacles
metrics:
  row_crossings: {signal: "rows.crossings[0]", reduce: last}
  min_obstacle_clearance: {signal: "clearance.clearance[0]", reduce: min}
  min_row_clearance: {signal: "rows.clearance[0]", reduce: min}
)");
  Simulator sim(*g);
  sim.initialize();
  double min_clearance = 1e9, min_dis2obs = 1e9, min_row = 1e9;
  while (sim.step()) {
    min_clearance = std::min(min_clearance, signal(*g, "clearance.clearance")[0]);
    min_dis2obs = std::min(min_dis2obs, signal(*g, "clearance.dis2obs")[0]);
    min_row = std::min(min_row, signal(*g, "rows.clearance")[0]);
  }
  EXPECT_EQ(signal(*g, "rows.crossings")[0], 5.0);
  EXPECT_NEAR(min_clearance, 0.05 - 0.6, 1e-3);  // through Obs1's safe circle: negative inside
  EXPECT_NEAR(min_dis2obs, 0.05 * 0.05 - 0.36, 1e-3);  // 'active' unconnected: dis2obs is q
  EXPECT_LT(min_row, -0.49);                     // the footprint straddles each line it crosses
}

// One field of one row of a scripted operator's timeline, as a campaign varies it, from a -p file.
TEST(WorldGraphs, AnOverrideOfOneTimelineFieldMovesTheHand) {
  const char* graph = R"(
clock: {base_period: 0.5, duration: 10}
blocks:
  operator:
    type: hmi.scripted_operator
    params:
      ramp: 0
      timeline:
        - {t_start: 1, t_end: 3, pitch: 0.2, roll: 0, grip: 1}
        - [4, 6, 0.3, 0, 1]
)";
  const std::string file = (std::filesystem::temp_directory_path() / "trellis_timeline_field.yaml").string();
  std::ofstream(file) << "operator:\n  timeline[1].pitch: -0.5\n  timeline[0].t_end: 5\n  timeline[1].t_start: 5\n";
  LoadOptions options;
  options.override_files = {file};
  auto g = compile_graph(load_graph_text(graph, "inline.yaml", ".", options));
  Simulator sim(*g);
  sim.initialize();
  for (int i = 0; i < 9; ++i) sim.step();  // the outputs of tick 8, t = 4 s: the first row, now until 5 s
  EXPECT_EQ(signal(*g, "operator.hand"), (std::vector<double>{1, 0.2, 1, 0}));
  for (int i = 0; i < 3; ++i) sim.step();  // t = 5.5 s: the second row, from 5 s, at pitch -0.5
  EXPECT_EQ(signal(*g, "operator.hand"), (std::vector<double>{1, -0.5, 1, 0}));
}

}  // namespace
}  // namespace trellis
