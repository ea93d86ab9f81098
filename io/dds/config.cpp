#include "io/dds/config.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace trellis::dds {

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

namespace {

void check_participant_index(int max_index) {
  // Cyclone's default port mapping leaves room for roughly 120 participant indices per domain.
  if (max_index < 0 || max_index > 119)
    throw std::invalid_argument("max_auto_participant_index must be in [0, 119], got " +
                                std::to_string(max_index));
}

void check_text(std::string_view what, std::string_view value) {
  for (char c : value)
    if (static_cast<unsigned char>(c) < 0x20)
      throw std::invalid_argument(std::string(what) + " contains a control character");
}

bool looks_like_ipv4(std::string_view s) {
  if (s.empty()) return false;
  int dots = 0;
  for (char c : s) {
    if (c == '.')
      ++dots;
    else if (c < '0' || c > '9')
      return false;
  }
  return dots == 3;
}

std::string render(std::string_view interface_attrs, bool multicast, const std::vector<std::string>& peers,
                   std::string_view tag, int max_index, bool host_only,
                   const std::optional<SecurityFiles>& security) {
  std::string x;
  x += "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\"><General>";
  x += "<Interfaces><NetworkInterface ";
  x += interface_attrs;
  x += multicast ? " multicast=\"true\"" : " multicast=\"false\"";
  x += "/></Interfaces>";
  x += multicast ? "<AllowMulticast>true</AllowMulticast>" : "<AllowMulticast>false</AllowMulticast>";
  // Multicast TTL 0: even a misrouted multicast packet cannot leave this host.
  if (multicast && host_only) x += "<MulticastTimeToLive>0</MulticastTimeToLive>";
  x += "</General><Discovery>";
  if (!tag.empty()) {
    x += "<Tag>";
    x += xml_escape(tag);
    x += "</Tag>";
  }
  if (!peers.empty() || !multicast) {
    // Unicast discovery needs fixed, probe-able ports: a participant index per process.
    x += "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>";
    x += std::to_string(max_index);
    x += "</MaxAutoParticipantIndex>";
  }
  if (!peers.empty()) {
    x += "<Peers>";
    for (const auto& p : peers) {
      x += "<Peer Address=\"";
      x += xml_escape(p);
      x += "\"/>";
    }
    x += "</Peers>";
  }
  x += "</Discovery>";
  if (security) x += security_config_xml(*security);
  x += "</Domain></CycloneDDS>";
  return x;
}

}  // namespace

std::string loopback_config(const LoopbackConfig& config) {
  check_participant_index(config.max_auto_participant_index);
  check_text("discovery_tag", config.discovery_tag);
  std::vector<std::string> peers;
  if (!config.multicast) peers.push_back("127.0.0.1");
  for (const auto& p : config.extra_peers) {
    if (!looks_like_ipv4(p) || p.rfind("127.", 0) != 0)
      throw std::invalid_argument("loopback_config: peer '" + p + "' is not a loopback address (127.0.0.0/8)");
    if (config.multicast) throw std::invalid_argument("loopback_config: extra_peers need multicast = false");
    if (p != "127.0.0.1") peers.push_back(p);
  }
  return render("name=\"lo\"", config.multicast, peers, config.discovery_tag, config.max_auto_participant_index,
                true, config.security);
}

std::string network_config(const NetworkConfig& config) {
  if (config.interface.empty()) throw std::invalid_argument("network_config: interface must not be empty");
  check_participant_index(config.max_auto_participant_index);
  check_text("interface", config.interface);
  check_text("discovery_tag", config.discovery_tag);
  for (const auto& p : config.peers) {
    if (p.empty()) throw std::invalid_argument("network_config: empty peer address");
    check_text("peer", p);
  }
  if (!config.multicast && config.peers.empty())
    throw std::invalid_argument(
        "network_config: without multicast, list the unicast peers (the machines to reach)");
  const std::string attrs =
      (looks_like_ipv4(config.interface) ? "address=\"" : "name=\"") + xml_escape(config.interface) + "\"";
  return render(attrs, config.multicast, config.peers, config.discovery_tag, config.max_auto_participant_index,
                false, config.security);
}

std::string unique_discovery_tag(std::string_view prefix) {
  static std::atomic<unsigned> counter{0};
  std::random_device rd;
  const unsigned r = rd();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%08x", r);
  std::string tag(prefix);
  tag += "-" + std::to_string(static_cast<long>(::getpid())) + "-" + std::to_string(counter++) + "-" + buf;
  return tag;
}

}  // namespace trellis::dds
