// An NMEA GNSS receiver as the pose assembly needs it: sentences in, the antenna position in the orchard frame
// out, with fix-quality gating, sanity limits and counts of everything rejected. Pure (no I/O, no clock, no
// allocation): drivers.nmea_gnss feeds it the bytes it reads and the tick's time.
//
// Position comes from GGA only (it carries the fix quality and the height); RMC and VTG give the course and
// speed over ground, HDT the heading of a dual-antenna receiver. A GGA is accepted as a fix when its checksum
// is good, it parses, its quality is at least the configured minimum (RTK fixed > RTK float > DGPS/PPS > single;
// invalid, estimated, manual and simulation never count), its HDOP is within the limit, and its local position
// lies within max_distance of the datum. The time of validity of an accepted fix is the time it was read.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string_view>

#include "io/drivers/geodesy.h"
#include "io/drivers/nmea.h"

namespace trellis::drivers {

enum class MinFixQuality : std::uint8_t { single, dgps, rtk_float, rtk_fixed };

// Whether a GGA quality indicator meets the minimum.
bool fix_quality_accepted(int gga_quality, MinFixQuality minimum) noexcept;

struct GnssConfig {
  geodesy::LocalFrame frame;
  MinFixQuality min_quality = MinFixQuality::rtk_float;
  double max_hdop = 0.0;          // > 0: fixes with a larger HDOP are gated
  double max_distance = 10000.0;  // m from the datum; farther fixes are rejected (wrong datum, corrupted data)
  bool require_checksum = true;
  double min_course_speed = 0.2;  // m/s: course over ground below this speed is not used
};

struct GnssCounts {
  std::uint64_t sentences = 0;  // lines that passed the checksum and split
  std::uint64_t bad_checksum = 0;
  std::uint64_t no_checksum = 0;
  std::uint64_t malformed = 0;     // not printable, too short, too many fields, or a field that does not parse
  std::uint64_t out_of_range = 0;  // fields outside their range, or a fix beyond max_distance
  std::uint64_t gga = 0, rmc = 0, vtg = 0, hdt = 0, other = 0;
  std::uint64_t fixes = 0;          // accepted fixes
  std::uint64_t gated_quality = 0;  // GGA below the minimum quality (including no fix)
  std::uint64_t gated_hdop = 0;
  std::uint64_t headings = 0;
};

class GnssReceiver {
 public:
  explicit GnssReceiver(const GnssConfig& config) : config_(config) {}

  // Feeds bytes read at time t.
  void feed(std::span<const std::uint8_t> bytes, double t) noexcept;
  // One line (what the assembler delivers), read at time t.
  void on_line(std::string_view line, double t) noexcept;
  // After a reconnect: a partial line is gone.
  void reset_stream() noexcept { lines_.reset(); }

  // The last accepted fix.
  bool has_fix() const noexcept { return has_fix_; }
  const Eigen::Vector3d& local() const noexcept { return local_; }  // [x, y, z] in the orchard frame
  double fix_stamp() const noexcept { return fix_stamp_; }
  double fix_utc() const noexcept { return fix_utc_; }  // UTC seconds of day of the fix (NaN when absent)
  int fix_quality() const noexcept { return fix_quality_; }
  // The last GGA seen (accepted or gated): its quality, satellites, HDOP.
  int last_quality() const noexcept { return last_quality_; }
  int satellites() const noexcept { return satellites_; }
  double hdop() const noexcept { return hdop_; }
  double correction_age() const noexcept { return correction_age_; }
  // Course and speed over ground (RMC or VTG): the course as a heading in the orchard frame [rad].
  bool has_course() const noexcept { return has_course_; }
  double course() const noexcept { return course_; }
  double speed() const noexcept { return speed_; }
  // Heading of a dual-antenna receiver (HDT), in the orchard frame [rad].
  bool has_heading() const noexcept { return has_heading_; }
  double heading() const noexcept { return heading_; }
  double heading_stamp() const noexcept { return heading_stamp_; }

  // Sequence numbers that change with each accepted fix / heading (the block outputs valid = 1 on a change).
  std::uint64_t fix_sequence() const noexcept { return counts_.fixes; }
  std::uint64_t heading_sequence() const noexcept { return counts_.headings; }

  const GnssCounts& counts() const noexcept { return counts_; }
  const nmea::LineAssembler::Counts& stream_counts() const noexcept { return lines_.counts(); }
  // Everything rejected as bad input (not the quality gating, which is a decision about good input).
  std::uint64_t rejected() const noexcept;

 private:
  void on_gga(const nmea::Sentence& s, double t) noexcept;
  void on_course(const std::optional<double>& course_deg, const std::optional<double>& speed) noexcept;
  void count_parse_error(nmea::ParseError e) noexcept;

  GnssConfig config_;
  nmea::LineAssembler lines_;
  nmea::Sentence sentence_;
  GnssCounts counts_;
  bool has_fix_ = false;
  Eigen::Vector3d local_{0.0, 0.0, 0.0};
  double fix_stamp_ = 0.0, fix_utc_ = 0.0;
  int fix_quality_ = 0, last_quality_ = 0, satellites_ = 0;
  double hdop_ = 0.0, correction_age_ = 0.0;
  bool has_course_ = false;
  double course_ = 0.0, speed_ = 0.0;
  bool has_heading_ = false;
  double heading_ = 0.0, heading_stamp_ = 0.0;
};

}  // namespace trellis::drivers
