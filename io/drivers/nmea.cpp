#include "io/drivers/nmea.h"

#include <charconv>
#include <cmath>

namespace trellis::drivers::nmea {
namespace {

constexpr double kKnot = 1852.0 / 3600.0;  // m/s per knot
constexpr double kKmh = 1.0 / 3.6;         // m/s per km/h

int hex_digit(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool all_digits(std::string_view s) noexcept {
  if (s.empty()) return false;
  for (const char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

// An optional number field: empty is fine (nullopt), malformed is an error.
bool optional_number(std::string_view s, std::optional<double>& out) noexcept {
  out.reset();
  if (s.empty()) return true;
  out = parse_decimal(s);
  return out.has_value();
}

// "ddmm.mmmm" (deg_digits = 2) or "dddmm.mmmm" (3): whole degrees from the digits before the last two integer
// digits, minutes from the rest, so that no multiplication by 100 rounds the value.
std::optional<double> parse_angle(std::string_view value, int max_degrees) noexcept {
  const std::size_t dot = value.find('.');
  const std::string_view ip = value.substr(0, dot);
  const std::string_view fp = dot == std::string_view::npos ? std::string_view{} : value.substr(dot + 1);
  if (ip.size() < 3 || ip.size() > 5 || !all_digits(ip)) return std::nullopt;
  if (dot != std::string_view::npos && !fp.empty() && !all_digits(fp)) return std::nullopt;
  const std::string_view deg_text = ip.substr(0, ip.size() - 2), min_text = ip.substr(ip.size() - 2);
  int degrees = 0, minutes = 0;
  std::from_chars(deg_text.data(), deg_text.data() + deg_text.size(), degrees);
  std::from_chars(min_text.data(), min_text.data() + min_text.size(), minutes);
  double fraction = 0.0, scale = 0.1;
  for (const char c : fp) {
    fraction += (c - '0') * scale;
    scale *= 0.1;
  }
  const double min = minutes + fraction;
  if (minutes >= 60 || degrees > max_degrees) return std::nullopt;
  const double deg = degrees + min / 60.0;
  if (deg > max_degrees) return std::nullopt;
  return deg;
}

char mode_of(std::string_view s) noexcept { return s.size() == 1 ? s[0] : 0; }

}  // namespace

std::uint8_t checksum(std::string_view body) noexcept {
  std::uint8_t x = 0;
  for (const char c : body) x ^= static_cast<std::uint8_t>(c);
  return x;
}

const char* to_string(SentenceError e) noexcept {
  switch (e) {
    case SentenceError::none:
      return "none";
    case SentenceError::no_start:
      return "no_start";
    case SentenceError::no_checksum:
      return "no_checksum";
    case SentenceError::bad_checksum:
      return "bad_checksum";
    case SentenceError::not_printable:
      return "not_printable";
    case SentenceError::too_short:
      return "too_short";
    case SentenceError::too_many_fields:
      return "too_many_fields";
  }
  return "?";
}

const char* to_string(ParseError e) noexcept {
  switch (e) {
    case ParseError::none:
      return "none";
    case ParseError::wrong_type:
      return "wrong_type";
    case ParseError::missing_field:
      return "missing_field";
    case ParseError::bad_field:
      return "bad_field";
    case ParseError::out_of_range:
      return "out_of_range";
  }
  return "?";
}

std::string_view Sentence::type() const noexcept {
  const std::string_view a = field(0);
  if (a.size() == 5 && a[0] != 'P') return a.substr(2);
  return a;
}

SentenceError parse_sentence(std::string_view line, bool require_checksum, Sentence& out) noexcept {
  out.count = 0;
  out.had_checksum = false;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line.empty() || (line[0] != '$' && line[0] != '!')) return SentenceError::no_start;
  for (const char c : line)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e)
      return SentenceError::not_printable;
  std::string_view body = line.substr(1);
  const std::size_t star = body.rfind('*');
  if (star != std::string_view::npos) {
    const std::string_view hh = body.substr(star + 1);
    if (hh.size() != 2) return SentenceError::bad_checksum;
    const int hi = hex_digit(hh[0]), lo = hex_digit(hh[1]);
    if (hi < 0 || lo < 0) return SentenceError::bad_checksum;
    body = body.substr(0, star);
    if (checksum(body) != static_cast<std::uint8_t>(hi * 16 + lo)) return SentenceError::bad_checksum;
    out.had_checksum = true;
  } else if (require_checksum) {
    return SentenceError::no_checksum;
  }
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = body.find(',', begin);
    if (out.count == kMaxFields) return SentenceError::too_many_fields;
    out.fields[static_cast<std::size_t>(out.count++)] =
        body.substr(begin, comma == std::string_view::npos ? body.npos : comma - begin);
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  if (out.fields[0].size() < 3) return SentenceError::too_short;
  return SentenceError::none;
}

std::optional<double> parse_decimal(std::string_view s) noexcept {
  if (s.empty() || s[0] == '+') return std::nullopt;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::fixed);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<int> parse_int(std::string_view s) noexcept {
  if (!all_digits(s) || s.size() > 9) return std::nullopt;
  int v = 0;
  std::from_chars(s.data(), s.data() + s.size(), v);
  return v;
}

std::optional<double> parse_latitude(std::string_view value, std::string_view hemisphere) noexcept {
  if (value.empty() || hemisphere.size() != 1) return std::nullopt;
  if (hemisphere[0] != 'N' && hemisphere[0] != 'S') return std::nullopt;
  if (value.find('.') != 4 && !(value.find('.') == std::string_view::npos && value.size() == 4))
    return std::nullopt;
  const auto deg = parse_angle(value, 90);
  if (!deg) return std::nullopt;
  return hemisphere[0] == 'S' ? -*deg : *deg;
}

std::optional<double> parse_longitude(std::string_view value, std::string_view hemisphere) noexcept {
  if (value.empty() || hemisphere.size() != 1) return std::nullopt;
  if (hemisphere[0] != 'E' && hemisphere[0] != 'W') return std::nullopt;
  if (value.find('.') != 5 && !(value.find('.') == std::string_view::npos && value.size() == 5))
    return std::nullopt;
  const auto deg = parse_angle(value, 180);
  if (!deg) return std::nullopt;
  return hemisphere[0] == 'W' ? -*deg : *deg;
}

std::optional<double> parse_utc_time(std::string_view s) noexcept {
  if (s.size() < 6 || !all_digits(s.substr(0, 6))) return std::nullopt;
  const int hh = (s[0] - '0') * 10 + (s[1] - '0');
  const int mm = (s[2] - '0') * 10 + (s[3] - '0');
  double ss = (s[4] - '0') * 10 + (s[5] - '0');
  if (s.size() > 6) {
    if (s[6] != '.') return std::nullopt;
    const std::string_view fp = s.substr(7);
    if (!fp.empty() && !all_digits(fp)) return std::nullopt;
    double scale = 0.1;
    for (const char c : fp) {
      ss += (c - '0') * scale;
      scale *= 0.1;
    }
  }
  if (hh > 23 || mm > 59 || ss >= 61.0) return std::nullopt;
  return hh * 3600.0 + mm * 60.0 + ss;
}

std::optional<double> Gga::ellipsoidal_height() const noexcept {
  if (!altitude_msl) return std::nullopt;
  return geoid_separation ? *altitude_msl + *geoid_separation : *altitude_msl;
}

ParseError parse_gga(const Sentence& s, Gga& out) noexcept {
  out = Gga{};
  if (s.type() != "GGA") return ParseError::wrong_type;
  if (s.count < 7) return ParseError::missing_field;
  if (!s.field(1).empty()) {
    out.utc_s = parse_utc_time(s.field(1));
    if (!out.utc_s) return ParseError::bad_field;
  }
  const auto q = parse_int(s.field(6));
  if (!q) return s.field(6).empty() ? ParseError::missing_field : ParseError::bad_field;
  if (*q > 8) return ParseError::out_of_range;
  out.quality = *q;
  const bool any_position =
      !s.field(2).empty() || !s.field(3).empty() || !s.field(4).empty() || !s.field(5).empty();
  if (any_position) {
    const auto lat = parse_latitude(s.field(2), s.field(3));
    const auto lon = parse_longitude(s.field(4), s.field(5));
    if (!lat || !lon) return ParseError::bad_field;
    out.has_position = true;
    out.lat_deg = *lat;
    out.lon_deg = *lon;
  } else if (out.quality != 0) {
    return ParseError::missing_field;
  }
  if (!s.field(7).empty()) {
    const auto n = parse_int(s.field(7));
    if (!n) return ParseError::bad_field;
    out.satellites = *n;
  }
  if (!optional_number(s.field(8), out.hdop)) return ParseError::bad_field;
  if (!optional_number(s.field(9), out.altitude_msl)) return ParseError::bad_field;
  if (!optional_number(s.field(11), out.geoid_separation)) return ParseError::bad_field;
  if (!optional_number(s.field(13), out.correction_age_s)) return ParseError::bad_field;
  if (out.hdop && *out.hdop < 0.0) return ParseError::out_of_range;
  if (out.altitude_msl && std::abs(*out.altitude_msl) > 1.0e5) return ParseError::out_of_range;
  if (out.geoid_separation && std::abs(*out.geoid_separation) > 200.0) return ParseError::out_of_range;
  return ParseError::none;
}

ParseError parse_rmc(const Sentence& s, Rmc& out) noexcept {
  out = Rmc{};
  if (s.type() != "RMC") return ParseError::wrong_type;
  if (s.count < 10) return ParseError::missing_field;
  if (!s.field(1).empty()) {
    out.utc_s = parse_utc_time(s.field(1));
    if (!out.utc_s) return ParseError::bad_field;
  }
  if (s.field(2) == "A") {
    out.active = true;
  } else if (s.field(2) != "V") {
    return s.field(2).empty() ? ParseError::missing_field : ParseError::bad_field;
  }
  if (!s.field(3).empty() || !s.field(5).empty()) {
    const auto lat = parse_latitude(s.field(3), s.field(4));
    const auto lon = parse_longitude(s.field(5), s.field(6));
    if (!lat || !lon) return ParseError::bad_field;
    out.has_position = true;
    out.lat_deg = *lat;
    out.lon_deg = *lon;
  }
  std::optional<double> knots;
  if (!optional_number(s.field(7), knots)) return ParseError::bad_field;
  if (knots) {
    if (*knots < 0.0) return ParseError::out_of_range;
    out.speed_mps = *knots * kKnot;
  }
  if (!optional_number(s.field(8), out.course_deg)) return ParseError::bad_field;
  if (out.course_deg && (*out.course_deg < 0.0 || *out.course_deg > 360.0)) return ParseError::out_of_range;
  out.mode = mode_of(s.field(12));
  return ParseError::none;
}

ParseError parse_vtg(const Sentence& s, Vtg& out) noexcept {
  out = Vtg{};
  if (s.type() != "VTG") return ParseError::wrong_type;
  if (s.count < 9) return ParseError::missing_field;
  if (!optional_number(s.field(1), out.course_deg)) return ParseError::bad_field;
  if (out.course_deg && (*out.course_deg < 0.0 || *out.course_deg > 360.0)) return ParseError::out_of_range;
  std::optional<double> knots, kmh;
  if (!optional_number(s.field(5), knots) || !optional_number(s.field(7), kmh)) return ParseError::bad_field;
  if ((knots && *knots < 0.0) || (kmh && *kmh < 0.0)) return ParseError::out_of_range;
  if (kmh) {
    out.speed_mps = *kmh * kKmh;
  } else if (knots) {
    out.speed_mps = *knots * kKnot;
  }
  out.mode = mode_of(s.field(9));
  return ParseError::none;
}

ParseError parse_hdt(const Sentence& s, Hdt& out) noexcept {
  out = Hdt{};
  if (s.type() != "HDT") return ParseError::wrong_type;
  if (s.count < 2 || s.field(1).empty()) return ParseError::missing_field;
  const auto h = parse_decimal(s.field(1));
  if (!h) return ParseError::bad_field;
  if (*h < 0.0 || *h > 360.0) return ParseError::out_of_range;
  if (s.count >= 3 && !s.field(2).empty() && s.field(2) != "T") return ParseError::bad_field;
  out.heading_deg = *h == 360.0 ? 0.0 : *h;
  return ParseError::none;
}

bool LineAssembler::push(std::uint8_t b) noexcept {
  const bool start = b == '$' || b == '!';
  switch (state_) {
    case State::idle:
      if (start) {
        state_ = State::in_line;
        length_ = 0;
        buffer_[length_++] = static_cast<char>(b);
      } else if (b != '\r' && b != '\n') {
        ++counts_.garbage_bytes;
      }
      return false;
    case State::in_line:
      if (b == '\n') {
        if (length_ > 0 && buffer_[length_ - 1] == '\r') --length_;
        state_ = State::idle;
        ++counts_.lines;
        return true;
      }
      if (start) {
        ++counts_.truncated;
        length_ = 0;
        buffer_[length_++] = static_cast<char>(b);
        return false;
      }
      if (length_ == kCapacity) {
        ++counts_.overlong;
        state_ = State::skipping;
        length_ = 0;
        return false;
      }
      buffer_[length_++] = static_cast<char>(b);
      return false;
    case State::skipping:
      if (b == '\n') {
        state_ = State::idle;
      } else if (start) {
        state_ = State::in_line;
        length_ = 0;
        buffer_[length_++] = static_cast<char>(b);
      }
      return false;
  }
  return false;
}

}  // namespace trellis::drivers::nmea
