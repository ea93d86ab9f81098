// Shared by the DDS tests and their peer process: sample fillers and comparisons for every message type, the list
// of types, loopback domains with their own id and discovery tag, a child-process owner, and a per-test alarm.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "io/dds/dds.h"

namespace trellis::dds::test {

using namespace std::chrono_literals;
namespace m = trellis::dds::msg;

// ---- every message type ----------------------------------------------------------------------------------------

using AllTypes = std::tuple<m::Time, m::Duration, m::Header, m::Vector3, m::Point, m::Quaternion, m::Pose,
                            m::PoseStamped, m::PoseWithCovariance, m::Twist, m::TwistStamped,
                            m::TwistWithCovariance, m::Odometry, m::Joy, m::Imu, m::NavSatStatus, m::NavSatFix,
                            m::Obstacle, m::ObstacleArray, m::SharedControlTelemetry, m::ForceFeedbackTarget>;

template <class Tuple, class F, size_t... I>
void for_each_type_impl(F&& f, std::index_sequence<I...>) {
  (f(static_cast<std::tuple_element_t<I, Tuple>*>(nullptr), I), ...);
}
// f(static_cast<T*>(nullptr), index) for every T in Tuple.
template <class Tuple, class F>
void for_each_type(F&& f) {
  for_each_type_impl<Tuple>(std::forward<F>(f), std::make_index_sequence<std::tuple_size_v<Tuple>>{});
}

// "trellis_test/geometry_msgs/msg/Twist" + suffix: a topic of its own for every type.
template <class T>
std::string test_topic(const std::string& suffix) {
  return std::string("trellis_test/") + MessageTraits<T>::ros_type + suffix;
}

// ---- fill ------------------------------------------------------------------------------------------------------

template <size_t N>
void fill(double (&a)[N], int s) {
  for (size_t i = 0; i < N; ++i) a[i] = s + 0.01 * static_cast<double>(i);
}
inline void fill(m::Time& t, int s) {
  t.sec = 1700000000 + s;
  t.nanosec = 123456u + static_cast<uint32_t>(s);
}
inline void fill(m::Duration& t, int s) {
  t.sec = -3 - s;
  t.nanosec = 999u + static_cast<uint32_t>(s);
}
inline void fill(m::Header& h, int s) {
  fill(h.stamp, s);
  std::snprintf(h.frame_id, sizeof h.frame_id, "frame_%d", s);
}
inline void fill(m::Vector3& v, int s) {
  v.x = s + 0.125;
  v.y = -s - 0.25;
  v.z = 3.5 * s;
}
inline void fill(m::Point& v, int s) {
  v.x = s + 1.5;
  v.y = s + 2.5;
  v.z = s - 3.5;
}
inline void fill(m::Quaternion& q, int s) {
  q.x = 0.1 * s;
  q.y = 0.2;
  q.z = -0.3;
  q.w = 0.9;
}
inline void fill(m::Pose& p, int s) {
  fill(p.position, s);
  fill(p.orientation, s + 1);
}
inline void fill(m::PoseStamped& p, int s) {
  fill(p.header, s);
  fill(p.pose, s + 2);
}
inline void fill(m::PoseWithCovariance& p, int s) {
  fill(p.pose, s);
  fill(p.covariance, s + 3);
}
inline void fill(m::Twist& t, int s) {
  fill(t.linear, s);
  fill(t.angular, s + 7);
}
inline void fill(m::TwistStamped& t, int s) {
  fill(t.header, s);
  fill(t.twist, s + 1);
}
inline void fill(m::TwistWithCovariance& t, int s) {
  fill(t.twist, s);
  fill(t.covariance, s + 5);
}
inline void fill(m::Odometry& o, int s) {
  fill(o.header, s);
  std::snprintf(o.child_frame_id, sizeof o.child_frame_id, "base_link_%d", s);
  fill(o.pose, s + 1);
  fill(o.twist, s + 2);
}
inline void fill(m::Joy& j, int s) {
  fill(j.header, s);
  const uint32_t na = 3 + static_cast<uint32_t>(s % 5), nb = 2 + static_cast<uint32_t>(s % 7);
  seq_resize(j.axes, na);
  seq_resize(j.buttons, nb);
  for (uint32_t i = 0; i < na; ++i) j.axes._buffer[i] = 0.25f * static_cast<float>(i) - 0.5f + 0.001f * s;
  for (uint32_t i = 0; i < nb; ++i)
    j.buttons._buffer[i] = static_cast<int32_t>((i + static_cast<uint32_t>(s)) % 2);
}
inline void fill(m::Imu& u, int s) {
  fill(u.header, s);
  fill(u.orientation, s);
  fill(u.orientation_covariance, s);
  fill(u.angular_velocity, s + 1);
  fill(u.angular_velocity_covariance, s + 2);
  fill(u.linear_acceleration, s + 3);
  fill(u.linear_acceleration_covariance, s + 4);
}
inline void fill(m::NavSatStatus& n, int s) {
  n.status = static_cast<int8_t>(s % 4 - 1);
  n.service = 1u | 8u;
}
inline void fill(m::NavSatFix& n, int s) {
  fill(n.header, s);
  fill(n.status, s);
  n.latitude = 46.33 + 1e-7 * s;
  n.longitude = 11.28 - 1e-7 * s;
  n.altitude = 220.0 + s;
  fill(n.position_covariance, s);
  n.position_covariance_type = 2;
}
inline void fill(m::Obstacle& o, int s) {
  o.id = 100u + static_cast<uint32_t>(s);
  o.x = 10.0 + s;
  o.y = 2.8;
  o.vx = 0.35;
  o.vy = -0.01 * s;
  o.radius = 0.1;
}
inline void fill(m::ObstacleArray& a, int s) {
  fill(a.header, s);
  const uint32_t n = 1 + static_cast<uint32_t>(s % 6);
  seq_resize(a.obstacles, n);
  for (uint32_t i = 0; i < n; ++i) fill(a.obstacles._buffer[i], s + static_cast<int>(i));
}
inline void fill(m::SharedControlTelemetry& t, int s) {
  fill(t.header, s);
  t.tick = 1000000ull + static_cast<uint64_t>(s);
  t.mode = m::telemetry::kModeShared;
  t.error_x_b = 0.1 * s;
  t.error_y_b = -0.2;
  t.error_psi_b = 0.03;
  t.lambda = 0.8;
  t.lyapunov_v = 1.25;
  t.h = 12.5 + s;
  t.epsilon = 0.95;
  t.intent_weight_x = 0.5;
  t.intent_weight_psi = 0.25;
  t.cbf_active = (s % 2) == 1;
  t.cbf_b = 0.4;
  t.cbf_i = 0.6;
  t.cbf_j = 0.5;
  t.u_auto = 0.7;
  t.r_auto = -0.1;
  t.u_cmd = 0.6;
  t.r_cmd = -0.05;
  t.watchdog_flags = m::telemetry::kJoyStale | m::telemetry::kHumanReleased;
  t.overrun_count = 3;
  t.rejected_count = 7;
  t.tick_compute_time = 1.5e-5;
}
inline void fill(m::ForceFeedbackTarget& f, int s) {
  fill(f.header, s);
  f.pitch = 0.45;
  f.roll = -0.05 * s;
  f.pitch_stiffness = 1000;
  f.roll_stiffness = 1000;
  f.enabled = true;
}

// ---- compare ---------------------------------------------------------------------------------------------------

template <size_t N>
bool same(const double (&a)[N], const double (&b)[N]) {
  for (size_t i = 0; i < N; ++i)
    if (a[i] != b[i]) return false;
  return true;
}
template <class Seq>
bool same_seq(const Seq& a, const Seq& b) {
  if (a._length != b._length) return false;
  for (uint32_t i = 0; i < a._length; ++i)
    if (!(a._buffer[i] == b._buffer[i])) return false;
  return true;
}

}  // namespace trellis::dds::test

// The generated types live in the global namespace; so do their comparisons.
inline bool operator==(const builtin_interfaces_msg_dds__Time_& a, const builtin_interfaces_msg_dds__Time_& b) {
  return a.sec == b.sec && a.nanosec == b.nanosec;
}
inline bool operator==(const builtin_interfaces_msg_dds__Duration_& a,
                       const builtin_interfaces_msg_dds__Duration_& b) {
  return a.sec == b.sec && a.nanosec == b.nanosec;
}
inline bool operator==(const std_msgs_msg_dds__Header_& a, const std_msgs_msg_dds__Header_& b) {
  return a.stamp == b.stamp && std::strcmp(a.frame_id, b.frame_id) == 0;
}
inline bool operator==(const geometry_msgs_msg_dds__Vector3_& a, const geometry_msgs_msg_dds__Vector3_& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}
inline bool operator==(const geometry_msgs_msg_dds__Point_& a, const geometry_msgs_msg_dds__Point_& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}
inline bool operator==(const geometry_msgs_msg_dds__Quaternion_& a, const geometry_msgs_msg_dds__Quaternion_& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w;
}
inline bool operator==(const geometry_msgs_msg_dds__Pose_& a, const geometry_msgs_msg_dds__Pose_& b) {
  return a.position == b.position && a.orientation == b.orientation;
}
inline bool operator==(const geometry_msgs_msg_dds__PoseStamped_& a,
                       const geometry_msgs_msg_dds__PoseStamped_& b) {
  return a.header == b.header && a.pose == b.pose;
}
inline bool operator==(const geometry_msgs_msg_dds__PoseWithCovariance_& a,
                       const geometry_msgs_msg_dds__PoseWithCovariance_& b) {
  return a.pose == b.pose && trellis::dds::test::same(a.covariance, b.covariance);
}
inline bool operator==(const geometry_msgs_msg_dds__Twist_& a, const geometry_msgs_msg_dds__Twist_& b) {
  return a.linear == b.linear && a.angular == b.angular;
}
inline bool operator==(const geometry_msgs_msg_dds__TwistStamped_& a,
                       const geometry_msgs_msg_dds__TwistStamped_& b) {
  return a.header == b.header && a.twist == b.twist;
}
inline bool operator==(const geometry_msgs_msg_dds__TwistWithCovariance_& a,
                       const geometry_msgs_msg_dds__TwistWithCovariance_& b) {
  return a.twist == b.twist && trellis::dds::test::same(a.covariance, b.covariance);
}
inline bool operator==(const nav_msgs_msg_dds__Odometry_& a, const nav_msgs_msg_dds__Odometry_& b) {
  return a.header == b.header && std::strcmp(a.child_frame_id, b.child_frame_id) == 0 && a.pose == b.pose &&
         a.twist == b.twist;
}
inline bool operator==(const sensor_msgs_msg_dds__Joy_& a, const sensor_msgs_msg_dds__Joy_& b) {
  return a.header == b.header && trellis::dds::test::same_seq(a.axes, b.axes) &&
         trellis::dds::test::same_seq(a.buttons, b.buttons);
}
inline bool operator==(const sensor_msgs_msg_dds__Imu_& a, const sensor_msgs_msg_dds__Imu_& b) {
  using trellis::dds::test::same;
  return a.header == b.header && a.orientation == b.orientation &&
         same(a.orientation_covariance, b.orientation_covariance) && a.angular_velocity == b.angular_velocity &&
         same(a.angular_velocity_covariance, b.angular_velocity_covariance) &&
         a.linear_acceleration == b.linear_acceleration &&
         same(a.linear_acceleration_covariance, b.linear_acceleration_covariance);
}
inline bool operator==(const sensor_msgs_msg_dds__NavSatStatus_& a, const sensor_msgs_msg_dds__NavSatStatus_& b) {
  return a.status == b.status && a.service == b.service;
}
inline bool operator==(const sensor_msgs_msg_dds__NavSatFix_& a, const sensor_msgs_msg_dds__NavSatFix_& b) {
  return a.header == b.header && a.status == b.status && a.latitude == b.latitude && a.longitude == b.longitude &&
         a.altitude == b.altitude && trellis::dds::test::same(a.position_covariance, b.position_covariance) &&
         a.position_covariance_type == b.position_covariance_type;
}
inline bool operator==(const trellis_msgs_msg_dds__Obstacle_& a, const trellis_msgs_msg_dds__Obstacle_& b) {
  return a.id == b.id && a.x == b.x && a.y == b.y && a.vx == b.vx && a.vy == b.vy && a.radius == b.radius;
}
inline bool operator==(const trellis_msgs_msg_dds__ObstacleArray_& a,
                       const trellis_msgs_msg_dds__ObstacleArray_& b) {
  return a.header == b.header && trellis::dds::test::same_seq(a.obstacles, b.obstacles);
}
inline bool operator==(const trellis_msgs_msg_dds__SharedControlTelemetry_& a,
                       const trellis_msgs_msg_dds__SharedControlTelemetry_& b) {
  return a.header == b.header && a.tick == b.tick && a.mode == b.mode && a.error_x_b == b.error_x_b &&
         a.error_y_b == b.error_y_b && a.error_psi_b == b.error_psi_b && a.lambda == b.lambda &&
         a.lyapunov_v == b.lyapunov_v && a.h == b.h && a.epsilon == b.epsilon &&
         a.intent_weight_x == b.intent_weight_x && a.intent_weight_psi == b.intent_weight_psi &&
         a.cbf_active == b.cbf_active && a.cbf_b == b.cbf_b && a.cbf_i == b.cbf_i && a.cbf_j == b.cbf_j &&
         a.u_auto == b.u_auto && a.r_auto == b.r_auto && a.u_cmd == b.u_cmd && a.r_cmd == b.r_cmd &&
         a.watchdog_flags == b.watchdog_flags && a.overrun_count == b.overrun_count &&
         a.rejected_count == b.rejected_count && a.tick_compute_time == b.tick_compute_time;
}
inline bool operator==(const trellis_msgs_msg_dds__ForceFeedbackTarget_& a,
                       const trellis_msgs_msg_dds__ForceFeedbackTarget_& b) {
  return a.header == b.header && a.pitch == b.pitch && a.roll == b.roll &&
         a.pitch_stiffness == b.pitch_stiffness && a.roll_stiffness == b.roll_stiffness && a.enabled == b.enabled;
}

namespace trellis::dds::test {

// ---- loopback domains ------------------------------------------------------------------------------------------

// Network modes of a test domain; all stay on loopback.
enum class Net { Loopback, LoopbackMulticast, NetworkLo };

inline std::string test_config(Net net, const std::string& tag) {
  switch (net) {
    case Net::Loopback:
      return loopback_config({.discovery_tag = tag});
    case Net::LoopbackMulticast:
      return loopback_config({.discovery_tag = tag, .multicast = true});
    case Net::NetworkLo:
      // The robot's code path (network_config), pointed at the loopback interface.
      return network_config({.interface = "lo", .multicast = false, .peers = {"127.0.0.1"}, .discovery_tag = tag});
  }
  return {};
}
inline const char* net_name(Net net) {
  switch (net) {
    case Net::Loopback:
      return "loopback";
    case Net::LoopbackMulticast:
      return "multicast";
    case Net::NetworkLo:
      return "network-lo";
  }
  return "?";
}

// A domain of this process with its own id (each test passes a distinct one; 150..199 are tests/dds's) and a
// discovery tag unique to this process and call.
struct TestDomain {
  explicit TestDomain(uint32_t id, Net net = Net::Loopback)
      : tag(unique_discovery_tag("trellis-dds-test")), domain(id, test_config(net, tag)) {}
  std::string tag;
  Domain domain;
};

// Polls pred every 200 us until it is true or the timeout passes.
template <class F>
bool eventually(F pred, std::chrono::milliseconds timeout = 5000ms) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (pred()) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(200us);
  }
}

// ---- child processes -------------------------------------------------------------------------------------------

// A child process started with posix_spawn; stopped (SIGTERM, then SIGKILL) when this object goes away.
class ChildProcess {
 public:
  ChildProcess(const std::string& exe, const std::vector<std::string>& args) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, exe.c_str(), nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~ChildProcess() { stop(); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  void signal(int sig) {
    if (pid_ > 0) ::kill(pid_, sig);
  }
  // SIGTERM (and SIGCONT, in case it is stopped), then SIGKILL after the grace period. Returns the wait status.
  int stop(std::chrono::milliseconds grace = 3000ms) {
    if (pid_ <= 0) return status_;
    ::kill(pid_, SIGTERM);
    ::kill(pid_, SIGCONT);
    const auto deadline = std::chrono::steady_clock::now() + grace;
    while (std::chrono::steady_clock::now() < deadline) {
      if (::waitpid(pid_, &status_, WNOHANG) == pid_) {
        pid_ = -1;
        return status_;
      }
      std::this_thread::sleep_for(5ms);
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &status_, 0);
    pid_ = -1;
    return status_;
  }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
};

// ---- per-test alarm --------------------------------------------------------------------------------------------

// Every test of a binary that includes this header gets SIGALRM (which terminates the process) if it runs for
// more than 60 s: nothing here can hang CTest.
class AlarmPerTest : public ::testing::EmptyTestEventListener {
  void OnTestStart(const ::testing::TestInfo&) override { ::alarm(60); }
  void OnTestEnd(const ::testing::TestInfo&) override { ::alarm(0); }
};
inline const bool kAlarmInstalled = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new AlarmPerTest);
  return true;
}();

}  // namespace trellis::dds::test
