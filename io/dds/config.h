// Cyclone DDS configurations (the XML that CYCLONEDDS_URI or dds_create_domain takes) for trellis processes.
//
// loopback_config(): everything stays on the loopback interface (127.0.0.1): tests, benchmarks, and the launcher
// that runs robot, operator station and simulated robot as processes on one machine.
// network_config(): a real interface (Wi-Fi or Ethernet to the robot). Documented in docs/dds.md; not exercised by
// the tests off loopback.
//
// Both set a discovery tag: participants only discover peers with the same tag, so concurrent runs (two test
// processes, two engineers on one machine) on the same domain id never see each other.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/dds/security.h"

namespace trellis::dds {

struct LoopbackConfig {
  // Participants discover only peers with the same tag. Empty: no tag (sees every participant on the domain id).
  std::string discovery_tag{};
  // false (default): no multicast at all; SPDP goes by unicast to 127.0.0.1 for participant indices
  // 0..max_auto_participant_index, so no packet ever leaves for another address. true: multicast on lo (the
  // interface is forced multicast-capable, traffic still stays on loopback), no participant-index limit.
  bool multicast = false;
  // Unicast discovery only: the number of participants (processes) that can find each other on this machine is
  // max_auto_participant_index + 1 per domain id.
  int max_auto_participant_index = 50;
  // Unicast discovery only: further loopback peers besides 127.0.0.1 (e.g. "127.0.0.2"); each must be an IPv4
  // address in 127.0.0.0/8, anything else is refused.
  std::vector<std::string> extra_peers{};
  // DDS Security (io/dds/security.h): the <Security> element with these files; none: no security.
  std::optional<SecurityFiles> security{};
};

// The XML configuration for loopback-only operation. Throws std::invalid_argument on a bad value.
std::string loopback_config(const LoopbackConfig& config = {});

struct NetworkConfig {
  // The interface: a name ("wlan0", "eth0", "lo") or an IPv4 address of this machine ("192.168.131.20").
  std::string interface {};
  // Multicast discovery on the interface. On Wi-Fi, multicast is slow and lossy: prefer false with unicast peers.
  bool multicast = false;
  // Unicast discovery peers (addresses or host names), e.g. the robot's and the operator station's addresses.
  // Needed when multicast is false (the local address is probed too, so list every machine).
  std::vector<std::string> peers{};
  std::string discovery_tag{};
  int max_auto_participant_index = 50;
  std::optional<SecurityFiles> security{};
};

// The XML configuration for a real network interface. Throws std::invalid_argument on a bad value (empty
// interface, multicast false without peers).
std::string network_config(const NetworkConfig& config);

// A discovery tag unique to this process and call: "<prefix>-<pid>-<counter>-<random>". For tests.
std::string unique_discovery_tag(std::string_view prefix);

// Escapes &, <, >, " and ' for use in XML text or attribute values.
std::string xml_escape(std::string_view text);

}  // namespace trellis::dds
