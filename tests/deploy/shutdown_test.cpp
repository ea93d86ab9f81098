// Shutdown and overrun fail-safes across processes: `trellis deploy` stopped by SIGTERM or SIGINT sends a zero
// velocity command last (and flushes it); the real-time executor's overruns are counted and every tick's command
// is still sent. Loopback only, domains 120..129.

#include <gtest/gtest.h>

#include <thread>

#include "deploy_test_support.h"
#include "runtime/compiled_graph.h"
#include "runtime/registry.h"
#include "runtime/run.h"

namespace {

using namespace trellis;
using namespace trellis::deploy_test;
namespace m = trellis::dds::msg;

const bool kAlarm = install_alarm(60);

struct DeployedCommand {
  std::string tag = dds::unique_discovery_tag("trellis-deploy-shutdown");
  fs::path dir;
  std::map<std::string, std::string> env;
  DeployedCommand(std::uint32_t domain, const std::string& name) {
    dir = fs::temp_directory_path() / ("trellis_deploy_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    env = {{"TRELLIS_DDS_DOMAIN", std::to_string(domain)},
           {"TRELLIS_DDS_TAG", tag},
           {"CYCLONEDDS_URI", dds::loopback_config({.discovery_tag = tag})}};
  }
};

void zero_command_last(int sig, std::uint32_t domain) {
  DeployedCommand d(domain, sig == SIGTERM ? "sigterm" : "sigint");
  dds::Domain dom(domain, dds::loopback_config({.discovery_tag = d.tag}));
  dds::Participant p(dom);
  dds::Reader<m::Twist> reader(p, "cmd_vel");  // ROS 2 default QoS (reliable), as a Husky driver subscribes
  Child robot(TRELLIS_CLI, {"deploy", "tests/deploy/graphs/cmd_constant.yaml", "-o", (d.dir / "out").string()}, d.env,
              (d.dir / "console.log").string());
  ASSERT_GT(robot.pid(), 0);
  m::Twist got{};
  ASSERT_TRUE(eventually([&] { return reader.take_latest(got) && got.linear.x == 0.5; }, 10000ms))
      << read_file(d.dir / "console.log");
  EXPECT_EQ(got.angular.z, 0.2);
  std::this_thread::sleep_for(200ms);
  robot.signal(sig);
  const int status = robot.wait(10000ms);
  ASSERT_NE(status, -1) << "trellis deploy did not exit after the signal";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_file(d.dir / "console.log");
  // Everything the robot sent has arrived (it waited for our acknowledgements); the last one is zero.
  m::Twist last = got;
  int after = 0;
  while (reader.take_latest(last)) ++after;
  EXPECT_EQ(last.linear.x, 0.0) << "the last command on shutdown must be zero";
  EXPECT_EQ(last.angular.z, 0.0);
  const std::string metrics = read_file(d.dir / "out" / "metrics.json");
  EXPECT_EQ(metric(metrics, "dds.cmd_vel.final_zero_sent"), 1) << metrics;
  EXPECT_EQ(metric(metrics, "dds.cmd_vel.final_zero_acked"), 1) << metrics;
  EXPECT_GT(metric(metrics, "dds.cmd_vel.written"), 10);
}

TEST(DeployShutdown, SigtermSendsAZeroCommandLast) { zero_command_last(SIGTERM, 120); }
TEST(DeployShutdown, SigintSendsAZeroCommandLast) { zero_command_last(SIGINT, 121); }

// ---- overruns -------------------------------------------------------------------------------------------------

// A block that takes 25 ms on every 10th hit: with a 10 ms period, the executor overruns there.
class BusyBlock final : public Block {
 public:
  BusyBlock(const Params&, Declarations& d) {
    u_ = d.input("u", 2, "passed through");
    y_ = d.output("y", 2, "u");
    d.sample_time(SampleTime::periodic(Rational::make(1, 100)));
  }
  void output(const Tick& tick) override {
    if (tick.k % 10 == 5) std::this_thread::sleep_for(25ms);
    out(y_) = in(u_);
  }

 private:
  InputPort u_;
  OutputPort y_;
};
TRELLIS_REGISTER_BLOCK((BlockType{"test.busy", "Sleeps 25 ms every 10th hit.", "", {}, factory_of<BusyBlock>()}));

TEST(DeployOverrun, CountedAndEveryTicksCommandStillSent) {
  const std::string tag = dds::unique_discovery_tag("trellis-deploy-overrun");
  const std::uint32_t domain = 122;
  auto p = dds::blocks::shared_participant(loopback_settings(domain, tag));
  dds::Reader<m::Twist> reader(*p, "cmd_vel", dds::QosProfile::ros_default().with_depth(1000));
  const std::string yaml = R"(
name: overrun
clock: {base_period: 0.01, duration: forever}
blocks:
  command: {type: sources.constant, params: {value: [0.3, -0.1]}}
  busy: {type: test.busy}
  robot: {type: dds.cmd_vel_writer, params: {)" + block_dds_params(domain, tag) + R"(}}
wires:
  - command.y -> busy.u
  - busy.y -> robot.u
)";
  auto graph = compile_graph(load_graph_text(yaml, "overrun.yaml", "."));
  const fs::path dir = fs::temp_directory_path() / ("trellis_deploy_overrun_" + std::to_string(::getpid()));
  RealtimeOptions options;
  options.duration_s = 1.0;
  const RunResult r = run_realtime(*graph, dir.string(), options);
  const auto get = [&](const char* name) {
    const auto* v = r.metrics.find(name);
    return v == nullptr ? -1.0 : std::holds_alternative<std::int64_t>(*v) ? static_cast<double>(std::get<std::int64_t>(*v))
                                                                       : std::get<double>(*v);
  };
  EXPECT_GE(get("rt_overruns"), 5) << "one busy tick in ten over a second";
  EXPECT_GT(get("rt_missed_deadlines"), 0);
  // Every executed tick wrote its command, the late ones too, plus the zeros at terminate.
  EXPECT_EQ(get("dds.cmd_vel.written"), get("rt_ticks") + 3);
  // All of them arrived (reliable, a history deep enough for the run), the zero of terminate() last.
  m::Twist last{};
  ASSERT_TRUE(eventually([&] {
    reader.take_latest(last);
    return static_cast<double>(reader.stats().samples) >= get("dds.cmd_vel.written");
  }, 2000ms));
  EXPECT_EQ(static_cast<double>(reader.stats().samples), get("dds.cmd_vel.written"));
  EXPECT_EQ(last.linear.x, 0.0);
}

}  // namespace
