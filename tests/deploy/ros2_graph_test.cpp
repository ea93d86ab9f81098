// graphs/deploy/robot_ros2_sensors.yaml compiles over the deployment tests' stand-in for graphs/exp8.yaml
// (tests/deploy/graphs/field_base.yaml) and puts the ROS 2 readers where the serial drivers were: NavSatFix and
// Imu readers into the pose assembly, the node announcement. No DDS traffic: compiling never opens an endpoint.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "runtime/compiled_graph.h"
#include "runtime/diagnostics.h"

namespace {

namespace fs = std::filesystem;
using namespace trellis;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
}

TEST(Ros2Graph, RobotWithRos2SensorsCompilesOnTheFieldStandIn) {
  const fs::path root = fs::current_path();
  const fs::path stand_in = root / "tests/deploy/graphs/field_base.yaml";
  ASSERT_TRUE(fs::exists(stand_in)) << stand_in;
  char tmpl[] = "/tmp/trellis_ros2_graph_XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const fs::path dir = tmpl;
  for (const char* f : {"robot.yaml", "robot_drivers_estop.yaml", "robot_ros2_sensors.yaml"}) {
    std::string text = read_text(root / "graphs/deploy" / f);
    ASSERT_FALSE(text.empty()) << f;
    replace_all(text, "base: ../exp8.yaml", "base: " + stand_in.string());
    std::ofstream(dir / f) << text;
  }
  try {
    auto g = compile_graph(load_graph((dir / "robot_ros2_sensors.yaml").string()));
    EXPECT_EQ(g->spec.find_block("gnss")->type, "dds.navsatfix_reader");
    EXPECT_EQ(g->spec.find_block("imu")->type, "dds.imu_reader");
    EXPECT_EQ(g->spec.find_block("pose")->type, "estimation.pose_assembly");
    EXPECT_EQ(g->spec.find_block("ros2_node")->type, "dds.ros2_node");
    EXPECT_GE(g->find_block("stick"), 0);
  } catch (const GraphError& e) {
    ADD_FAILURE() << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
