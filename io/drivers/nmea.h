// NMEA 0183 as GNSS receivers (and some compasses and IMUs) send it: a byte stream cut into sentences, the
// checksum, and the fields of GGA, RMC, VTG and HDT. Pure functions and one fixed-capacity line assembler: no
// allocation, no exceptions, no I/O. The driver blocks (nmea_gnss_block.cpp, imu_heading_block.cpp) read the
// bytes and keep the state.
//
// A sentence is "$" (or "!"), a talker id (GP, GN, GL, GA, GB, BD, HE, HC, ...), a type, comma-separated
// fields, "*" and two hex digits of the XOR of every byte between "$" and "*", then CR LF. The talker is not
// checked: GNGGA and GPGGA are both GGA.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace trellis::drivers::nmea {

// ---- checksum and sentence structure ----------------------------------------------------------------------

// XOR of the bytes of `body` (the text between '$' and '*').
std::uint8_t checksum(std::string_view body) noexcept;

enum class SentenceError : std::uint8_t {
  none,
  no_start,       // does not begin with '$' or '!'
  no_checksum,    // no "*hh" (accepted only when checksums are not required)
  bad_checksum,   // "*hh" present and wrong, or not two hex digits
  not_printable,  // a byte outside 0x20..0x7e (binary noise in the line)
  too_short,      // no talker and type
  too_many_fields,
};
const char* to_string(SentenceError e) noexcept;

inline constexpr int kMaxFields = 40;

// A sentence split into its fields (views into the line it came from). fields[0] is the address ("GPGGA").
struct Sentence {
  std::array<std::string_view, kMaxFields> fields{};
  int count = 0;
  bool had_checksum = false;
  std::string_view field(int i) const noexcept {
    if (i < 0 || i >= count || i >= kMaxFields) return {};
    return fields[static_cast<std::size_t>(i)];
  }
  // The three-letter sentence type ("GGA") of a standard sentence, or the whole address of a proprietary one
  // ("PUBX").
  std::string_view type() const noexcept;
};

// Checks and splits one line (without CR LF; a trailing CR is ignored). With require_checksum, a sentence
// without "*hh" is rejected with no_checksum.
SentenceError parse_sentence(std::string_view line, bool require_checksum, Sentence& out) noexcept;

// ---- numbers -------------------------------------------------------------------------------------------------

// A decimal number such as "545.4", "-12", "0.00001" (no exponent, no spaces). Empty or malformed: nullopt.
std::optional<double> parse_decimal(std::string_view s) noexcept;
// A non-negative integer ("08"). Empty or malformed: nullopt.
std::optional<int> parse_int(std::string_view s) noexcept;
// Latitude "ddmm.mmmm" with hemisphere "N"/"S", or longitude "dddmm.mmmm" with "E"/"W", in degrees (south and
// west negative). Checks minutes < 60 and |lat| <= 90, |lon| <= 180. Empty: nullopt.
std::optional<double> parse_latitude(std::string_view value, std::string_view hemisphere) noexcept;
std::optional<double> parse_longitude(std::string_view value, std::string_view hemisphere) noexcept;
// UTC time of day "hhmmss.sss" in seconds since midnight (nullopt when empty or out of range).
std::optional<double> parse_utc_time(std::string_view s) noexcept;

// ---- sentences -----------------------------------------------------------------------------------------------

// GGA fix quality indicator.
enum class FixQuality : int {
  invalid = 0,
  single = 1,  // GPS/GNSS fix, no corrections
  dgps = 2,    // differential (SBAS, DGPS)
  pps = 3,
  rtk_fixed = 4,
  rtk_float = 5,
  estimated = 6,  // dead reckoning
  manual = 7,
  simulation = 8,
};

enum class ParseError : std::uint8_t { none, wrong_type, missing_field, bad_field, out_of_range };
const char* to_string(ParseError e) noexcept;

struct Gga {
  std::optional<double> utc_s;  // time of the fix, s since midnight UTC
  bool has_position = false;    // latitude and longitude present (absent when there is no fix)
  double lat_deg = 0.0, lon_deg = 0.0;
  int quality = 0;  // FixQuality as an integer (0..8)
  int satellites = 0;
  std::optional<double> hdop;
  std::optional<double> altitude_msl;      // antenna altitude above mean sea level [m]
  std::optional<double> geoid_separation;  // geoid above the WGS-84 ellipsoid [m]
  std::optional<double> correction_age_s;  // age of the differential corrections [s]
  // Ellipsoidal height h = altitude + separation when both are there, else the altitude alone.
  std::optional<double> ellipsoidal_height() const noexcept;
};
ParseError parse_gga(const Sentence& s, Gga& out) noexcept;

struct Rmc {
  std::optional<double> utc_s;
  bool active = false;  // status 'A' (valid); 'V' is a warning / no fix
  bool has_position = false;
  double lat_deg = 0.0, lon_deg = 0.0;
  std::optional<double> speed_mps;   // speed over ground (knots in the sentence)
  std::optional<double> course_deg;  // course over ground, degrees true (clockwise from north)
  char mode = 0;                     // NMEA 2.3+ mode indicator (A, D, F, R, N, E, ...); 0 when absent
};
ParseError parse_rmc(const Sentence& s, Rmc& out) noexcept;

struct Vtg {
  std::optional<double> course_deg;  // true course over ground
  std::optional<double> speed_mps;   // from the km/h field, else the knots field
  char mode = 0;
};
ParseError parse_vtg(const Sentence& s, Vtg& out) noexcept;

// True heading (dual-antenna GNSS, gyrocompass, AHRS): degrees clockwise from true north, in [0, 360).
struct Hdt {
  double heading_deg = 0.0;
};
ParseError parse_hdt(const Sentence& s, Hdt& out) noexcept;

// ---- the byte stream -----------------------------------------------------------------------------------------

// Cuts a byte stream into lines that start with '$' or '!' and end with LF (CR LF), in a buffer of fixed
// capacity. Bytes between sentences (binary protocols on the same port, noise) are counted, not kept. A '$'
// inside a line starts a new sentence and the unfinished one is counted as truncated. A line longer than the
// capacity is dropped up to its end and counted as overlong.
class LineAssembler {
 public:
  static constexpr std::size_t kCapacity = 256;  // NMEA allows 82 characters; proprietary sentences run longer

  struct Counts {
    std::uint64_t lines = 0;          // complete lines delivered
    std::uint64_t garbage_bytes = 0;  // bytes outside any sentence
    std::uint64_t truncated = 0;      // sentences cut short by a new '$'
    std::uint64_t overlong = 0;       // lines longer than kCapacity
  };

  // Feeds bytes; calls on_line(std::string_view line) for every complete line (without CR LF). The view is valid
  // only during the call. Returns the number of lines delivered.
  template <class OnLine>
  int feed(std::span<const std::uint8_t> bytes, OnLine&& on_line) {
    int n = 0;
    for (const std::uint8_t b : bytes) {
      if (push(b)) {
        on_line(std::string_view(buffer_.data(), length_));
        length_ = 0;
        ++n;
      }
    }
    return n;
  }
  // Drops a partial line (after a reconnect: the rest of it is gone).
  void reset() noexcept {
    if (state_ == State::in_line && length_ > 0) ++counts_.truncated;
    state_ = State::idle;
    length_ = 0;
  }
  const Counts& counts() const noexcept { return counts_; }
  std::size_t pending() const noexcept { return length_; }

 private:
  enum class State : std::uint8_t { idle, in_line, skipping };
  // Returns true when a line is complete in buffer_[0, length_).
  bool push(std::uint8_t b) noexcept;

  std::array<char, kCapacity> buffer_{};
  std::size_t length_ = 0;
  State state_ = State::idle;
  Counts counts_;
};

}  // namespace trellis::drivers::nmea
