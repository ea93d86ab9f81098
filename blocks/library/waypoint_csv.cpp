#include "blocks/library/waypoint_csv.h"

#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>
#include <string_view>

#include "runtime/input_file.h"

namespace trellis::laws {

namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) {
    return {};
  }
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

// A finite double occupying the whole field, or nullopt.
std::optional<double> parse_number(std::string_view field) {
  if (!field.empty() && field.front() == '+') {
    field.remove_prefix(1);  // from_chars rejects a leading '+'
  }
  double v = 0.0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, v);
  if (field.empty() || ec != std::errc() || ptr != end) {
    return std::nullopt;
  }
  return v;
}

// True when some comma-separated field of `line` is a number (a header has none).
bool has_number_field(std::string_view line) {
  while (true) {
    const auto comma = line.find(',');
    if (parse_number(trim(line.substr(0, comma)))) {
      return true;
    }
    if (comma == std::string_view::npos) {
      return false;
    }
    line.remove_prefix(comma + 1);
  }
}

[[noreturn]] void fail(const std::string& source, std::size_t line, const std::string& what) {
  throw WaypointFileError(source + ":" + std::to_string(line) + ": " + what);
}

}  // namespace

std::vector<Waypoint> parse_waypoints_csv(std::istream& in, const std::string& source) {
  std::vector<Waypoint> out;
  std::vector<std::size_t> lines;
  std::string raw;
  std::size_t line_no = 0;
  bool seen_content = false;
  while (std::getline(in, raw)) {
    ++line_no;
    std::string_view line(raw);
    if (const auto hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    line = trim(line);
    if (line.empty()) {
      continue;
    }
    const bool first_content = !seen_content;
    seen_content = true;
    const auto comma = line.find(',');
    std::size_t fields = 1;
    for (char ch : line) {
      fields += ch == ',' ? 1 : 0;
    }
    const std::optional<double> x =
        comma == std::string_view::npos ? std::nullopt : parse_number(trim(line.substr(0, comma)));
    const std::optional<double> y =
        comma == std::string_view::npos ? std::nullopt : parse_number(trim(line.substr(comma + 1)));
    if (fields == 2 && x && y) {
      if (!std::isfinite(*x) || !std::isfinite(*y)) {
        fail(source, line_no, "waypoint '" + std::string(line) + "' is not finite; expected finite x,y in metres");
      }
      if (!out.empty() && out.back().x == *x && out.back().y == *y) {
        fail(source, line_no,
             "waypoint '" + std::string(line) + "' repeats the previous one (line " +
                 std::to_string(lines.back()) + "); consecutive waypoints must differ");
      }
      out.push_back(Waypoint{*x, *y});
      lines.push_back(line_no);
      continue;
    }
    if (first_content && !has_number_field(line)) {
      continue;  // header line, e.g. "x,y"
    }
    if (fields != 2) {
      fail(source, line_no,
           "found " + std::to_string(fields) + " field(s) in '" + std::string(line) +
               "'; expected 2 comma-separated numbers x,y");
    }
    fail(source, line_no, "'" + std::string(line) + "' is not a pair of numbers; expected x,y in metres");
  }
  if (in.bad()) {
    throw WaypointFileError(source + ": read error");
  }
  if (out.size() < 2) {
    throw WaypointFileError(source + ":" + std::to_string(line_no) + ": found " + std::to_string(out.size()) +
                            " waypoint(s); expected at least 2");
  }
  return out;
}

std::vector<Waypoint> read_waypoints_csv(const std::string& path) {
  std::string why;
  const std::optional<std::string> text = read_input_file(path, why);
  if (!text) throw WaypointFileError("cannot read the waypoint file: " + why);
  std::istringstream in(*text);
  return parse_waypoints_csv(in, path);
}

}  // namespace trellis::laws
