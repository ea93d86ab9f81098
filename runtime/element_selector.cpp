// Element selectors of overrides: "[i]", "[i][j]" and "[i].field" after a parameter's path
// ("--set obstacles.path_motion[0].speed=0.5"). Parsed here, where only the text is known; applied by the
// compiler against the parameter's declaration (runtime/param_element.cpp).

#include <cctype>
#include <charconv>
#include <string_view>

#include "runtime/graph_spec.h"
#include "runtime/text_util.h"

namespace trellis {
namespace {

bool is_field_name(std::string_view s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (unsigned char c : s)
    if (!(std::isalnum(c) || c == '_')) return false;
  return true;
}

// "[12]" at the start of `text`: the index, and `text` advanced past it; nothing for anything else (a sign, a
// letter, an index above kMaxElementIndex, a missing ']').
std::optional<int> take_index(std::string_view& text) {
  if (text.empty() || text[0] != '[') return std::nullopt;
  const auto close = text.find(']');
  if (close == std::string_view::npos) return std::nullopt;
  const std::string_view digits = text.substr(1, close - 1);
  int value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (digits.empty() || error != std::errc() || end != digits.data() + digits.size() || value < 0 ||
      value > kMaxElementIndex)
    return std::nullopt;
  text.remove_prefix(close + 1);
  return value;
}

}  // namespace

std::string ElementSelector::str() const {
  std::string s = "[" + std::to_string(index) + "]";
  if (column >= 0) s += "[" + std::to_string(column) + "]";
  if (!field.empty()) s += "." + field;
  return s;
}

std::pair<std::string, std::string> split_element_selector(const std::string& key) {
  const auto bracket = key.find('[');
  if (bracket == std::string::npos) return {key, ""};
  return {key.substr(0, bracket), key.substr(bracket)};
}

std::optional<ElementSelector> parse_element_selector(const std::string& text, std::string& why) {
  std::string_view rest(text);
  ElementSelector s;
  std::optional<int> index = take_index(rest);
  if (index) {
    s.index = *index;
    if (!rest.empty() && rest[0] == '[') {
      const std::optional<int> column = take_index(rest);
      if (column) s.column = *column;
      else index.reset();
    } else if (!rest.empty() && rest[0] == '.' && is_field_name(rest.substr(1))) {
      s.field = std::string(rest.substr(1));
      rest = {};
    }
  }
  if (!index || !rest.empty()) {
    why = "'" + excerpt(text) + "' is not an element: write [i] (element or row i), [i][j] (column j of row i) or "
          "[i].field (a field of row i), with i and j whole numbers from 0 to " + std::to_string(kMaxElementIndex);
    return std::nullopt;
  }
  return s;
}

}  // namespace trellis
