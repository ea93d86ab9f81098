// The field setup on one machine: the robot (controller), the operator station and the simulated robot as three
// `trellis deploy` processes started by `trellis launch`, on loopback only (domain 140, a discovery tag of this
// test). The shipped deployment files (graphs/deploy/*.yaml) are used as they are, with their base graph
// replaced by tests/deploy/graphs/field_base.yaml, a stand-in for graphs/exp8.yaml with the same block names
// whose operator stops at 6 s instead of exp8's 100 s (docs/deploy.md compares exp8 itself deployed and simulated).
//
// Timeline (wall clock from the launch, about 33 s in all):
//   0-23 s   the orchard mission: tracking, the operator model's stop (operator time 6-10 s), recovery;
//   23 s     the operator process is killed (SIGKILL): after 0.25 s the robot treats the stick as released and
//            continues automatically (u = u_a);
//   27 s     the simulated robot, the pose publisher, is killed: after 0.3 s the robot sends zero commands;
//   29.5 s   SIGINT to the launcher: the robot stops, its last command is zero.
// Every process logs CLOCK_MONOTONIC (io.monotonic_clock), which places the kills on each log's time axis.

#include <gtest/gtest.h>

#include <algorithm>
#include <regex>

#include "deploy_test_support.h"

namespace {

using namespace trellis::deploy_test;
namespace m = trellis::dds::msg;

const bool kAlarm = install_alarm(90);
constexpr std::uint32_t kDomain = 140;

// Deadlines configured in graphs/deploy/robot.yaml.
constexpr double kJoyDeadline = 0.25;
constexpr double kPoseDeadline = 0.3;
// How late after a deadline the fail-safe may show in the log: one robot tick (10 ms), the publisher's period
// before the kill (Joy 10 ms; the pose is published at 10 Hz, so its last sample may be up to 100 ms before the
// kill, which makes the stop come earlier, not later), plus scheduling on a loaded 2-core machine.
constexpr double kLateness = 0.06;

std::string rebased(const fs::path& file, const fs::path& base) {
  const std::string text = read_file(file);
  return std::regex_replace(text, std::regex("\nbase: [^\n]*"), "\nbase: " + base.string());
}

// The first row at or after index `from` where pred holds; -1 if none.
template <class F>
long first_row(const Csv& c, std::size_t from, F pred) {
  for (std::size_t i = from; i < c.rows(); ++i)
    if (pred(i)) return static_cast<long>(i);
  return -1;
}
// The row whose monotonic clock is closest to (at or after) t.
std::size_t row_at_wall(const Csv& c, double t) {
  const auto& w = c["wall.t[0]"];
  return static_cast<std::size_t>(std::lower_bound(w.begin(), w.end(), t) - w.begin());
}
double max_over(const Csv& c, const std::string& col, std::size_t a, std::size_t b) {
  double v = 0;
  for (std::size_t i = a; i < b && i < c.rows(); ++i) v = std::max(v, std::abs(c[col][i]));
  return v;
}

TEST(FieldOnLoopback, FollowsStopsAndFailsSafe) {
  const fs::path dir = fs::temp_directory_path() / ("trellis_field_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path base = fs::absolute("tests/deploy/graphs/field_base.yaml");
  for (const char* g : {"robot", "operator", "sim_robot"})
    std::ofstream(dir / (std::string(g) + ".yaml")) << rebased(fs::path("graphs/deploy") / (std::string(g) + ".yaml"), base);
  std::ofstream(dir / "launch.yaml") << "name: field_test\ndomain_id: " << kDomain
                                     << "\nnetwork: loopback\ndiscovery_tag: auto\nstop_timeout: 5\nprocesses:\n"
                                        "  - {name: sim_robot, graph: sim_robot.yaml}\n"
                                        "  - {name: robot, graph: robot.yaml, on_exit: stop_all}\n"
                                        "  - {name: operator, graph: operator.yaml}\n";
  // The reference the robot must follow: the same graph simulated (0.3 s of computing).
  {
    Child sim(TRELLIS_CLI, {"run", base.string(), "--set", "clock.duration=23", "--no-plots", "-o", (dir / "sim").string()},
              {}, (dir / "sim.log").string());
    ASSERT_NE(sim.wait(30000ms), -1);
    ASSERT_TRUE(WIFEXITED(sim.status()) && WEXITSTATUS(sim.status()) == 0) << read_file(dir / "sim.log");
  }

  // This test listens to the velocity command too (as the Husky's driver would).
  const std::string tag = trellis::dds::unique_discovery_tag("trellis-field-test");
  trellis::dds::Domain domain(kDomain, trellis::dds::loopback_config({.discovery_tag = tag}));
  trellis::dds::Participant participant(domain);
  trellis::dds::Reader<m::Twist> cmd_vel(participant, "cmd_vel", trellis::dds::QosProfile::ros_default().with_depth(1));

  const double t0 = monotonic_now_s();
  Child launcher(TRELLIS_CLI, {"launch", (dir / "launch.yaml").string(), "-o", (dir / "out").string()},
                 {{"TRELLIS_DDS_TAG", tag}}, (dir / "launch.log").string());
  auto pid_of = [&](const std::string& name) -> pid_t {
    const std::string text = read_file(dir / "launch.log");
    const std::string key = "trellis launch: " + name + " pid ";
    const auto at = text.find(key);
    return at == std::string::npos ? 0 : static_cast<pid_t>(std::atol(text.c_str() + at + key.size()));
  };
  ASSERT_TRUE(eventually([&] { return pid_of("operator") > 0; }, 10000ms)) << read_file(dir / "launch.log");
  const pid_t operator_pid = pid_of("operator"), sim_pid = pid_of("sim_robot");
  const pid_t group = sim_pid;  // the children's process group (the first child's pid)
  struct GroupKiller {  // whatever happens below, no process outlives the test
    pid_t g;
    ~GroupKiller() { ::kill(-g, SIGKILL); }
  } killer{group};

  m::Twist last{};
  int received = 0;
  auto drain = [&] {
    while (cmd_vel.take_latest(last)) ++received;
  };
  auto sleep_until = [&](double t) {
    while (monotonic_now_s() < t0 + t) {
      drain();
      std::this_thread::sleep_for(5ms);
    }
  };
  sleep_until(23.0);
  const double kill_operator = monotonic_now_s();
  ::kill(operator_pid, SIGKILL);
  sleep_until(27.0);
  const double kill_pose = monotonic_now_s();
  ::kill(sim_pid, SIGKILL);
  sleep_until(28.0);
  drain();
  const m::Twist after_pose_kill = last;
  sleep_until(29.5);
  launcher.signal(SIGINT);
  const int status = launcher.wait(15000ms);
  std::this_thread::sleep_for(100ms);
  drain();
  ASSERT_NE(status, -1) << read_file(dir / "launch.log");
  const std::string launch_log = read_file(dir / "launch.log");
  // Two processes were killed (by this test): the launcher reports them and exits with 3.
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 3) << launch_log;
  EXPECT_NE(launch_log.find("operator killed by signal 9"), std::string::npos) << launch_log;
  EXPECT_NE(launch_log.find("sim_robot killed by signal 9"), std::string::npos) << launch_log;
  EXPECT_NE(launch_log.find("robot exited with status 0, stopped by the launcher"), std::string::npos) << launch_log;

  // ---- over DDS, as the base sees it -----------------------------------------------------------------------
  EXPECT_GT(received, 2000) << "commands received by this test's cmd_vel reader";
  EXPECT_EQ(after_pose_kill.linear.x, 0.0) << "a second after the pose publisher died the command is zero";
  EXPECT_EQ(after_pose_kill.angular.z, 0.0);
  EXPECT_EQ(last.linear.x, 0.0) << "the last command on shutdown is zero";
  EXPECT_EQ(last.angular.z, 0.0);

  // ---- the robot's log ----------------------------------------------------------------------------------------
  const Csv robot = read_csv(dir / "out" / "robot" / "signals.csv");
  const Csv sim = read_csv(dir / "sim" / "signals.csv");
  ASSERT_GT(robot.rows(), 2500u);
  // (The operator's and the simulated robot's logs end where they were killed, with what their buffers held:
  // everything below is read from the robot's log.)
  const std::string exy = "controller/tracker/error.e_xy[0]";
  const auto robot_row_of_time = [&](double t) { return static_cast<std::size_t>(std::lround(t / 0.01)); };

  // 1. The robot follows the reference. Outside the operator's stop and its recovery (the robot drives at most
  //    1 m/s, max_u, to catch up with the reference), the tracking error of the deployed loop stays within
  //    0.3 m. Why: simulating the same graph gives at most 0.08-0.19 m in these phases over seeds 1-8 (RTK noise
  //    20 mm per axis at 10 Hz, IMU heading noise on the 0.2 m lever arm, the disturbance, and since issue 14
  //    the simulated base's own limits at 10 Hz, plant.base_limiter: 0.08-0.15 m without them); on an idle
  //    machine the deployment adds two 10 ms ticks of transport and scheduling delay (14 mm at 0.7 m/s), but this
  //    test also runs on a loaded 2-core CI machine beside compilers, where the three processes can be delayed by
  //    up to about 0.1 s (0.07 m at 0.7 m/s) plus the trajectory shift that follows: 0.19 + 0.1 m. The recovery
  //    from the stop, at 1 m/s and 3 m/s^2, lasts to about 21 s (0.17-0.24 m at 20-21 s over the seeds), so the
  //    second phase starts there. (An earlier version also bounded the deployed error by the simulation's plus
  //    0.07 m; under load that assumed a latency the machine does not guarantee, and it failed once at 0.18
  //    against 0.148 + 0.07.)
  const double deploy_before = max_over(robot, exy, robot_row_of_time(2.0), robot_row_of_time(6.0));
  const double deploy_after = max_over(robot, exy, robot_row_of_time(21.0), robot_row_of_time(22.5));
  const double sim_before = max_over(sim, exy, robot_row_of_time(2.0), robot_row_of_time(6.0));
  const double sim_after = max_over(sim, exy, robot_row_of_time(21.0), robot_row_of_time(22.5));
  EXPECT_LT(deploy_before, 0.3) << "simulation " << sim_before;
  EXPECT_LT(deploy_after, 0.3) << "simulation " << sim_after;
  // ... and it made progress along the path (the simulation is at about x = 15.6 m at 22.5 s).
  const std::size_t at_kill = row_at_wall(robot, kill_operator);
  ASSERT_LT(at_kill, robot.rows());
  EXPECT_GT(robot["pose.pose[0]"][at_kill], 12.0);
  EXPECT_LT(std::abs(robot["pose.pose[1]"][at_kill]), 0.3) << "still in the first aisle";

  // 2. The operator's stop (operator time 6-10 s, hmi.operator_model: after its 0.25 s reaction delay the hand
  //    holds the stick at rest, its grip ramping in and out over 0.2 s) stops the robot. The robot sees the hold
  //    in the Joy it receives (stick.raw) while the target it publishes asks for speed; the hold must last as
  //    intended, start within a second of the intended time (the processes start within a fraction of a second
  //    of each other), and from 0.8 s into it
  //    to 0.3 s before its end (where the grip starts to ramp out) the command stays below 0.1 m/s (the stick,
  //    held firmly at rest against its feedback spring, deflects by a few hundredths: about 0.05 m/s).
  const auto holding = [&](std::size_t i) {
    return robot["stick.raw[0]"][i] < 0.1 && robot["controller/map.mapped[0]"][i] > 0.3;
  };
  const long hold_start = first_row(robot, robot_row_of_time(3.0), holding);
  ASSERT_GE(hold_start, 0);
  const long hold_end = first_row(robot, static_cast<std::size_t>(hold_start), [&](std::size_t i) { return !holding(i); });
  ASSERT_GT(hold_end, hold_start);
  const double hold_from = robot["time"][static_cast<std::size_t>(hold_start)];
  const double hold_to = robot["time"][static_cast<std::size_t>(hold_end)];
  EXPECT_NEAR(hold_from, 6.0, 1.0);
  EXPECT_NEAR(hold_to - hold_from, 4.0, 0.3);
  const double stop_max =
      max_over(robot, "robot.command[0]", robot_row_of_time(hold_from + 0.8), robot_row_of_time(hold_to - 0.3));
  EXPECT_LT(stop_max, 0.1);
  EXPECT_GT(max_over(robot, "robot.command[0]", robot_row_of_time(2.0), robot_row_of_time(6.0)), 0.5) << "moving before";

  // 3. Operator killed: within the joystick deadline the stick reads as released, and u = u_a from then on.
  const std::size_t k1 = row_at_wall(robot, kill_operator);
  const long released = first_row(robot, k1, [&](std::size_t i) { return robot["stick.released[0]"][i] != 0.0; });
  ASSERT_GE(released, 0);
  const double release_delay = robot["wall.t[0]"][static_cast<std::size_t>(released)] - kill_operator;
  EXPECT_LE(release_delay, kJoyDeadline + kLateness);
  EXPECT_GE(release_delay, kJoyDeadline - 0.1);  // not early: the last Joy left at most a few periods before the kill
  EXPECT_GT(robot["stick.age[0]"][static_cast<std::size_t>(released)], kJoyDeadline);
  EXPECT_LE(robot["stick.age[0]"][static_cast<std::size_t>(released)], kJoyDeadline + kLateness);
  const std::size_t k2 = row_at_wall(robot, kill_pose);
  double worst_blend = 0, worst_target = 0, slowest = 1e9;
  for (std::size_t i = static_cast<std::size_t>(released); i < k2; ++i) {
    EXPECT_EQ(robot["stick.released[0]"][i], 1.0);
    worst_target = std::max({worst_target, std::abs(robot["stick.stick[0]"][i] - robot["controller/map.mapped[0]"][i]),
                             std::abs(robot["stick.stick[1]"][i] - robot["controller/map.mapped[1]"][i])});
    worst_blend = std::max({worst_blend, std::abs(robot["controller/blend.u[0]"][i] - robot["controller/automatic.y[0]"][i]),
                            std::abs(robot["controller/blend.u[1]"][i] - robot["controller/automatic.y[1]"][i])});
    slowest = std::min(slowest, robot["robot.command[0]"][i]);
  }
  EXPECT_EQ(worst_target, 0.0) << "released: the stick reads exactly as its target";
  EXPECT_LT(worst_blend, 1e-12) << "released: u = u_a";
  EXPECT_GT(slowest, 0.3) << "the robot continues automatically";

  // 4. Pose publisher killed: within the pose deadline the command is zero, and stays zero.
  const long stopped = first_row(robot, k2, [&](std::size_t i) {
    return (static_cast<int>(robot["robot.stop_reasons[0]"][i]) & 1) != 0;
  });
  ASSERT_GE(stopped, 0);
  const double stop_delay = robot["wall.t[0]"][static_cast<std::size_t>(stopped)] - kill_pose;
  EXPECT_LE(stop_delay, kPoseDeadline + kLateness);
  EXPECT_GE(stop_delay, kPoseDeadline - 0.1 - 0.05);  // the last pose may have left up to 0.1 s before the kill
  for (std::size_t i = static_cast<std::size_t>(stopped); i < robot.rows(); ++i) {
    ASSERT_EQ(robot["robot.command[0]"][i], 0.0) << "row " << i;
    ASSERT_EQ(robot["robot.command[1]"][i], 0.0) << "row " << i;
  }

  // 5. metrics.json counts it all.
  const std::string metrics = read_file(dir / "out" / "robot" / "metrics.json");
  EXPECT_EQ(metric(metrics, "dds.joy.link_lost_events"), 1) << metrics;
  EXPECT_EQ(metric(metrics, "dds.pose.stale_events"), 1);
  EXPECT_EQ(metric(metrics, "dds.joy.rejected"), 0);
  EXPECT_EQ(metric(metrics, "dds.pose.rejected"), 0);
  EXPECT_EQ(metric(metrics, "dds.cmd_vel.final_zero_sent"), 1);
  // (final_zero_acked is 0 here: the killed simulated robot's reader stays matched until its lease expires, 10 s,
  // so the writer cannot have every acknowledgement; this test's reader did receive the zero, checked above.)
  EXPECT_GT(metric(metrics, "rt_ticks"), 2500);
  std::printf("e_xy max: deploy %.3f / %.3f m, simulation %.3f / %.3f m; stop max %.3f m/s; "
              "release after %.3f s, stop after %.3f s; rt_jitter p99 %.0f ns, rt_overruns %.0f\n",
              deploy_before, deploy_after, sim_before, sim_after, stop_max, release_delay, stop_delay,
              metric(metrics, "rt_jitter_ns_p99"), metric(metrics, "rt_overruns"));
}

}  // namespace
