// Fuzz target: bytes as a GNSS receiver's serial port delivers them, into drivers::GnssReceiver (line assembly,
// checksum, GGA/RMC/VTG/HDT, gating), and each line into the NMEA field parsers on their own. The first byte
// picks the receiver's configuration; the rest is the stream, fed in two reads with a reconnect between them.
// Promises checked: whatever the input, an accepted fix is finite and within max_distance of the datum, course
// and heading are finite, and the parsers' results respect their documented ranges.
#include <cmath>
#include <string_view>

#include "fuzz/fuzz_entries.h"
#include "fuzz/support.h"
#include "io/drivers/gnss_receiver.h"
#include "io/drivers/nmea.h"

namespace trellis::fuzz {
namespace {

namespace nmea = drivers::nmea;

drivers::GnssConfig config_of(std::uint8_t b) {
  drivers::GnssConfig c;
  // The datum of the project's tests (an orchard near Bologna) and its row bearing.
  c.frame = drivers::geodesy::LocalFrame({44.5, 11.3, 40.0}, 30.0);
  c.min_quality = static_cast<drivers::MinFixQuality>(b & 3u);
  c.require_checksum = (b & 4u) != 0;
  c.max_hdop = (b & 8u) != 0 ? 2.0 : 0.0;
  c.max_distance = (b & 16u) != 0 ? 1.0e7 : 10000.0;  // 1e7 m: no distance gate on Earth
  return c;
}

void parse_fields(std::string_view line) {
  nmea::Sentence s;
  if (nmea::parse_sentence(line, false, s) != nmea::SentenceError::none) return;
  require(s.count >= 1 && s.count <= nmea::kMaxFields, "a sentence has 1..kMaxFields fields");
  nmea::Gga gga;
  if (nmea::parse_gga(s, gga) == nmea::ParseError::none && gga.has_position) {
    require(std::abs(gga.lat_deg) <= 90.0 && std::abs(gga.lon_deg) <= 180.0, "GGA position within range");
  }
  nmea::Rmc rmc;
  nmea::parse_rmc(s, rmc);
  nmea::Vtg vtg;
  nmea::parse_vtg(s, vtg);
  nmea::Hdt hdt;
  if (nmea::parse_hdt(s, hdt) == nmea::ParseError::none) {
    require(hdt.heading_deg >= 0.0 && hdt.heading_deg < 360.0, "HDT heading in [0, 360)");
  }
  for (int i = 0; i + 1 < s.count; ++i) {
    if (const auto lat = nmea::parse_latitude(s.field(i), s.field(i + 1))) {
      require(std::abs(*lat) <= 90.0, "latitude within +-90");
    }
    if (const auto lon = nmea::parse_longitude(s.field(i), s.field(i + 1))) {
      require(std::abs(*lon) <= 180.0, "longitude within +-180");
    }
    if (const auto t = nmea::parse_utc_time(s.field(i))) require(*t >= 0.0 && *t < 86401.0, "UTC time of day");
    if (const auto n = nmea::parse_int(s.field(i))) require(*n >= 0, "parse_int is non-negative");
    if (const auto d = nmea::parse_decimal(s.field(i))) require(std::isfinite(*d), "parse_decimal is finite");
  }
}

}  // namespace

int fuzz_nmea(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const drivers::GnssConfig config = config_of(data[0]);
  drivers::GnssReceiver receiver(config);
  const std::span<const std::uint8_t> stream(data + 1, size - 1);
  const std::size_t half = stream.size() / 2;
  receiver.feed(stream.first(half), 1.0);
  receiver.reset_stream();
  receiver.feed(stream.subspan(half), 2.0);

  if (receiver.has_fix()) {
    require(receiver.local().allFinite(), "an accepted fix is finite");
    require(receiver.local().head<2>().norm() <= config.max_distance * 1.01 + 1.0, "a fix within max_distance");
  }
  if (receiver.has_course()) require(std::isfinite(receiver.course()), "course is finite");
  if (receiver.has_heading()) require(std::isfinite(receiver.heading()), "heading is finite");

  nmea::LineAssembler lines;
  lines.feed(stream, [](std::string_view line) {
    require(line.size() <= nmea::LineAssembler::kCapacity, "a line fits the assembler");
    parse_fields(line);
  });
  return 0;
}

}  // namespace trellis::fuzz
