// RAII owners for Cyclone DDS domains and participants, and ROS 2 topic-name mapping.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "io/dds/security.h"

namespace trellis::dds {

// Highest usable domain id: RTPS's default port mapping (7400 + 250 * id + offsets) must stay below 65536.
inline constexpr uint32_t kMaxDomainId = 232;

namespace detail {
// Owns one DDS entity handle; dds_delete on destruction (which also deletes the entity's children).
// Children hold a shared_ptr to their parent's Entity, so destruction order never matters.
class Entity {
 public:
  explicit Entity(dds_entity_t handle, std::shared_ptr<const Entity> parent = nullptr) noexcept
      : handle_(handle), parent_(std::move(parent)) {}
  ~Entity();
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t handle() const noexcept { return handle_; }

 private:
  dds_entity_t handle_;
  std::shared_ptr<const Entity> parent_;
};
}  // namespace detail

// A DDS domain created in this process with an explicit configuration (the XML of loopback_config() or
// network_config(), or anything CYCLONEDDS_URI accepts). One Domain per domain id per process: every Participant
// on that id in this process uses it. Without a Domain, participants use the CYCLONEDDS_URI environment variable.
class Domain {
 public:
  // Throws Error for an invalid domain id (> kMaxDomainId), an invalid configuration, or when this process already
  // has the domain (create one Domain and share it).
  Domain(uint32_t domain_id, const std::string& config_xml);
  uint32_t id() const noexcept { return id_; }
  dds_entity_t handle() const noexcept { return entity_->handle(); }

 private:
  friend class Participant;
  uint32_t id_;
  std::shared_ptr<const detail::Entity> entity_;
};

class Participant {
 public:
  // A participant on a domain created in this process (keeps the domain alive).
  explicit Participant(const Domain& domain);
  // A participant on domain_id with the configuration from CYCLONEDDS_URI (or Cyclone's defaults), or with the
  // Domain of that id that this process created. Throws Error for an invalid domain id or configuration.
  explicit Participant(uint32_t domain_id);
  // Convenience: creates a Domain with config_xml and a participant on it (one per process and domain id).
  Participant(uint32_t domain_id, const std::string& config_xml);
  // A participant of its own identity on a domain of this process (security by QoS properties, dds.sec.*), so
  // that one process can hold participants of several identities (tests). Throws SecurityError for a bad file
  // (check_security_files) and Error when Cyclone refuses the participant.
  Participant(const Domain& domain, const SecurityFiles& security);
  // The same on domain_id as configured by CYCLONEDDS_URI (or this process's Domain of that id).
  Participant(uint32_t domain_id, const SecurityFiles& security);

  dds_entity_t handle() const noexcept { return entity_->handle(); }
  uint32_t domain_id() const noexcept { return domain_id_; }
  const std::shared_ptr<const detail::Entity>& entity() const noexcept { return entity_; }

 private:
  void create(uint32_t domain_id, std::shared_ptr<const detail::Entity> domain, const dds_qos_t* qos = nullptr);
  void create_secured(uint32_t domain_id, std::shared_ptr<const detail::Entity> domain,
                      const SecurityFiles& security);
  uint32_t domain_id_ = 0;
  std::shared_ptr<const detail::Entity> entity_;
};

// ROS 2 topic name -> DDS topic name: "cmd_vel" and "/cmd_vel" -> "rt/cmd_vel", "/a200_0000/cmd_vel" ->
// "rt/a200_0000/cmd_vel". Relative names resolve against the root namespace. Throws Error(BAD_PARAMETER) for a
// name ROS 2 would reject (empty, "//", trailing '/', characters other than [A-Za-z0-9_/], a token starting with a
// digit).
std::string ros_topic_to_dds(std::string_view ros_name);

}  // namespace trellis::dds
