// The deployment files pass `trellis check`: against graphs/exp8.yaml (their real base) when it exists, and
// against the stand-in base of the deployment tests always; so do the launch example's graphs and the benchmark
// graph. No DDS traffic: checking never opens an endpoint.

#include <gtest/gtest.h>

#include <regex>

#include "deploy_test_support.h"

namespace {

using namespace trellis::deploy_test;

const bool kAlarm = install_alarm(60);

struct Result {
  int status = -1;
  std::string output;
};
Result trellis(const std::string& arguments) {
  Result r;
  FILE* pipe = popen((std::string(TRELLIS_CLI) + " " + arguments + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) r.output += buffer;
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

TEST(DeployGraphs, CheckAgainstTheStandInBase) {
  const fs::path dir = fs::temp_directory_path() / ("trellis_deploy_graphs_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path base = fs::absolute("tests/deploy/graphs/field_base.yaml");
  for (const char* g : {"robot", "operator", "sim_robot"}) {
    const std::string text = read_file(fs::path("graphs/deploy") / (std::string(g) + ".yaml"));
    ASSERT_NE(text.find("\nbase: ../exp8.yaml\n"), std::string::npos) << g;
    const fs::path f = dir / (std::string(g) + ".yaml");
    std::ofstream(f) << std::regex_replace(text, std::regex("\nbase: [^\n]*"), "\nbase: " + base.string());
    const Result r = trellis("check " + f.string());
    EXPECT_EQ(r.status, 0) << g << ":\n" << r.output;
    EXPECT_NE(r.output.find("base period 1/"), std::string::npos) << r.output;
  }
  fs::remove_all(dir);
}

TEST(DeployGraphs, CheckAgainstExp8) {
  if (!fs::exists("graphs/exp8.yaml")) GTEST_SKIP() << "graphs/exp8.yaml has not landed yet";
  for (const char* g : {"robot", "operator", "sim_robot"}) {
    const Result r = trellis(std::string("check graphs/deploy/") + g + ".yaml");
    EXPECT_EQ(r.status, 0) << g << ":\n" << r.output;
  }
}

TEST(DeployGraphs, BenchmarkGraphChecks) {
  const Result r = trellis("check graphs/deploy/bench_latency.yaml");
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST(DeployGraphs, DdsBlocksAreListedAndDocumented) {
  const Result r = trellis("blocks");
  for (const char* t : {"dds.pose_reader", "dds.cmd_vel_writer", "dds.remote_stick", "dds.obstacle_reader",
                        "dds.telemetry_writer", "dds.telemetry_reader", "dds.joy_writer", "dds.force_feedback_reader",
                        "dds.cmd_vel_reader", "dds.pose_writer", "dds.obstacle_writer", "io.monotonic_clock",
                        "failsafe.command_gate", "failsafe.stick_watchdog"})
    EXPECT_NE(r.output.find(t), std::string::npos) << t;
  const Result doc = trellis("blocks dds.remote_stick");
  EXPECT_EQ(doc.status, 0);
  EXPECT_NE(doc.output.find("on_loss"), std::string::npos) << doc.output;
  EXPECT_NE(doc.output.find("in  target"), std::string::npos) << doc.output;
}

}  // namespace
