// trellis_dds_security_peer: the other processes of the DDS Security tests (security_test.cpp). Loopback only;
// exits on SIGTERM or after --seconds (default 30).
//
//   trellis_dds_security_peer --domain D --tag T [--enclave DIR] [--joy X] [--twist X] [--relay] [--seconds S]
//     --enclave DIR  secured with the SROS2-style enclave DIR (cert.pem, key.pem, ...); without: no security at
//                    all (an unauthenticated participant)
//     --joy X        writes sensor_msgs/Joy on rt/joy every 5 ms, axes = [X, 0]
//     --twist X      writes geometry_msgs/Twist on rt/cmd_vel every 5 ms, linear.x = X
//     --relay        the robot's part of the loop: reads rt/joy and writes rt/cmd_vel with linear.x = axes[0]
// Exit status: 0; 3 when security refused a writer or reader it was asked for (it keeps running the others, and
// prints "refused <topic>: <error>"); 1 for any other error.
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

#include "io/dds/dds.h"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using namespace trellis::dds;
namespace m = trellis::dds::msg;

// An endpoint that security may refuse: empty then, and the refusal is reported.
template <class E>
std::optional<E> try_endpoint(const Participant& p, const char* topic, const QosProfile& qos, bool& refused) {
  try {
    return std::optional<E>(std::in_place, p, topic, qos);
  } catch (const Error& e) {
    std::cout << "refused " << topic << ": " << e.what() << std::endl;
    refused = true;
    return std::nullopt;
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  long domain = -1;
  std::string tag, enclave;
  std::optional<float> joy_value;
  std::optional<double> twist_value;
  bool relay = false;
  double seconds = 30;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--domain" && has_value) domain = std::strtol(argv[++i], nullptr, 10);
    else if (a == "--tag" && has_value) tag = argv[++i];
    else if (a == "--enclave" && has_value) enclave = argv[++i];
    else if (a == "--joy" && has_value) joy_value = std::strtof(argv[++i], nullptr);
    else if (a == "--twist" && has_value) twist_value = std::strtod(argv[++i], nullptr);
    else if (a == "--relay") relay = true;
    else if (a == "--seconds" && has_value) seconds = std::strtod(argv[++i], nullptr);
    else {
      std::cerr << "trellis_dds_security_peer: bad argument '" << a << "'\n";
      return 1;
    }
  }
  if (domain < 0 || tag.empty()) {
    std::cerr << "trellis_dds_security_peer: --domain and --tag are required\n";
    return 1;
  }
  try {
    // The XML path: the <Security> element in the domain's configuration, as a deployed process has it.
    LoopbackConfig config{.discovery_tag = tag};
    if (!enclave.empty()) config.security = enclave_files(enclave);
    Domain d(static_cast<uint32_t>(domain), loopback_config(config));
    Participant p(d);
    bool refused = false;
    const bool want_joy_writer = joy_value.has_value();
    const bool want_twist_writer = twist_value.has_value() || relay;
    std::optional<Writer<m::Joy>> joy;
    std::optional<Writer<m::Twist>> twist;
    std::optional<Reader<m::Joy>> joy_in;
    if (want_joy_writer) joy = try_endpoint<Writer<m::Joy>>(p, "joy", QosProfile::ros_default(), refused);
    if (want_twist_writer)
      twist = try_endpoint<Writer<m::Twist>>(p, "cmd_vel", QosProfile::ros_default(), refused);
    if (relay) joy_in = try_endpoint<Reader<m::Joy>>(p, "joy", QosProfile::sensor_data(), refused);
    std::cout << "ready" << std::endl;

    Sample<m::Joy> out;
    if (joy_value) {
      seq_resize(out->axes, 2);
      out->axes._buffer[0] = *joy_value;
      out->axes._buffer[1] = 0.0f;
    }
    Sample<m::Joy> in;
    m::Twist command{};
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    auto next_write = std::chrono::steady_clock::now();
    while (!g_stop && std::chrono::steady_clock::now() < deadline) {
      if (joy_in && twist && joy_in->take_latest(in) && in->axes._length > 0) {
        command.linear.x = in->axes._buffer[0];
        twist->write(command);
      }
      if (std::chrono::steady_clock::now() >= next_write) {
        next_write += std::chrono::milliseconds(5);
        if (joy) joy->write(out);
        if (twist && twist_value) {
          command.linear.x = *twist_value;
          twist->write(command);
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return refused ? 3 : 0;
  } catch (const std::exception& e) {
    std::cerr << "trellis_dds_security_peer: " << e.what() << "\n";
    return 1;
  }
}
