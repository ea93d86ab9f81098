#include "io/dds/endpoint.h"

#include <thread>

namespace trellis::dds::detail {

std::shared_ptr<const Entity> create_topic(const Participant& participant, const dds_topic_descriptor_t& desc,
                                           const std::string& dds_name) {
  // Cyclone 0.10 lets one topic name carry several types (XTypes); ROS 2 and trellis allow one. A second type on a
  // name this process already uses is a wiring error: refuse it. (Across processes, endpoints of different types
  // simply never match; a reader then sees no writer.)
  const dds_entity_t existing =
      dds_find_topic(DDS_FIND_SCOPE_LOCAL_DOMAIN, participant.handle(), dds_name.c_str(), nullptr, 0);
  if (existing > 0) {
    char type[256] = "";
    const dds_return_t rc = dds_get_type_name(existing, type, sizeof type);
    (void)dds_delete(existing);
    if (rc >= 0 && std::string_view(type) != desc.m_typename)
      throw Error("create topic '" + dds_name + "' of type " + desc.m_typename +
                      ": type mismatch, the topic exists in" + " this process with type " + type,
                  DDS_RETCODE_PRECONDITION_NOT_MET);
  }
  const dds_entity_t t = dds_create_topic(participant.handle(), &desc, dds_name.c_str(), nullptr, nullptr);
  if (t < 0) throw Error("create topic '" + dds_name + "' of type " + desc.m_typename, t);
  return std::make_shared<const Entity>(t, participant.entity());
}

namespace {
std::shared_ptr<const Entity> create_endpoint(bool reader, const std::shared_ptr<const Entity>& topic,
                                              dds_entity_t participant, const QosProfile& profile,
                                              const std::string& topic_name) {
  const QosPtr qos = make_qos(profile, reader ? Endpoint::Reader : Endpoint::Writer);
  const dds_entity_t e = reader ? dds_create_reader(participant, topic->handle(), qos.get(), nullptr)
                                : dds_create_writer(participant, topic->handle(), qos.get(), nullptr);
  if (e < 0) throw Error(std::string(reader ? "create reader on '" : "create writer on '") + topic_name + "'", e);
  return std::make_shared<const Entity>(e, topic);
}
}  // namespace

std::shared_ptr<const Entity> create_reader(const std::shared_ptr<const Entity>& topic, dds_entity_t participant,
                                            const QosProfile& qos, const std::string& topic_name) {
  return create_endpoint(true, topic, participant, qos, topic_name);
}

std::shared_ptr<const Entity> create_writer(const std::shared_ptr<const Entity>& topic, dds_entity_t participant,
                                            const QosProfile& qos, const std::string& topic_name) {
  return create_endpoint(false, topic, participant, qos, topic_name);
}

uint32_t matched_writers(dds_entity_t reader) {
  dds_subscription_matched_status_t st;
  check(dds_get_subscription_matched_status(reader, &st), "subscription matched status");
  return st.current_count;
}

uint32_t matched_readers(dds_entity_t writer) {
  dds_publication_matched_status_t st;
  check(dds_get_publication_matched_status(writer, &st), "publication matched status");
  return st.current_count;
}

std::string entity_name(dds_entity_t topic) {
  char buf[256];
  const dds_return_t rc = check(dds_get_name(topic, buf, sizeof buf), "topic name");
  (void)rc;
  return buf;
}

std::string entity_type_name(dds_entity_t topic) {
  char buf[256];
  check(dds_get_type_name(topic, buf, sizeof buf), "topic type name");
  return buf;
}

void sleep_briefly() { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }

}  // namespace trellis::dds::detail
