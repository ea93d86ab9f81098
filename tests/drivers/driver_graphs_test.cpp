// The drivers in graphs: GNSS (10 Hz NMEA, at a phase of its own) and IMU (200 Hz Xsens) streams through pipes
// into drivers.nmea_gnss and drivers.imu_heading, combined by estimation.pose_assembly (the paper's pose node, reused
// unchanged) at 10 Hz: the pose is the truth at the fix to a millimetre and goes stale exactly while the GNSS is
// silent. Then the deployment variants in
// graphs/deploy/*_drivers*.yaml are loaded and checked (as `trellis check` does) on the deployment tests' stand-in
// for graphs/exp8.yaml, and on exp8 itself once it exists; they need the DDS blocks.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/drivers/xsens.h"
#include "runtime/compiled_graph.h"
#include "runtime/diagnostics.h"
#include "runtime/registry.h"
#include "runtime/simulator.h"
#include "tests/drivers/driver_test_util.h"
#include "tests/drivers/vincenty.h"

namespace trellis {
namespace {

using driver_test::gga_body;
using driver_test::line;
using driver_test::Pipe;
using driver_test::TempDir;
using driver_test::write_all;
namespace fs = std::filesystem;

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kLat0 = 46.3821, kLon0 = 11.2883, kH0 = 0.0, kBearing = 17.5;

std::vector<double> signal(const CompiledGraph& g, const std::string& ref_text) {
  std::string why;
  const auto ref = parse_port_ref(ref_text, {}, why);
  const auto [offset, width] = g.resolve_output(*ref);
  return {g.signals.begin() + offset, g.signals.begin() + offset + width};
}

std::vector<std::uint8_t> xsens_yaw(double yaw_enu_deg) {
  std::vector<std::uint8_t> p = {0x20, 0x30, 12};
  for (float a : {0.0f, 0.0f, static_cast<float>(yaw_enu_deg)}) {
    std::uint32_t u;
    std::memcpy(&u, &a, 4);
    for (int s = 24; s >= 0; s -= 8) p.push_back(static_cast<std::uint8_t>(u >> s));
  }
  p.insert(p.end(), {0xE0, 0x20, 4, 0, 0, 0, 3});
  std::vector<std::uint8_t> m(p.size() + 8);
  m.resize(drivers::xsens::build_message(drivers::xsens::kMidMtData2, p, m));
  return m;
}

TEST(DriverGraphs, GnssAndImuDriversFeedThePoseAssembly) {
  Pipe gnss_pipe, imu_pipe;
  const std::string yaml = R"(
clock: {base_period: 0.005, duration: 3}
blocks:
  gnss:
    type: drivers.nmea_gnss
    params: {device: ')" + gnss_pipe.spec() +
                           R"(', datum: [46.3821, 11.2883, 0.0], row_bearing: 17.5, min_quality: rtk_float}
  imu:
    type: drivers.imu_heading
    params: {device: ')" + imu_pipe.spec() +
                           R"(', row_bearing: 17.5}
  pose:
    type: estimation.pose_assembly
    params: {lever_arm: [0.2, 0.0]}
wires:
  - gnss.position -> pose.gnss_position
  - gnss.stamp -> pose.gnss_stamp
  - gnss.valid -> pose.gnss_valid
  - imu.heading -> pose.heading
  - imu.stamp -> pose.imu_stamp
  - imu.valid -> pose.imu_valid
)";
  auto g = compile_graph(load_graph_text(yaml, "inline.yaml", "."));
  Simulator sim(*g);
  sim.initialize();
  // The robot drives along the second aisle at 0.7 m/s, heading 0.02 rad. The receiver's 10 Hz epochs arrive 35 ms
  // after the pose assembly's hits (7 base ticks: a phase the graph does not choose), and it is silent in
  // [1.0, 1.6).
  auto truth = [](double t) { return Eigen::Vector3d(5.0 + 0.7 * t, 2.7, 0.02); };
  auto fix_at = [](std::int64_t k, double t) { return k % 20 == 7 && !(t >= 1.0 - 1e-9 && t < 1.6 - 1e-9); };
  int stale_hits = 0, checked = 0;
  double worst = 0.0, last_fix = -1.0;
  for (std::int64_t k = 0; k <= g->final_tick; ++k) {
    const double t = g->time_of(k);
    const Eigen::Vector3d p = truth(t);
    if (fix_at(k, t)) {
      const double ax = p.x() + 0.2 * std::cos(p.z()), ay = p.y() + 0.2 * std::sin(p.z());
      const double s = std::hypot(ax, ay), az = kBearing - std::atan2(ay, ax) / kDeg;
      const auto geo = drivers::geodesy::vincenty::vincenty_direct({kLat0, kLon0}, az, s);
      write_all(gnss_pipe.write_end, line(gga_body("101530.00", geo.lat_deg, geo.lon_deg, 4, kH0)));
      last_fix = t;
    }
    write_all(imu_pipe.write_end, xsens_yaw(90.0 - kBearing + p.z() / kDeg));
    ASSERT_TRUE(sim.step() || k == g->final_tick);
    if (k % 20 == 0) {  // the pose assembly's 10 Hz hits
      const bool stale = signal(*g, "pose.stale")[0] != 0.0;
      // A fix is fresh for 0.25 s: stale at 1.2 .. 1.6 (the last fix before the outage read at 0.94 s, the next at
      // 1.64 s), and before the first fix (t = 0).
      // The driver polls at 100 Hz, so a sentence written at an odd base tick is read (and stamped) 5 ms later.
      const double stamp = last_fix + 0.005;
      const bool expect_stale = last_fix < 0.0 || t - stamp > 0.25 + 1e-9;
      EXPECT_EQ(stale, expect_stale) << "t = " << t;
      stale_hits += stale;
      if (last_fix >= 0.0) {
        // No filtering, as the paper's node: the pose is the held fix's, so it is the truth at that fix's stamp.
        EXPECT_NEAR(signal(*g, "gnss.stamp")[0], stamp, 1e-12);
        const Eigen::Vector3d then = truth(last_fix);
        const auto pose = signal(*g, "pose.pose");
        worst = std::max(worst, std::hypot(pose[0] - then.x(), pose[1] - then.y()));
        EXPECT_NEAR(pose[2], 0.02, 1e-6);
        ++checked;
      }
    }
  }
  EXPECT_EQ(stale_hits, 6);  // t = 0 and t = 1.2, 1.3, 1.4, 1.5, 1.6
  EXPECT_GT(checked, 25);
  EXPECT_LT(worst, 1e-3) << "m: the assembled reference point against the truth at the fix";
  sim.terminate();
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
}

const char* kVariants[] = {"robot_drivers_estop.yaml", "robot_drivers_gnss_imu.yaml", "robot_drivers_gamepad.yaml",
                           "operator_drivers_gamepad.yaml", "operator_drivers_can_stick.yaml"};

bool dds_blocks_built() { return Registry::global().find("dds.remote_stick") != nullptr; }

// The variants over tests/deploy/graphs/field_base.yaml (the deployment tests' stand-in for graphs/exp8.yaml, with
// its block names and ports): robot.yaml and operator.yaml are copied with their base pointing there, the variants
// next to them with their repository-relative paths made absolute.
TEST(DriverGraphs, DeploymentVariantsCheckOnTheFieldStandIn) {
  if (!dds_blocks_built()) GTEST_SKIP() << "the deployment graphs need the DDS blocks (TRELLIS_WITH_DDS=ON)";
  const fs::path root = fs::current_path();
  const fs::path stand_in = root / "tests/deploy/graphs/field_base.yaml";
  if (!fs::exists(stand_in)) GTEST_SKIP() << "no " << stand_in;
  TempDir dir;
  for (const char* base : {"robot.yaml", "operator.yaml"}) {
    std::string text = read_file(root / "graphs/deploy" / base);
    replace_all(text, "base: ../exp8.yaml", "base: " + stand_in.string());
    dir.file(base, text);
  }
  for (const char* v : kVariants) {
    std::string text = read_file(root / "graphs/deploy" / v);
    ASSERT_FALSE(text.empty()) << v;
    replace_all(text, "../../", root.string() + "/");
    const std::string path = dir.file(v, text);
    try {
      auto g = compile_graph(load_graph(path));
      EXPECT_GE(g->find_block("stick"), 0) << v;
    } catch (const GraphError& e) {
      ADD_FAILURE() << v << ":\n" << e.what();
    }
  }
  // What the variants put in place.
  auto robot = compile_graph(load_graph((dir.path / "robot_drivers_gnss_imu.yaml").string()));
  EXPECT_EQ(robot->spec.find_block("gnss")->type, "drivers.nmea_gnss");
  EXPECT_EQ(robot->spec.find_block("imu")->type, "drivers.imu_heading");
  EXPECT_EQ(robot->spec.find_block("pose")->type, "estimation.pose_assembly");
  EXPECT_EQ(robot->spec.find_block("stop")->type, "math.mux");
  auto pad = compile_graph(load_graph((dir.path / "operator_drivers_gamepad.yaml").string()));
  EXPECT_EQ(pad->spec.find_block("stick")->type, "drivers.evdev_joystick");
  EXPECT_EQ(pad->spec.find_block("operator"), nullptr);
  auto local = compile_graph(load_graph((dir.path / "robot_drivers_gamepad.yaml").string()));
  EXPECT_EQ(local->spec.find_block("stick")->type, "drivers.evdev_joystick");
  auto can = compile_graph(load_graph((dir.path / "operator_drivers_can_stick.yaml").string()));
  EXPECT_EQ(can->spec.find_block("stick")->type, "drivers.can_side_stick");
}

// The variants as shipped, over graphs/exp8.yaml, once the experiment graph exists.
TEST(DriverGraphs, DeploymentVariantsCheckOnTheExperimentGraph) {
  if (!dds_blocks_built()) GTEST_SKIP() << "the deployment graphs need the DDS blocks (TRELLIS_WITH_DDS=ON)";
  if (!fs::exists("graphs/exp8.yaml")) GTEST_SKIP() << "graphs/exp8.yaml does not exist yet";
  for (const char* v : kVariants) {
    try {
      (void)compile_graph(load_graph(std::string("graphs/deploy/") + v));
    } catch (const GraphError& e) {
      ADD_FAILURE() << v << ":\n" << e.what();
    }
  }
}

}  // namespace
}  // namespace trellis
