#include "runtime/mcap_signal_log.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>

namespace trellis {
namespace {

constexpr std::size_t kMaxNumberChars = 32;  // std::to_chars of any double
constexpr std::size_t kChunkBytes = 1 << 20;

// "robot.pose[2]" -> "robot.pose"
std::string port_of(const std::string& column) { return column.substr(0, column.rfind('[')); }

// "controller/blend.u" -> "/controller/blend/u": a ROS-style name, without the '.' that message paths in Foxglove
// and PlotJuggler read as a field separator (port names never contain '/', so the last part is the port).
std::string topic_of(const std::string& port) {
  std::string topic = "/" + port;
  if (const std::size_t dot = topic.rfind('.'); dot != std::string::npos) topic[dot] = '/';
  return topic;
}

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// The bytes of the largest message of a channel of `width` values: {"t":T,"value":[V,V,...]}.
std::size_t message_bound(std::size_t width) { return 16 + kMaxNumberChars + width * (kMaxNumberChars + 1) + 4; }

std::string schema_of(const std::string& port, std::size_t width) {
  const std::string n = std::to_string(width);
  return "{\"$schema\":\"https://json-schema.org/draft/2020-12/schema\",\"title\":" + json_string(port) +
         ",\"type\":\"object\",\"properties\":{"
         "\"t\":{\"type\":\"number\",\"description\":\"simulation time [s]\"},"
         "\"value\":{\"type\":\"array\",\"items\":{\"type\":[\"number\",\"null\"]},\"minItems\":" + n +
         ",\"maxItems\":" + n +
         ",\"description\":\"the logged elements, as the channel's metadata 'columns' names them; null where "
         "not finite\"}},\"required\":[\"t\",\"value\"]}";
}

struct PortColumns {
  std::string port;
  std::vector<const LoggedColumn*> columns;
};

// Logged columns grouped by port, ports in the order of their first column.
std::vector<PortColumns> ports_of(const CompiledGraph& graph) {
  std::vector<PortColumns> ports;
  std::map<std::string, std::size_t> index;
  for (const LoggedColumn& c : graph.log_columns) {
    const std::string port = port_of(c.name);
    auto [it, added] = index.emplace(port, ports.size());
    if (added) ports.push_back({port, {}});
    ports[it->second].columns.push_back(&c);
  }
  return ports;
}

McapLimits limits_of(const CompiledGraph& graph, const std::vector<PortColumns>& ports) {
  McapLimits limits;
  limits.chunk_bytes = kChunkBytes;
  std::size_t widest = 0, all = 0;
  for (const PortColumns& p : ports) {
    widest = std::max(widest, p.columns.size());
    all += message_bound(p.columns.size()) + 31;
  }
  limits.max_message_bytes = message_bound(widest);
  // A deployment (runs_forever) has no last tick to size by; its chunk index grows as it needs.
  if (!graph.runs_forever) {
    const double rows = static_cast<double>(graph.final_tick / graph.log_every_ticks + 1);
    limits.expected_chunks = static_cast<std::size_t>(rows * static_cast<double>(all) / kChunkBytes) + 2;
  }
  return limits;
}

char* put_number(char* at, double v) {
  if (!std::isfinite(v)) {
    std::memcpy(at, "null", 4);
    return at + 4;
  }
  return std::to_chars(at, at + kMaxNumberChars, v).ptr;
}

}  // namespace

McapSignalLog::McapSignalLog(const CompiledGraph& graph, const std::string& path)
    : graph_(graph), writer_(path, "trellis", limits_of(graph, ports_of(graph))) {
  std::size_t widest = 0;
  for (const PortColumns& p : ports_of(graph)) {
    std::string columns;
    Channel channel;
    for (const LoggedColumn* c : p.columns) {
      columns += (columns.empty() ? "" : ",") + c->name;
      channel.offsets.push_back(c->offset);
    }
    const std::uint16_t schema = writer_.add_schema(p.port, "jsonschema", schema_of(p.port, p.columns.size()));
    channel.id = writer_.add_channel(schema, topic_of(p.port), "json", {{"port", p.port}, {"columns", columns}});
    widest = std::max(widest, p.columns.size());
    channels_.push_back(std::move(channel));
  }
  message_.resize(message_bound(widest));
}

void McapSignalLog::on_step(std::int64_t k, double t) {
  if (k % graph_.log_every_ticks != 0) return;
  const auto log_time = static_cast<std::uint64_t>(std::llround(t * 1e9));
  const double* signals = graph_.signals.data();
  for (const Channel& channel : channels_) {
    char* p = message_.data();
    std::memcpy(p, "{\"t\":", 5);
    p = put_number(p + 5, t);
    std::memcpy(p, ",\"value\":[", 10);
    p += 10;
    for (std::size_t i = 0; i < channel.offsets.size(); ++i) {
      if (i > 0) *p++ = ',';
      p = put_number(p, signals[channel.offsets[i]]);
    }
    std::memcpy(p, "]}", 2);
    p += 2;
    writer_.write_message(channel.id, log_time, {message_.data(), static_cast<std::size_t>(p - message_.data())});
  }
}

void McapSignalLog::close() { writer_.close(); }

}  // namespace trellis
