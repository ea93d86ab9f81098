// The IMU's heading as the pose assembly needs it: the device's byte stream in (Xsens MT binary MTData2, or NMEA
// $--HDT true heading), the heading of the robot in the orchard frame out. Pure (no I/O, no clock, no
// allocation): drivers.imu_heading feeds it the bytes it reads and the tick's time.
//
//   psi = wrap(yaw_enu - declination - theta_rows - mounting_yaw)
// yaw_enu: the sensor's x axis, counter-clockwise from east (magnetic east for a magnetometer-referenced AHRS, so
// the declination, east positive, turns it to true); theta_rows: the ENU angle of the orchard's +X axis
// (geodesy::LocalFrame); mounting_yaw: the sensor's x axis relative to the robot's, counter-clockwise.
#pragma once

#include <cstdint>
#include <span>

#include "io/drivers/nmea.h"
#include "io/drivers/xsens.h"

namespace trellis::drivers {

enum class HeadingProtocol : std::uint8_t { xsens_mt, nmea_hdt };

struct HeadingConfig {
  HeadingProtocol protocol = HeadingProtocol::xsens_mt;
  double theta_rows = 0.0;           // rad, ENU angle of the orchard's +X
  double declination = 0.0;          // rad, east positive
  double mounting_yaw = 0.0;         // rad
  bool require_filter_valid = true;  // Xsens: samples whose status word says the filter is not valid are rejected
  bool require_checksum = true;      // NMEA
};

struct HeadingCounts {
  std::uint64_t samples = 0;             // headings accepted
  std::uint64_t bad_checksum = 0;        // Xbus or NMEA checksum failures
  std::uint64_t malformed = 0;           // packets or sentences that do not parse
  std::uint64_t no_orientation = 0;      // MTData2 without quaternion or Euler angles
  std::uint64_t filter_invalid = 0;      // status word without FilterValid
  std::uint64_t unsupported_format = 0;  // orientation in fixed point
  std::uint64_t other_messages = 0;      // other Xbus messages or NMEA sentences
  std::uint64_t device_errors = 0;       // Xbus Error messages (MID 0x42)
};

class HeadingDecoder {
 public:
  explicit HeadingDecoder(const HeadingConfig& config) : config_(config) {}

  void feed(std::span<const std::uint8_t> bytes, double t) noexcept;
  void reset_stream() noexcept {
    xbus_.reset();
    lines_.reset();
  }

  bool has_heading() const noexcept { return has_; }
  double heading() const noexcept { return heading_; }  // orchard frame [rad]
  double yaw_enu() const noexcept { return yaw_enu_; }  // as the device reported it [rad]
  double stamp() const noexcept { return stamp_; }
  std::uint64_t sequence() const noexcept { return counts_.samples; }
  const HeadingCounts& counts() const noexcept { return counts_; }
  std::uint64_t garbage_bytes() const noexcept;
  std::uint64_t rejected() const noexcept;  // bad input (not the filter-valid gating)

  // One MTData2 payload / one NMEA line (exposed for tests).
  void on_mtdata2(std::span<const std::uint8_t> payload, double t) noexcept;
  void on_line(std::string_view line, double t) noexcept;

 private:
  void accept(double yaw_enu, double t) noexcept;

  HeadingConfig config_;
  xsens::MessageAssembler xbus_;
  nmea::LineAssembler lines_;
  nmea::Sentence sentence_;
  HeadingCounts counts_;
  bool has_ = false;
  double heading_ = 0.0, yaw_enu_ = 0.0, stamp_ = 0.0;
};

}  // namespace trellis::drivers
