// Port references as written in wires, logs, metrics and plots: "block.port", "block.port[i]",
// "block.port[begin:end]", and by name on structured ports: "block.port[record]", "block.port[record].field",
// "block.port.field".

#include <cctype>
#include <charconv>
#include <string_view>

#include "runtime/graph_spec.h"
#include "runtime/text_util.h"

namespace trellis {
namespace {

bool is_name(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (unsigned char c : s)
    if (!(std::isalnum(c) || c == '_' || c == '-')) return false;
  return true;
}

// A non-negative element index small enough that index + 1 cannot overflow; nothing for anything else.
std::optional<int> parse_index(std::string_view text) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < 0 || value > kMaxElementIndex)
    return std::nullopt;
  return value;
}

// "[i]" or "[begin:end]" into ref; false when `sel` is not an index or a range of indices.
bool parse_elements(const std::string& sel, PortRef& ref) {
  const auto colon = sel.find(':');
  if (colon == std::string::npos) {
    const auto i = parse_index(sel);
    if (!i) return false;
    ref.begin = *i;
    ref.end = *i + 1;
    return true;
  }
  const std::string_view a = std::string_view(sel).substr(0, colon);
  const std::string_view b = std::string_view(sel).substr(colon + 1);
  const auto begin = a.empty() ? std::optional<int>(0) : parse_index(a);
  const auto end = b.empty() ? std::optional<int>(-1) : parse_index(b);
  if (!begin || !end) return false;
  ref.begin = *begin;
  ref.end = *end;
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
  const std::string shown = excerpt(text, 120);  // what a message quotes
  PortRef ref;
  ref.loc = loc;
  const std::string expected = "expected 'block.port', 'block.port[i]', 'block.port[begin:end]', "
                               "'block.port[record]', 'block.port[record].field' or 'block.port.field', found '" +
                               shown + "'";
  // The block is everything before the first '.' (block names hold '/', never '.').
  const auto dot = text.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
    why = "expected 'block.port', found '" + shown + "'";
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
      why = "bad field name '" + excerpt(ref.field) + "' in '" + shown + "'; " + expected;
      return std::nullopt;
    }
  }
  if (bracket != std::string::npos) {
    if (rest.back() != ']') {
      why = "bad element selection in '" + shown + "': write [i] or [begin:end]";
      return std::nullopt;
    }
    const std::string sel = rest.substr(bracket + 1, rest.size() - bracket - 2);
    rest = rest.substr(0, bracket);
    if (is_name(sel)) {
      ref.record = sel;
    } else if (!parse_elements(sel, ref)) {
      why = "bad element selection in '" + shown + "': write [i] or [begin:end] with integers from 0 to " +
            std::to_string(kMaxElementIndex) + ", or [name] for a record";
      return std::nullopt;
    } else if (ref.begin < 0 || (ref.end >= 0 && ref.end <= ref.begin)) {
      why = "empty or negative element selection in '" + shown + "'";
      return std::nullopt;
    } else if (!ref.field.empty()) {
      why = "'" + shown + "' selects a field of elements chosen by index; name the record, '[record]." + ref.field + "'";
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
