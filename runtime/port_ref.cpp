// Port references as written in wires, logs, metrics and plots: "block.port", "block.port[i]",
// "block.port[begin:end]", and by name on structured ports: "block.port[record]", "block.port[record].field",
// "block.port.field".

#include <cctype>

#include "runtime/graph_spec.h"

namespace trellis {
namespace {

bool is_name(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (unsigned char c : s)
    if (!(std::isalnum(c) || c == '_' || c == '-')) return false;
  return true;
}

// "[i]" or "[begin:end]" into ref; false when `sel` is not a number or a range of numbers.
bool parse_elements(const std::string& sel, PortRef& ref) {
  const auto colon = sel.find(':');
  try {
    std::size_t used = 0;
    if (colon == std::string::npos) {
      ref.begin = std::stoi(sel, &used);
      if (used != sel.size()) return false;
      ref.end = ref.begin + 1;
    } else {
      const std::string a = sel.substr(0, colon);
      const std::string b = sel.substr(colon + 1);
      ref.begin = a.empty() ? 0 : std::stoi(a, &used);
      if (!a.empty() && used != a.size()) return false;
      ref.end = b.empty() ? -1 : std::stoi(b, &used);
      if (!b.empty() && used != b.size()) return false;
    }
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

}  // namespace

std::string PortRef::str() const {
  std::string s = block + "." + port;
  if (sliced) {
    if (end == begin + 1) s += "[" + std::to_string(begin) + "]";
    else s += "[" + std::to_string(begin) + ":" + (end < 0 ? std::string() : std::to_string(end)) + "]";
  }
  if (!record.empty()) s += "[" + record + "]";
  if (!field.empty()) s += "." + field;
  return s;
}

std::optional<PortRef> parse_port_ref(const std::string& text, const SourceLoc& loc, std::string& why) {
  PortRef ref;
  ref.loc = loc;
  const std::string expected = "expected 'block.port', 'block.port[i]', 'block.port[begin:end]', "
                               "'block.port[record]', 'block.port[record].field' or 'block.port.field', found '" +
                               text + "'";
  // The block is everything before the first '.' (block names hold '/', never '.').
  const auto dot = text.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
    why = "expected 'block.port', found '" + text + "'";
    return std::nullopt;
  }
  ref.block = text.substr(0, dot);
  std::string rest = text.substr(dot + 1);
  const auto bracket = rest.find('[');
  const auto field_dot = rest.find('.', bracket == std::string::npos ? 0 : rest.find(']', bracket));
  if (field_dot != std::string::npos) {
    ref.field = rest.substr(field_dot + 1);
    rest = rest.substr(0, field_dot);
    if (!is_name(ref.field)) {
      why = "bad field name '" + ref.field + "' in '" + text + "'; " + expected;
      return std::nullopt;
    }
  }
  if (bracket != std::string::npos) {
    if (rest.back() != ']') {
      why = "bad element selection in '" + text + "': write [i] or [begin:end]";
      return std::nullopt;
    }
    const std::string sel = rest.substr(bracket + 1, rest.size() - bracket - 2);
    rest = rest.substr(0, bracket);
    if (is_name(sel)) {
      ref.record = sel;
    } else if (!parse_elements(sel, ref)) {
      why = "bad element selection in '" + text + "': write [i] or [begin:end] with non-negative integers, or "
            "[name] for a record";
      return std::nullopt;
    } else if (ref.begin < 0 || (ref.end >= 0 && ref.end <= ref.begin)) {
      why = "empty or negative element selection in '" + text + "'";
      return std::nullopt;
    } else if (!ref.field.empty()) {
      why = "'" + text + "' selects a field of elements chosen by index; name the record, '[record]." + ref.field + "'";
      return std::nullopt;
    } else {
      ref.sliced = true;
    }
  }
  if (!is_name(rest) && rest.find_first_of(".[]") != std::string::npos) {
    why = expected;
    return std::nullopt;
  }
  if (rest.empty()) {
    why = expected;
    return std::nullopt;
  }
  ref.port = rest;
  return ref;
}

}  // namespace trellis
