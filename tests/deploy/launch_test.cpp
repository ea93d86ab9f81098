// trellis launch: starts the processes with one domain and discovery configuration, stops them in reverse order,
// forwards SIGINT, kills a process that does not stop within the timeout, reports every exit status. Loopback
// only, domains 130..139.

#include <gtest/gtest.h>

#include "deploy_test_support.h"

namespace {

using namespace trellis::deploy_test;

const bool kAlarm = install_alarm(60);

struct Launch {
  fs::path dir;
  std::string tag = trellis::dds::unique_discovery_tag("trellis-deploy-launch");
  explicit Launch(const std::string& name) {
    dir = fs::temp_directory_path() / ("trellis_launch_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  fs::path file(const std::string& yaml) const {
    const fs::path f = dir / "launch.yaml";
    std::ofstream(f) << yaml;
    return f;
  }
  std::unique_ptr<Child> start(const fs::path& launch_file, std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {"launch", launch_file.string(), "-o", (dir / "out").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<Child>(TRELLIS_CLI, args, std::map<std::string, std::string>{{"TRELLIS_DDS_TAG", tag}},
                                   (dir / "launch.log").string());
  }
  std::string log() const { return read_file(dir / "launch.log"); }
  // The pid the launcher printed for a process, 0 until it did.
  pid_t pid_of(const std::string& name) const {
    const std::string text = log();
    const std::string key = "trellis launch: " + name + " pid ";
    const auto at = text.find(key);
    return at == std::string::npos ? 0 : static_cast<pid_t>(std::atol(text.c_str() + at + key.size()));
  }
};

std::string graph(const char* name) { return fs::absolute(fs::path("tests/deploy/graphs") / name).string(); }

TEST(Launch, StartsStopsInReverseOrderAndReports) {
  Launch l("order");
  const auto f = l.file("name: order\ndomain_id: 130\nnetwork: loopback\ndiscovery_tag: auto\nstop_timeout: 3\n"
                        "duration: 3\nprocesses:\n"
                        "  - {name: listener, graph: " + graph("cmd_listener.yaml") + "}\n"
                        "  - {name: robot, graph: " + graph("cmd_constant.yaml") + "}\n");
  auto launcher = l.start(f);
  const int status = launcher->wait(30000ms);
  ASSERT_NE(status, -1) << l.log();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << l.log();
  const std::string log = l.log();
  EXPECT_NE(log.find("discovery tag " + l.tag), std::string::npos) << log;
  EXPECT_NE(log.find("robot exited with status 0, stopped by the launcher"), std::string::npos) << log;
  EXPECT_NE(log.find("listener exited with status 0, stopped by the launcher"), std::string::npos) << log;
  // The processes found each other on the launcher's domain and tag...
  const std::string listener = read_file(l.dir / "out" / "listener" / "metrics.json");
  EXPECT_GT(metric(listener, "dds.cmd_vel.accepted"), 50) << listener;
  // ...and the robot was stopped first: its zero command reached the listener, which acknowledged it.
  const std::string robot = read_file(l.dir / "out" / "robot" / "metrics.json");
  EXPECT_EQ(metric(robot, "dds.cmd_vel.final_zero_acked"), 1) << robot;
  const Csv c = read_csv(l.dir / "out" / "listener" / "signals.csv");
  ASSERT_GT(c.rows(), 10u);
  EXPECT_EQ(c["cmd_vel.u[0]"].back(), 0.0) << "the last command the base saw was zero";
  EXPECT_NE(std::find(c["cmd_vel.u[0]"].begin(), c["cmd_vel.u[0]"].end(), 0.5), c["cmd_vel.u[0]"].end());
}

TEST(Launch, ForwardsSigintAndKillsAProcessThatDoesNotStop) {
  Launch l("sigint");
  // 2.5 s: enough for the robot, whose zero command waits up to 0.5 s for the frozen listener and whose writer then
  // lingers up to 1 s (Cyclone), not for the frozen listener.
  const auto f = l.file("domain_id: 131\nstop_timeout: 2.5\nprocesses:\n"
                        "  - {name: listener, graph: " + graph("cmd_listener.yaml") + "}\n"
                        "  - {name: robot, graph: " + graph("cmd_constant.yaml") + "}\n");
  auto launcher = l.start(f);
  ASSERT_TRUE(eventually([&] { return l.pid_of("robot") > 0 && l.pid_of("listener") > 0; }, 10000ms)) << l.log();
  std::this_thread::sleep_for(1000ms);
  const pid_t listener = l.pid_of("listener");
  ::kill(listener, SIGSTOP);  // a process that no longer reacts to SIGTERM
  launcher->signal(SIGINT);
  const int status = launcher->wait(20000ms);
  ::kill(listener, SIGKILL);  // in case the launcher failed to
  ASSERT_NE(status, -1) << l.log();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 3) << "a killed process is a failure\n" << l.log();
  const std::string log = l.log();
  EXPECT_NE(log.find("stopping (received Interrupt)"), std::string::npos) << log;
  EXPECT_NE(log.find("robot exited with status 0, stopped by the launcher"), std::string::npos) << log;
  EXPECT_NE(log.find("listener killed by signal 9"), std::string::npos) << log;
  EXPECT_NE(log.find("after the stop timeout"), std::string::npos) << log;
}

TEST(Launch, AFailingProcessIsReportedAndStopAllStopsTheOthers) {
  Launch l("failing");
  const auto f = l.file("domain_id: 132\nstop_timeout: 3\nprocesses:\n"
                        "  - {name: robot, graph: " + graph("cmd_constant.yaml") + "}\n"
                        "  - {name: broken, graph: " + graph("bad_graph.yaml") + ", on_exit: stop_all, delay: 0.5}\n");
  auto launcher = l.start(f);
  const int status = launcher->wait(30000ms);
  ASSERT_NE(status, -1) << l.log();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 3) << l.log();
  const std::string log = l.log();
  EXPECT_NE(log.find("broken exited with status 2"), std::string::npos) << log;
  EXPECT_NE(log.find("stopping (broken exited)"), std::string::npos) << log;
  EXPECT_NE(log.find("robot exited with status 0, stopped by the launcher"), std::string::npos) << log;
  EXPECT_NE(read_file(l.dir / "out" / "broken" / "console.log").find("no.such_block"), std::string::npos);
}

TEST(Launch, BadLaunchFilesAreRefusedWithTheirLine) {
  Launch l("bad");
  const auto f = l.file("domain_id: 133\nprocess:\n  - {name: a, graph: x.yaml}\n");
  auto launcher = l.start(f);
  const int status = launcher->wait(10000ms);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << l.log();
  EXPECT_NE(l.log().find("launch.yaml:2:1: error: unknown key 'process' in a launch file"), std::string::npos)
      << l.log();
}

// The deployment's duration ends a start delay too: nothing waits out an hour's delay after the run is over.
TEST(Launch, TheDurationCutsAStartDelayShort) {
  Launch l("delay");
  const auto f = l.file("domain_id: 136\nduration: 0.5\nprocesses:\n"
                        "  - {name: late, graph: " + graph("cmd_listener.yaml") + ", delay: 3600}\n");
  auto launcher = l.start(f);
  const int status = launcher->wait(30000ms);  // a hang guard, far above the 0.5 s it takes
  ASSERT_NE(status, -1) << l.log();
  EXPECT_TRUE(WIFEXITED(status)) << l.log();
  EXPECT_NE(l.log().find("stopping (duration reached)"), std::string::npos) << l.log();
  EXPECT_NE(l.log().find("late not started"), std::string::npos) << l.log();
}

// Values are checked like block parameters, all of them, each at its line and column; nothing starts.
TEST(Launch, BadValuesAreRefusedWithTheirRangeAndPosition) {
  Launch l("badvalues");
  const auto f = l.file("domain_id: 300\nstop_timeout: .nan\nduration: -1\nnetwork: lan\nprocesses:\n"
                        "  - {name: a, graph: x.yaml, delay: 1e300}\n"
                        "  - {name: 'b c', graph: y.yaml, on_exit: sometimes, args: [1, [2]]}\n"
                        "  - {graph: z.yaml}\n");
  auto launcher = l.start(f);
  const int status = launcher->wait(10000ms);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << l.log();
  const std::string log = l.log();
  for (const char* expected : {"launch.yaml:1:12: error: parameter 'domain_id' = 300 is out of range",
                               "launch.yaml:2:15: error: parameter 'stop_timeout'", "launch.yaml:3:11: error:",
                               "launch.yaml:4:10: error:", "launch.yaml:6:37: error: parameter 'delay'",
                               "launch.yaml:7:12: error: a process name", "launch.yaml:7:43: error:",
                               "launch.yaml:7:64: error: args is a list of strings",
                               "launch.yaml:8:5: error: a process needs 'name'"}) {
    EXPECT_NE(log.find(expected), std::string::npos) << expected << "\n" << log;
  }
  EXPECT_EQ(log.find("trellis launch:"), std::string::npos) << "nothing was started\n" << log;
}

}  // namespace
