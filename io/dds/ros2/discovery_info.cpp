#include "io/dds/ros2/discovery_info.h"

#include <cstring>

#include "io/dds/endpoint.h"
#include "io/dds/error.h"

namespace trellis::dds::ros2 {
namespace {

// Entities under `parent`, however many there are.
std::vector<dds_entity_t> children_of(dds_entity_t parent) {
  std::vector<dds_entity_t> out(16);
  for (;;) {
    const dds_return_t n = check(dds_get_children(parent, out.data(), out.size()), "list DDS entities");
    if (static_cast<std::size_t>(n) <= out.size()) {
      out.resize(static_cast<std::size_t>(n));
      return out;
    }
    out.resize(static_cast<std::size_t>(n));
  }
}

// The DDS topic name of a reader or writer; empty for any other entity.
std::string topic_name_of(dds_entity_t endpoint) {
  const dds_entity_t topic = dds_get_topic(endpoint);
  if (topic <= 0) return {};
  char name[512] = "";
  if (dds_get_name(topic, name, sizeof name) < 0) return {};
  return name;
}

bool is_name_token(std::string_view t) {
  if (t.empty() || (t.front() >= '0' && t.front() <= '9')) return false;
  for (char c : t) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

template <std::size_t N>
bool copy_bounded(char (&dst)[N], const std::string& src) noexcept {
  if (src.size() >= N) return false;
  std::memcpy(dst, src.c_str(), src.size() + 1);
  return true;
}

}  // namespace

msg::Gid gid_of(dds_entity_t entity) {
  dds_guid_t guid;
  check(dds_get_guid(entity, &guid), "GUID of a DDS entity");
  msg::Gid gid{};
  static_assert(sizeof gid.data == sizeof guid.v, "rmw_dds_common 2.0's Gid holds exactly a DDS GUID");
  std::memcpy(gid.data, guid.v, sizeof gid.data);
  return gid;
}

RosEndpoints ros_endpoints_of(dds_entity_t participant) {
  RosEndpoints e;
  for (dds_entity_t group : children_of(participant)) {
    // Topics have no children; publishers hold writers, subscribers hold readers.
    for (dds_entity_t endpoint : children_of(group)) {
      if (topic_name_of(endpoint).rfind("rt/", 0) != 0) continue;
      if (dds_get_subscriber(endpoint) > 0)
        e.readers.push_back(gid_of(endpoint));
      else if (dds_get_publisher(endpoint) > 0)
        e.writers.push_back(gid_of(endpoint));
    }
  }
  return e;
}

std::string invalid_node_name(std::string_view name) {
  if (name.empty()) return "is empty";
  if (name.size() > 255) return "is longer than 255 characters";
  if (!is_name_token(name)) return "must match [A-Za-z_][A-Za-z0-9_]*";
  return {};
}

std::string invalid_node_namespace(std::string_view ns) {
  if (ns.empty() || ns.front() != '/') return "must start with '/'";
  if (ns.size() > 255) return "is longer than 255 characters";
  if (ns == "/") return {};
  if (ns.back() == '/') return "must not end with '/' (except the root namespace \"/\")";
  std::string_view rest = ns.substr(1);
  while (!rest.empty()) {
    const std::size_t slash = rest.find('/');
    if (!is_name_token(rest.substr(0, slash))) return "has a token not matching [A-Za-z_][A-Za-z0-9_]*";
    rest = slash == std::string_view::npos ? std::string_view{} : rest.substr(slash + 1);
  }
  return {};
}

DiscoveryInfoWriter::DiscoveryInfoWriter(const Participant& participant)
    : topic_(detail::create_topic(participant, rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc,
                                  kDiscoveryTopic)),
      writer_(detail::create_writer(topic_, participant.handle(),
                                    QosProfile{}
                                        .with_reliability(Reliability::Reliable)
                                        .with_durability(Durability::TransientLocal)
                                        .with_history(History::KeepLast)
                                        .with_depth(1),
                                    kDiscoveryTopic)),
      gid_(gid_of(participant.handle())) {}

bool DiscoveryInfoWriter::publish(const NodeIdentity& node, const RosEndpoints& endpoints) noexcept {
  msg::NodeEntitiesInfo info{};
  if (!copy_bounded(info.node_namespace, node.ns) || !copy_bounded(info.node_name, node.name)) return false;
  // The sequences borrow the vectors' storage (_release = false): dds_write only reads them.
  info.reader_gid_seq._buffer = const_cast<msg::Gid*>(endpoints.readers.data());
  info.reader_gid_seq._length = info.reader_gid_seq._maximum = static_cast<std::uint32_t>(endpoints.readers.size());
  info.writer_gid_seq._buffer = const_cast<msg::Gid*>(endpoints.writers.data());
  info.writer_gid_seq._length = info.writer_gid_seq._maximum = static_cast<std::uint32_t>(endpoints.writers.size());
  msg::ParticipantEntitiesInfo sample{};
  sample.gid = gid_;
  sample.node_entities_info_seq._buffer = &info;
  sample.node_entities_info_seq._length = sample.node_entities_info_seq._maximum = 1;
  return dds_write(writer_->handle(), &sample) == DDS_RETCODE_OK;
}

bool DiscoveryInfoWriter::publish_no_nodes() noexcept {
  msg::ParticipantEntitiesInfo sample{};
  sample.gid = gid_;
  return dds_write(writer_->handle(), &sample) == DDS_RETCODE_OK;
}

}  // namespace trellis::dds::ros2
