// The ROS 2 graph announcement of a trellis participant: rmw_dds_common/msg/ParticipantEntitiesInfo on the DDS
// topic ros_discovery_info, as rmw_cyclonedds publishes it for every ROS 2 context. With it `ros2 node list`,
// `ros2 node info` and rqt_graph show the trellis process as a node, with its subscriptions and publishers. QoS as
// rmw_cyclonedds: reliable, transient local, keep last 1 (a late `ros2` daemon still receives the last one).
// GIDs as rmw_cyclonedds fills them: the 16 bytes of the entity's DDS GUID (rmw_dds_common.idl).
// docs/dds.md, "ROS 2 graph (ros_discovery_info)".
#pragma once

#include <dds/dds.h>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "io/dds/messages.h"
#include "io/dds/participant.h"

namespace trellis::dds::ros2 {

// The DDS topic (no rt/ prefix: rmw_cyclonedds creates it with avoid_ros_namespace_conventions).
inline constexpr const char* kDiscoveryTopic = "ros_discovery_info";

// The GID of a DDS entity (participant, reader or writer) as rmw_cyclonedds fills it. Throws Error when the
// handle is not an entity with a GUID.
msg::Gid gid_of(dds_entity_t entity);

// The ROS endpoints of a participant: its readers and writers on ROS topics (DDS names starting with "rt/"), found
// by walking its publishers and subscribers; the discovery writer itself is not one.
struct RosEndpoints {
  std::vector<msg::Gid> readers;
  std::vector<msg::Gid> writers;
};
RosEndpoints ros_endpoints_of(dds_entity_t participant);

// A ROS 2 node name ([A-Za-z_][A-Za-z0-9_]*) and namespace ("/" or "/a/b", tokens like names). Empty when valid,
// else why not.
std::string invalid_node_name(std::string_view name);
std::string invalid_node_namespace(std::string_view ns);

struct NodeIdentity {
  std::string name;
  std::string ns = "/";
};

// Publishes the participant's entities info. Create it on the participant whose endpoints it announces.
class DiscoveryInfoWriter {
 public:
  // Throws Error when Cyclone refuses the topic or the writer.
  explicit DiscoveryInfoWriter(const Participant& participant);
  DiscoveryInfoWriter(const DiscoveryInfoWriter&) = delete;
  DiscoveryInfoWriter& operator=(const DiscoveryInfoWriter&) = delete;

  // One node with these endpoints. Returns false when the write fails (names longer than 256 characters
  // included: they do not fit the message).
  bool publish(const NodeIdentity& node, const RosEndpoints& endpoints) noexcept;
  // The participant without nodes (what rmw_cyclonedds sends after its last node is destroyed).
  bool publish_no_nodes() noexcept;
  // The participant's GID, as published.
  const msg::Gid& participant_gid() const noexcept { return gid_; }
  dds_entity_t handle() const noexcept { return writer_->handle(); }

 private:
  std::shared_ptr<const detail::Entity> topic_;
  std::shared_ptr<const detail::Entity> writer_;
  msg::Gid gid_{};
};

}  // namespace trellis::dds::ros2
