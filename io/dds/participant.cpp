#include "io/dds/participant.h"

#include <memory>
#include <string>

#include "io/dds/error.h"

namespace trellis::dds {

detail::Entity::~Entity() {
  // The parent may already have deleted this entity (DDS deletes children with their parent); that is fine.
  if (handle_ > 0) (void)dds_delete(handle_);
}

namespace {
void check_domain_id(uint32_t domain_id, std::string_view what) {
  if (domain_id > kMaxDomainId)
    throw Error(std::string(what) + " on domain " + std::to_string(domain_id) + ": domain id must be in [0, " +
                    std::to_string(kMaxDomainId) + "] (RTPS port mapping)",
                DDS_RETCODE_BAD_PARAMETER);
}
}  // namespace

Domain::Domain(uint32_t domain_id, const std::string& config_xml) : id_(domain_id) {
  check_domain_id(domain_id, "create domain");
  const dds_entity_t d = dds_create_domain(domain_id, config_xml.c_str());
  if (d < 0) {
    std::string context = "create domain " + std::to_string(domain_id);
    if (d == DDS_RETCODE_PRECONDITION_NOT_MET)
      context += " (this process already has it: create one Domain and share it)";
    else
      context += " (is the configuration valid? Cyclone logs the offending element on stderr)";
    throw Error(context, d);
  }
  entity_ = std::make_shared<const detail::Entity>(d);
}

Participant::Participant(const Domain& domain) { create(domain.id(), domain.entity_); }

Participant::Participant(uint32_t domain_id) { create(domain_id, nullptr); }

Participant::Participant(uint32_t domain_id, const std::string& config_xml) {
  const Domain domain(domain_id, config_xml);
  create(domain_id, domain.entity_);
}

Participant::Participant(const Domain& domain, const SecurityFiles& security) {
  create_secured(domain.id(), domain.entity_, security);
}

Participant::Participant(uint32_t domain_id, const SecurityFiles& security) {
  create_secured(domain_id, nullptr, security);
}

void Participant::create_secured(uint32_t domain_id, std::shared_ptr<const detail::Entity> domain,
                                 const SecurityFiles& security) {
  check_security_files(security);
  const std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)> qos(security_qos(security), &dds_delete_qos);
  create(domain_id, std::move(domain), qos.get());
}

void Participant::create(uint32_t domain_id, std::shared_ptr<const detail::Entity> domain, const dds_qos_t* qos) {
  check_domain_id(domain_id, "create participant");
  const dds_entity_t p = dds_create_participant(domain_id, qos, nullptr);
  if (p < 0)
    throw Error("create participant on domain " + std::to_string(domain_id) +
                    " (is CYCLONEDDS_URI valid? are the security files accepted? Cyclone logs the reason on "
                    "stderr)",
                p);
  domain_id_ = domain_id;
  entity_ = std::make_shared<const detail::Entity>(p, std::move(domain));
}

std::string ros_topic_to_dds(std::string_view ros_name) {
  auto bad = [&](const char* why) {
    return Error("ROS 2 topic name '" + std::string(ros_name) + "': " + why, DDS_RETCODE_BAD_PARAMETER);
  };
  std::string_view n = ros_name;
  if (n.empty()) throw bad("empty");
  if (n.front() == '/') n.remove_prefix(1);
  if (n.empty()) throw bad("no name after '/'");
  if (n.back() == '/') throw bad("ends with '/'");
  bool token_start = true;
  for (char c : n) {
    if (c == '/') {
      if (token_start) throw bad("contains '//'");
      token_start = true;
      continue;
    }
    const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
    const bool digit = c >= '0' && c <= '9';
    if (!alpha && !digit && c != '_') throw bad("only [A-Za-z0-9_/] are allowed");
    if (token_start && digit) throw bad("a name token starts with a digit");
    token_start = false;
  }
  return "rt/" + std::string(n);
}

}  // namespace trellis::dds
