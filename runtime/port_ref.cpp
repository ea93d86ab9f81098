// Port references as written in wires, logs, metrics and plots: "block.port", "block.port[i]",
// "block.port[begin:end]".

#include <cctype>

#include "runtime/graph_spec.h"

namespace trellis {

std::string PortRef::str() const {
  std::string s = block + "." + port;
  if (sliced) {
    if (end == begin + 1) s += "[" + std::to_string(begin) + "]";
    else s += "[" + std::to_string(begin) + ":" + (end < 0 ? std::string() : std::to_string(end)) + "]";
  }
  return s;
}

std::optional<PortRef> parse_port_ref(const std::string& text, const SourceLoc& loc, std::string& why) {
  PortRef ref;
  ref.loc = loc;
  std::string body = text;
  const auto bracket = body.find('[');
  if (bracket != std::string::npos) {
    if (body.back() != ']') {
      why = "bad element selection in '" + text + "': write [i] or [begin:end]";
      return std::nullopt;
    }
    const std::string sel = body.substr(bracket + 1, body.size() - bracket - 2);
    body = body.substr(0, bracket);
    const auto colon = sel.find(':');
    try {
      std::size_t used = 0;
      if (colon == std::string::npos) {
        ref.begin = std::stoi(sel, &used);
        if (used != sel.size()) throw std::invalid_argument(sel);
        ref.end = ref.begin + 1;
      } else {
        const std::string a = sel.substr(0, colon);
        const std::string b = sel.substr(colon + 1);
        ref.begin = a.empty() ? 0 : std::stoi(a, &used);
        if (!a.empty() && used != a.size()) throw std::invalid_argument(a);
        ref.end = b.empty() ? -1 : std::stoi(b, &used);
        if (!b.empty() && used != b.size()) throw std::invalid_argument(b);
      }
    } catch (const std::exception&) {
      why = "bad element selection in '" + text + "': write [i] or [begin:end] with non-negative integers";
      return std::nullopt;
    }
    if (ref.begin < 0 || (ref.end >= 0 && ref.end <= ref.begin)) {
      why = "empty or negative element selection in '" + text + "'";
      return std::nullopt;
    }
    ref.sliced = true;
  }
  const auto dot = body.rfind('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == body.size()) {
    why = "expected 'block.port', found '" + text + "'";
    return std::nullopt;
  }
  ref.block = body.substr(0, dot);
  ref.port = body.substr(dot + 1);
  return ref;
}

}  // namespace trellis
