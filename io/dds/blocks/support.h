// What the DDS blocks (io/dds/blocks/*_block.cpp) share: the domain and transport a block talks on, one
// participant per domain per process, the common parameters (topic, QoS, domain), the monotonic clock, and
// metric names.
//
// Domain and transport, decided once per process (docs/deploy.md, "Domain and transport"):
//   domain id:  the block's `domain_id` if >= 0, else $TRELLIS_DDS_DOMAIN, else $ROS_DOMAIN_ID, else 0.
//   transport:  `transport: auto` (default): $CYCLONEDDS_URI when it is set (the launcher sets it, and so does a
//               ROS 2 robot), else loopback only (127.0.0.1, interface lo, unicast discovery: nothing leaves the
//               machine unless asked to); `loopback`: always loopback_config(); `environment`: whatever
//               $CYCLONEDDS_URI says (Cyclone's defaults, i.e. every interface with multicast, when unset).
//   discovery tag (loopback only): the block's `discovery_tag`, else $TRELLIS_DDS_TAG, else none.
//   security:   DDS Security with the files named by $TRELLIS_DDS_SECURITY_<FIELD> (FIELD one of IDENTITY_CA,
//               IDENTITY_CERTIFICATE, PRIVATE_KEY, PERMISSIONS_CA, GOVERNANCE, PERMISSIONS; `trellis launch`
//               sets them from its `security:` section): all six or none; none: no security. The files are
//               checked (io/dds/security.h) before the participant is created. docs/security.md.
// Every block of a process on one domain id shares one Participant; two blocks that ask for different transports
// on one domain id are an error (reported when the graph is initialised).
//
// DDS entities are created in initialize(), not in the constructor, so `trellis check` and `trellis blocks`
// never touch the network.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/dds/dds.h"
#include "runtime/param.h"

namespace trellis::dds::blocks {

enum class Transport { loopback, environment };

struct DomainSettings {
  std::uint32_t domain_id = 0;
  Transport transport = Transport::loopback;
  std::string discovery_tag;  // loopback only
  std::optional<SecurityFiles> security;
  std::string describe() const;  // "domain 42, loopback, tag 'x'"
  bool operator==(const DomainSettings&) const = default;
};

// From the block's parameters (domain_id, transport, discovery_tag) and the environment; throws ParamError.
DomainSettings resolve_domain(const Params& p);

// The environment variable of a security field: "identity_ca" -> "TRELLIS_DDS_SECURITY_IDENTITY_CA".
std::string security_env_name(std::string_view field);
// The files named by the $TRELLIS_DDS_SECURITY_* variables; none when none is set. Throws ParamError when only
// some are set (naming the missing ones).
std::optional<SecurityFiles> security_from_environment();

// The process's participant for these settings, created on first use. Throws std::runtime_error when this
// process already talks on the domain id with other settings, SecurityError for a bad security file (before any
// DDS entity exists), or Error when Cyclone refuses.
std::shared_ptr<const Participant> shared_participant(const DomainSettings& settings);

// The common parameters of every DDS block: topic, qos, depth, domain_id, transport, discovery_tag.
std::vector<ParamSpec> endpoint_params(const std::string& default_topic, const std::string& default_qos,
                                       const std::string& topic_doc);
// The profile named by `qos` (with `depth` if > 0); throws ParamError.
QosProfile qos_of(const Params& p, const char* qos_param = "qos", const char* depth_param = "depth");
// The ROS 2 topic name of `param`, checked (ros_topic_to_dds); throws ParamError.
std::string topic_of(const Params& p, const char* param = "topic");

// The one wall clock a block may read: CLOCK_MONOTONIC in seconds (MonotonicClock, shared by all processes of
// a machine). Used for sample ages and deadlines; never for the graph's own time.
double monotonic_s() noexcept;
double seconds_of(MonotonicClock::time_point t) noexcept;
// ROS time in ns since the epoch, for header stamps and delay checks: CLOCK_REALTIME, or the /clock time while a
// dds.clock_reader runs (io/dds/ros2/sim_clock.h; 0 before its first sample).
std::int64_t ros_now_ns() noexcept;

// Metric names: "dds.<topic without rt/>.<what>", e.g. "dds.cmd_vel.stop_events".
std::string metric_prefix(std::string_view ros_topic);

// Header helpers.
void stamp_header(msg::Header& header, const std::string& frame_id) noexcept;
double stamp_seconds(const msg::Header& header) noexcept;

// Readers that the DDS blocks of this process created, by DDS topic name (for benchmarks that wait on a block's
// reader, e.g. trellis_deploy_latency_bench). 0 when none.
dds_entity_t find_block_reader(std::string_view dds_topic);
void register_block_reader(const std::string& dds_topic, dds_entity_t reader);
void unregister_block_reader(dds_entity_t reader);

// Parameters for the Joy stick axes and reader freshness, shared by several blocks.
ParamSpec deadline_param(double fallback, const std::string& doc);
ParamSpec max_delay_param();

}  // namespace trellis::dds::blocks
