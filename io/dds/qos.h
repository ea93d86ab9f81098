// QoS profiles for trellis readers and writers, matching ROS 2's profiles (rmw_qos_profile_default and
// rmw_qos_profile_sensor_data) so that ROS 2 nodes match our endpoints.
//
// Matching rules that matter (DDS request/offered): a reliable writer serves best-effort and reliable readers; a
// best-effort writer serves only best-effort readers. A transient-local writer serves volatile and transient-local
// readers; a volatile writer serves only volatile readers.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string_view>

namespace trellis::dds {

enum class Reliability { BestEffort, Reliable };
enum class Durability { Volatile, TransientLocal };
enum class History { KeepLast, KeepAll };

struct QosProfile {
  Reliability reliability = Reliability::Reliable;
  Durability durability = Durability::Volatile;
  History history = History::KeepLast;
  int32_t depth = 10;  // KeepLast only
  // Longest a reliable writer may block in write() when its history is full of unacknowledged data (Cyclone
  // throttles above its WHC high-water mark). write() then fails with a timeout instead of stalling the tick.
  // With KeepLast and small samples the history never fills, so write() never blocks at all.
  std::chrono::nanoseconds max_blocking_time = std::chrono::milliseconds(1);

  // ROS 2 default (topics such as cmd_vel): reliable, volatile, keep last 10.
  static QosProfile ros_default();
  // ROS 2 sensor data (high-rate sensors, joystick): best effort, volatile, keep last 5.
  static QosProfile sensor_data();
  // By name, for bindings written in YAML: "default" (or "ros_default", "reliable"), "sensor_data" (or
  // "best_effort"). Throws std::invalid_argument for any other name.
  static QosProfile from_name(std::string_view name);

  QosProfile& with_depth(int32_t d) {
    depth = d;
    return *this;
  }
  QosProfile& with_reliability(Reliability r) {
    reliability = r;
    return *this;
  }
  QosProfile& with_durability(Durability d) {
    durability = d;
    return *this;
  }
  QosProfile& with_history(History h) {
    history = h;
    return *this;
  }
  QosProfile& with_max_blocking_time(std::chrono::nanoseconds t) {
    max_blocking_time = t;
    return *this;
  }
};

struct QosDeleter {
  void operator()(dds_qos_t* q) const noexcept { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

enum class Endpoint { Writer, Reader };

// The Cyclone QoS for a profile: reliability (with max_blocking_time), durability, history, and the data
// representation: writers offer XCDR1 only (plain CDR, what ROS 2 sends and expects); readers accept XCDR1 and,
// leniently, XCDR2. Throws std::invalid_argument for depth < 1 with KeepLast.
QosPtr make_qos(const QosProfile& profile, Endpoint endpoint = Endpoint::Writer);

}  // namespace trellis::dds
