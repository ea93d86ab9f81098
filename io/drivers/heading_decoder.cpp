#include "io/drivers/heading_decoder.h"

#include <cmath>
#include <numbers>

#include "io/drivers/geodesy.h"

namespace trellis::drivers {

std::uint64_t HeadingDecoder::garbage_bytes() const noexcept {
  return config_.protocol == HeadingProtocol::xsens_mt ? xbus_.counts().garbage_bytes
                                                       : lines_.counts().garbage_bytes;
}

std::uint64_t HeadingDecoder::rejected() const noexcept {
  std::uint64_t n = counts_.bad_checksum + counts_.malformed + counts_.no_orientation + counts_.unsupported_format;
  if (config_.protocol == HeadingProtocol::xsens_mt) {
    n += xbus_.counts().bad_checksum + xbus_.counts().oversized;
  } else {
    n += lines_.counts().truncated + lines_.counts().overlong;
  }
  return n;
}

void HeadingDecoder::feed(std::span<const std::uint8_t> bytes, double t) noexcept {
  if (config_.protocol == HeadingProtocol::xsens_mt) {
    xbus_.feed(bytes, [&](std::uint8_t mid, std::span<const std::uint8_t> data) {
      if (mid == xsens::kMidMtData2) {
        on_mtdata2(data, t);
      } else if (mid == xsens::kMidError) {
        ++counts_.device_errors;
      } else {
        ++counts_.other_messages;
      }
    });
  } else {
    lines_.feed(bytes, [&](std::string_view line) { on_line(line, t); });
  }
}

void HeadingDecoder::on_mtdata2(std::span<const std::uint8_t> payload, double t) noexcept {
  xsens::Orientation o;
  if (xsens::parse_mtdata2(payload, o) != xsens::PacketError::none) {
    ++counts_.malformed;
    return;
  }
  if (o.unsupported_format && !o.has_quaternion && !o.has_euler) {
    ++counts_.unsupported_format;
    return;
  }
  const auto yaw = xsens::enu_yaw(o);
  if (!yaw) {
    ++counts_.no_orientation;
    return;
  }
  if (config_.require_filter_valid && o.has_status && !(o.status & xsens::kStatusFilterValid)) {
    ++counts_.filter_invalid;
    return;
  }
  accept(*yaw, t);
}

void HeadingDecoder::on_line(std::string_view line, double t) noexcept {
  const nmea::SentenceError se = nmea::parse_sentence(line, config_.require_checksum, sentence_);
  if (se == nmea::SentenceError::bad_checksum || se == nmea::SentenceError::no_checksum) {
    ++counts_.bad_checksum;
    return;
  }
  if (se != nmea::SentenceError::none) {
    ++counts_.malformed;
    return;
  }
  if (sentence_.type() != "HDT") {
    ++counts_.other_messages;
    return;
  }
  nmea::Hdt h;
  const nmea::ParseError e = nmea::parse_hdt(sentence_, h);
  if (e == nmea::ParseError::missing_field) return;  // no heading solution now
  if (e != nmea::ParseError::none) {
    ++counts_.malformed;
    return;
  }
  accept((90.0 - h.heading_deg) * std::numbers::pi / 180.0, t);
}

void HeadingDecoder::accept(double yaw_enu, double t) noexcept {
  yaw_enu_ = geodesy::wrap_pi(yaw_enu);
  heading_ = geodesy::wrap_pi(yaw_enu - config_.declination - config_.theta_rows - config_.mounting_yaw);
  stamp_ = t;
  has_ = true;
  ++counts_.samples;
}

}  // namespace trellis::drivers
