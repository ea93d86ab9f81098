#include "io/dds/blocks/support.h"

#include <time.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>

#include "io/dds/ros2/sim_clock.h"

namespace trellis::dds::blocks {
namespace {

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? v : nullptr;
}

std::uint32_t domain_from_env(const char* name) {
  const char* v = env(name);
  if (v == nullptr) return UINT32_MAX;
  char* end = nullptr;
  const long id = std::strtol(v, &end, 10);
  if (end == v || *end != '\0' || id < 0 || id > static_cast<long>(kMaxDomainId))
    throw ParamError("domain_id", std::string("$") + name + " = '" + v + "' is not a domain id in [0, " +
                                      std::to_string(kMaxDomainId) + "]");
  return static_cast<std::uint32_t>(id);
}

struct PoolEntry {
  DomainSettings settings;
  std::weak_ptr<const Participant> participant;
};

std::mutex& pool_mutex() {
  static std::mutex m;
  return m;
}
std::map<std::uint32_t, PoolEntry>& pool() {
  static std::map<std::uint32_t, PoolEntry> p;
  return p;
}

// Owns a Domain (loopback) and the Participant on it.
struct OwnedParticipant {
  std::unique_ptr<Domain> domain;
  Participant participant;
};

std::map<std::string, dds_entity_t, std::less<>>& reader_index() {
  static std::map<std::string, dds_entity_t, std::less<>> r;
  return r;
}

}  // namespace

std::string DomainSettings::describe() const {
  std::string s = "domain " + std::to_string(domain_id) + ", ";
  if (transport == Transport::loopback) {
    s += "loopback";
    if (!discovery_tag.empty()) s += ", discovery tag '" + discovery_tag + "'";
  } else {
    s += "$CYCLONEDDS_URI";
  }
  if (security) s += ", secured as '" + security->identity_certificate + "'";
  return s;
}

DomainSettings resolve_domain(const Params& p) {
  DomainSettings s;
  const std::int64_t id = p.integer("domain_id");
  if (id >= 0) {
    s.domain_id = static_cast<std::uint32_t>(id);
  } else {
    std::uint32_t from_env = domain_from_env("TRELLIS_DDS_DOMAIN");
    if (from_env == UINT32_MAX) from_env = domain_from_env("ROS_DOMAIN_ID");
    s.domain_id = from_env == UINT32_MAX ? 0 : from_env;
  }
  const std::string& t = p.text("transport");
  if (t == "loopback") {
    s.transport = Transport::loopback;
  } else if (t == "environment") {
    s.transport = Transport::environment;
  } else {  // auto
    s.transport = env("CYCLONEDDS_URI") != nullptr ? Transport::environment : Transport::loopback;
  }
  if (s.transport == Transport::loopback) {
    s.discovery_tag = p.text("discovery_tag");
    if (s.discovery_tag.empty()) {
      if (const char* tag = env("TRELLIS_DDS_TAG")) s.discovery_tag = tag;
    }
    for (char c : s.discovery_tag)
      if (static_cast<unsigned char>(c) < 0x20) throw ParamError("discovery_tag", "contains a control character");
  }
  s.security = security_from_environment();
  return s;
}

std::string security_env_name(std::string_view field) {
  std::string name = "TRELLIS_DDS_SECURITY_";
  for (char c : field) name += static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
  return name;
}

std::optional<SecurityFiles> security_from_environment() {
  SecurityFiles files;
  std::string missing;
  bool any = false;
  for (const char* field : kSecurityFields) {
    const std::string var = security_env_name(field);
    if (const char* v = env(var.c_str())) {
      security_field(files, field) = v;
      any = true;
    } else {
      missing += (missing.empty() ? "$" : ", $") + var;
    }
  }
  if (!any) return std::nullopt;
  if (!missing.empty())
    throw ParamError("", "DDS Security is configured only in part: " + missing +
                             " not set (set all six $TRELLIS_DDS_SECURITY_* or none)");
  return files;
}

std::shared_ptr<const Participant> shared_participant(const DomainSettings& settings) {
  std::lock_guard<std::mutex> lock(pool_mutex());
  auto& entries = pool();
  auto it = entries.find(settings.domain_id);
  if (it != entries.end()) {
    if (auto alive = it->second.participant.lock()) {
      if (!(it->second.settings == settings))
        throw std::runtime_error("DDS blocks of this process ask for two configurations on domain " +
                                 std::to_string(settings.domain_id) + ": " + it->second.settings.describe() +
                                 " and " + settings.describe() + "; give them the same transport and tag");
      return alive;
    }
    entries.erase(it);
  }
  // Bad security files are reported by field and file here, before any DDS entity of this process exists.
  if (settings.security) check_security_files(*settings.security);
  std::shared_ptr<OwnedParticipant> owned;
  if (settings.transport == Transport::loopback) {
    auto domain = std::make_unique<Domain>(
        settings.domain_id,
        loopback_config({.discovery_tag = settings.discovery_tag, .security = settings.security}));
    Participant participant(*domain);
    owned = std::make_shared<OwnedParticipant>(OwnedParticipant{std::move(domain), std::move(participant)});
  } else if (settings.security) {
    // $CYCLONEDDS_URI configures the network; the identity comes with the participant's QoS (dds.sec.*), which
    // takes precedence over a <Security> element in the environment's configuration.
    owned = std::make_shared<OwnedParticipant>(
        OwnedParticipant{nullptr, Participant(settings.domain_id, *settings.security)});
  } else {
    owned = std::make_shared<OwnedParticipant>(OwnedParticipant{nullptr, Participant(settings.domain_id)});
  }
  std::shared_ptr<const Participant> alias(owned, &owned->participant);
  entries[settings.domain_id] = PoolEntry{settings, alias};
  return alias;
}

std::vector<ParamSpec> endpoint_params(const std::string& default_topic, const std::string& default_qos,
                                       const std::string& topic_doc) {
  return {
      param::text("topic", default_topic, "ROS 2 topic name (DDS topic rt/<name>): " + topic_doc),
      param::choice("qos", default_qos, {"default", "sensor_data", "reliable", "best_effort"},
                    "QoS profile: default/reliable = ROS 2 default (reliable, keep last 10), sensor_data/best_effort "
                    "= ROS 2 sensor data (best effort, keep last 5)"),
      param::integer("depth", 0, "history depth (0: the profile's)").in(Interval::closed(0, 1000)),
      param::integer("domain_id", -1,
                     "DDS domain id; -1: $TRELLIS_DDS_DOMAIN, else $ROS_DOMAIN_ID, else 0")
          .in(Interval::closed(-1, kMaxDomainId)),
      param::choice("transport", "auto", {"auto", "loopback", "environment"},
                    "auto: $CYCLONEDDS_URI if set, else loopback only; loopback: 127.0.0.1 only; environment: "
                    "$CYCLONEDDS_URI (Cyclone's defaults if unset)"),
      param::text("discovery_tag", "", "loopback discovery tag; empty: $TRELLIS_DDS_TAG, else none"),
  };
}

QosProfile qos_of(const Params& p, const char* qos_param, const char* depth_param) {
  QosProfile q;
  try {
    q = QosProfile::from_name(p.text(qos_param));
  } catch (const std::invalid_argument& e) {
    throw ParamError(qos_param, e.what());
  }
  const std::int64_t depth = p.integer(depth_param);
  if (depth > 0) q.with_depth(static_cast<std::int32_t>(depth));
  return q;
}

std::string topic_of(const Params& p, const char* param) {
  const std::string& t = p.text(param);
  try {
    (void)ros_topic_to_dds(t);
  } catch (const Error& e) {
    throw ParamError(param, e.what());
  }
  return t;
}

double seconds_of(MonotonicClock::time_point t) noexcept {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}
double monotonic_s() noexcept { return seconds_of(MonotonicClock::now()); }

std::int64_t ros_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  // The bag's or simulator's time instead while a dds.clock_reader runs (io/dds/ros2/sim_clock.h).
  return ros2::ros_time_ns(static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec);
}

std::string metric_prefix(std::string_view ros_topic) {
  std::string_view t = ros_topic;
  if (!t.empty() && t.front() == '/') t.remove_prefix(1);
  return "dds." + std::string(t) + ".";
}

void stamp_header(msg::Header& header, const std::string& frame_id) noexcept {
  header.stamp = to_ros_time(ros_now_ns());
  set_frame_id(header, frame_id.c_str());
}

double stamp_seconds(const msg::Header& header) noexcept {
  return static_cast<double>(header.stamp.sec) + 1e-9 * static_cast<double>(header.stamp.nanosec);
}

dds_entity_t find_block_reader(std::string_view dds_topic) {
  std::lock_guard<std::mutex> lock(pool_mutex());
  auto it = reader_index().find(dds_topic);
  return it == reader_index().end() ? 0 : it->second;
}
void register_block_reader(const std::string& dds_topic, dds_entity_t reader) {
  std::lock_guard<std::mutex> lock(pool_mutex());
  reader_index()[dds_topic] = reader;
}
void unregister_block_reader(dds_entity_t reader) {
  std::lock_guard<std::mutex> lock(pool_mutex());
  std::erase_if(reader_index(), [&](const auto& kv) { return kv.second == reader; });
}

ParamSpec deadline_param(double fallback, const std::string& doc) {
  return param::real("deadline", fallback, "s", doc).in(Interval::above(0));
}
ParamSpec max_delay_param() {
  return param::real("max_delay", 0.0, "s",
                     "reject samples whose header stamp is older than this on arrival (needs synchronised clocks "
                     "across machines); 0: off")
      .in(Interval::at_least(0));
}

}  // namespace trellis::dds::blocks
