#include "io/drivers/gnss_receiver.h"

#include <cmath>
#include <limits>

namespace trellis::drivers {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int rank_of(int q) noexcept {
  switch (q) {
    case 4:
      return 3;  // RTK fixed
    case 5:
      return 2;  // RTK float
    case 2:
    case 3:
      return 1;  // DGPS, PPS
    case 1:
      return 0;  // single
    default:
      return -1;  // invalid, estimated, manual, simulation
  }
}

}  // namespace

bool fix_quality_accepted(int gga_quality, MinFixQuality minimum) noexcept {
  const int r = rank_of(gga_quality);
  return r >= 0 && r >= static_cast<int>(minimum);
}

std::uint64_t GnssReceiver::rejected() const noexcept {
  const auto& s = lines_.counts();
  return counts_.bad_checksum + counts_.no_checksum + counts_.malformed + counts_.out_of_range + s.truncated +
         s.overlong;
}

void GnssReceiver::feed(std::span<const std::uint8_t> bytes, double t) noexcept {
  lines_.feed(bytes, [&](std::string_view line) { on_line(line, t); });
}

void GnssReceiver::count_parse_error(nmea::ParseError e) noexcept {
  if (e == nmea::ParseError::out_of_range)
    ++counts_.out_of_range;
  else
    ++counts_.malformed;
}

void GnssReceiver::on_line(std::string_view line, double t) noexcept {
  const nmea::SentenceError se = nmea::parse_sentence(line, config_.require_checksum, sentence_);
  switch (se) {
    case nmea::SentenceError::none:
      break;
    case nmea::SentenceError::bad_checksum:
      ++counts_.bad_checksum;
      return;
    case nmea::SentenceError::no_checksum:
      ++counts_.no_checksum;
      return;
    default:
      ++counts_.malformed;
      return;
  }
  ++counts_.sentences;
  const std::string_view type = sentence_.type();
  if (type == "GGA") {
    ++counts_.gga;
    on_gga(sentence_, t);
  } else if (type == "RMC") {
    ++counts_.rmc;
    nmea::Rmc r;
    const auto e = nmea::parse_rmc(sentence_, r);
    if (e != nmea::ParseError::none) return count_parse_error(e);
    if (r.active) on_course(r.course_deg, r.speed_mps);
  } else if (type == "VTG") {
    ++counts_.vtg;
    nmea::Vtg v;
    const auto e = nmea::parse_vtg(sentence_, v);
    if (e != nmea::ParseError::none) return count_parse_error(e);
    if (v.mode != 'N') on_course(v.course_deg, v.speed_mps);
  } else if (type == "HDT") {
    ++counts_.hdt;
    nmea::Hdt h;
    const auto e = nmea::parse_hdt(sentence_, h);
    if (e == nmea::ParseError::missing_field) return;  // "$GPHDT,,T": no heading solution now
    if (e != nmea::ParseError::none) return count_parse_error(e);
    heading_ = config_.frame.heading_of_bearing(h.heading_deg);
    heading_stamp_ = t;
    has_heading_ = true;
    ++counts_.headings;
  } else {
    ++counts_.other;
  }
}

void GnssReceiver::on_gga(const nmea::Sentence& s, double t) noexcept {
  nmea::Gga g;
  const auto e = nmea::parse_gga(s, g);
  if (e != nmea::ParseError::none) return count_parse_error(e);
  last_quality_ = g.quality;
  satellites_ = g.satellites;
  hdop_ = g.hdop.value_or(kNaN);
  correction_age_ = g.correction_age_s.value_or(kNaN);
  if (!g.has_position || !fix_quality_accepted(g.quality, config_.min_quality)) {
    ++counts_.gated_quality;
    return;
  }
  if (config_.max_hdop > 0.0 && (!g.hdop || *g.hdop > config_.max_hdop)) {
    ++counts_.gated_hdop;
    return;
  }
  const double h = g.ellipsoidal_height().value_or(config_.frame.datum().h);
  const Eigen::Vector3d p = config_.frame.local({g.lat_deg, g.lon_deg, h});
  if (!p.allFinite() || std::hypot(p.x(), p.y()) > config_.max_distance) {
    ++counts_.out_of_range;
    return;
  }
  local_ = p;
  fix_stamp_ = t;
  fix_utc_ = g.utc_s.value_or(kNaN);
  fix_quality_ = g.quality;
  has_fix_ = true;
  ++counts_.fixes;
}

void GnssReceiver::on_course(const std::optional<double>& course_deg,
                             const std::optional<double>& speed) noexcept {
  if (speed) speed_ = *speed;
  if (course_deg && speed && *speed >= config_.min_course_speed) {
    course_ = config_.frame.heading_of_bearing(*course_deg);
    has_course_ = true;
  }
}

}  // namespace trellis::drivers
