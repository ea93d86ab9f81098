// Xsens MT binary: Xbus framing and checksum, a recorded MTi MTData2 payload (quaternion and status word), Euler
// angles in ENU/NED/NWU, float64, resynchronisation after garbage and bad checksums, and the heading decoder's
// orchard-frame heading with declination and mounting yaw (Xsens and NMEA HDT).

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include "io/drivers/heading_decoder.h"
#include "io/drivers/xsens.h"
#include "tests/drivers/driver_test_util.h"

namespace trellis::drivers::xsens {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// An MTData2 payload recorded from an MTi-300 (PacketCounter, SampleTimeFine, Quaternion|Float32|ENU,
// StatusWord with FilterValid), as published with the open-source xsens-mti driver's test packets.
const std::vector<std::uint8_t> kRecorded = {0x10, 0x20, 0x02, 0x46, 0x82, 0x10, 0x60, 0x04, 0x01, 0xC4,
                                             0xFC, 0x3E, 0x20, 0x10, 0x10, 0x3F, 0x71, 0xCE, 0x6C, 0xBE,
                                             0xA5, 0x6B, 0xCF, 0x3C, 0x61, 0x3B, 0xD8, 0xBD, 0x69, 0x1D,
                                             0x25, 0xE0, 0x20, 0x04, 0x00, 0x40, 0x00, 0x03};

std::vector<std::uint8_t> message(std::uint8_t mid, const std::vector<std::uint8_t>& data) {
  std::vector<std::uint8_t> out(data.size() + 8);
  out.resize(build_message(mid, data, out));
  return out;
}

void put_be32(std::vector<std::uint8_t>& v, std::uint32_t u) {
  for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<std::uint8_t>(u >> s));
}
void put_float(std::vector<std::uint8_t>& v, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  put_be32(v, u);
}
void put_double(std::vector<std::uint8_t>& v, double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, 8);
  put_be32(v, static_cast<std::uint32_t>(u >> 32));
  put_be32(v, static_cast<std::uint32_t>(u));
}

// An MTData2 payload with Euler angles (degrees) in the given precision/coordinate bits and a status word.
std::vector<std::uint8_t> euler_payload(double roll, double pitch, double yaw, std::uint16_t format,
                                        std::uint32_t status) {
  std::vector<std::uint8_t> p;
  const std::uint16_t xdi = kXdiEulerAngles | format;
  p.push_back(static_cast<std::uint8_t>(xdi >> 8));
  p.push_back(static_cast<std::uint8_t>(xdi & 0xFF));
  const bool f64 = (format & 0x3) == 3;
  p.push_back(f64 ? 24 : 12);
  for (double a : {roll, pitch, yaw}) f64 ? put_double(p, a) : put_float(p, static_cast<float>(a));
  p.push_back(0xE0);
  p.push_back(0x20);
  p.push_back(4);
  put_be32(p, status);
  return p;
}

TEST(Xsens, FramingAndChecksum) {
  const auto m = message(kMidMtData2, kRecorded);
  ASSERT_EQ(m.size(), 4 + kRecorded.size() + 1);
  EXPECT_EQ(m[0], 0xFA);
  EXPECT_EQ(m[1], 0xFF);
  EXPECT_EQ(m[2], 0x36);
  EXPECT_EQ(m[3], 38);
  EXPECT_EQ(m.back(), 0x12);  // computed by hand: 0xFF + 0x36 + 38 + sum(data) + 0x12 = 0 (mod 256)
  // Extended length (>= 255 data bytes).
  std::vector<std::uint8_t> big(300, 0x55);
  const auto e = message(0x36, big);
  EXPECT_EQ(e[3], 0xFF);
  EXPECT_EQ((e[4] << 8) | e[5], 300);
  MessageAssembler a;
  int got = 0;
  a.feed(e, [&](std::uint8_t, std::span<const std::uint8_t> d) {
    ++got;
    EXPECT_EQ(d.size(), 300u);
  });
  EXPECT_EQ(got, 1);
}

TEST(Xsens, RecordedPacketGivesItsHeading) {
  Orientation o;
  ASSERT_EQ(parse_mtdata2(kRecorded, o), PacketError::none);
  ASSERT_TRUE(o.has_quaternion);
  EXPECT_NEAR(o.q[0], 0.944556, 1e-6);
  EXPECT_NEAR(o.q[3], -0.05691256, 1e-7);
  EXPECT_EQ(o.frame, Frame::enu);
  EXPECT_TRUE(o.has_status);
  EXPECT_TRUE(o.status & kStatusFilterValid);
  EXPECT_TRUE(o.has_counter);
  EXPECT_EQ(o.counter, 0x4682);
  // yaw = atan2(R10, R00) of the quaternion's rotation matrix, computed separately: -6.6846 degrees.
  EXPECT_NEAR(*enu_yaw(o), -0.11666858958136647, 1e-7);
}

TEST(Xsens, EulerAnglesInEveryFrameAndPrecision) {
  Orientation o;
  // ENU float32: yaw 30 deg counter-clockwise from east.
  ASSERT_EQ(parse_mtdata2(euler_payload(1, 2, 30, 0x0, 3), o), PacketError::none);
  EXPECT_NEAR(*enu_yaw(o), 30 * kDeg, 1e-6);
  // NED: yaw 30 deg clockwise from north = 60 deg counter-clockwise from east.
  ASSERT_EQ(parse_mtdata2(euler_payload(1, 2, 30, 0x4, 3), o), PacketError::none);
  EXPECT_NEAR(*enu_yaw(o), 60 * kDeg, 1e-6);
  // NWU: yaw 30 deg counter-clockwise from north = 120 deg from east; float64.
  ASSERT_EQ(parse_mtdata2(euler_payload(1, 2, 30, 0x8 | 0x3, 3), o), PacketError::none);
  EXPECT_NEAR(*enu_yaw(o), 120 * kDeg, 1e-12);
  // Fixed point is flagged, not decoded.
  auto fp = euler_payload(0, 0, 0, 0x1, 3);
  ASSERT_EQ(parse_mtdata2(fp, o), PacketError::none);
  EXPECT_TRUE(o.unsupported_format);
  EXPECT_FALSE(enu_yaw(o));
  // Truncated packets and wrong sizes.
  auto cut = euler_payload(0, 0, 10, 0, 3);
  cut.resize(cut.size() - 2);
  EXPECT_EQ(parse_mtdata2(cut, o), PacketError::truncated);
  std::vector<std::uint8_t> wrong = {0x20, 0x30, 0x08, 0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(parse_mtdata2(wrong, o), PacketError::bad_size);
  // A zero quaternion has no yaw.
  std::vector<std::uint8_t> zero = {0x20, 0x10, 0x10};
  zero.resize(19, 0);
  ASSERT_EQ(parse_mtdata2(zero, o), PacketError::none);
  EXPECT_FALSE(enu_yaw(o));
}

TEST(Xsens, ResynchronisesAfterGarbageAndBadChecksums) {
  std::vector<std::uint8_t> stream = {0x00, 0xFA, 0x13, 0xFA};  // noise, a preamble without bus id
  auto bad = message(kMidMtData2, kRecorded);
  bad[10] ^= 0x40;  // corrupted in transit
  stream.insert(stream.end(), bad.begin(), bad.end());
  const auto good = message(kMidMtData2, kRecorded);
  stream.insert(stream.end(), good.begin(), good.end());
  const auto other = message(0x3E, {});  // WakeUp
  stream.insert(stream.end(), other.begin(), other.end());
  MessageAssembler a;
  std::vector<std::uint8_t> mids;
  // Fed in odd-sized chunks.
  for (std::size_t i = 0; i < stream.size(); i += 7)
    a.feed(std::span(stream.data() + i, std::min<std::size_t>(7, stream.size() - i)),
           [&](std::uint8_t mid, std::span<const std::uint8_t>) { mids.push_back(mid); });
  ASSERT_EQ(mids.size(), 2u);
  EXPECT_EQ(mids[0], 0x36);
  EXPECT_EQ(mids[1], 0x3E);
  EXPECT_EQ(a.counts().bad_checksum, 1u);
  EXPECT_GE(a.counts().garbage_bytes, 3u);
}

TEST(HeadingDecoder, OrchardHeadingWithDeclinationAndMounting) {
  HeadingConfig c;
  c.theta_rows = (90.0 - 17.5) * kDeg;  // rows 17.5 deg east of north
  c.declination = 3.0 * kDeg;           // magnetic north 3 deg east of true north
  c.mounting_yaw = 0.1;
  HeadingDecoder d(c);
  // The sensor reports (magnetic) ENU yaw 75.5 deg: true 72.5 deg = along the rows; the robot is 0.1 rad right of
  // it.
  d.feed(message(kMidMtData2, euler_payload(0, 0, 75.5, 0x0, 3)), 1.0);
  ASSERT_TRUE(d.has_heading());
  EXPECT_NEAR(d.heading(), -0.1, 1e-6);
  EXPECT_NEAR(d.yaw_enu(), 75.5 * kDeg, 1e-6);
  EXPECT_DOUBLE_EQ(d.stamp(), 1.0);
  // FilterValid missing: rejected as not valid (counted apart from bad input).
  d.feed(message(kMidMtData2, euler_payload(0, 0, 10, 0x0, 1)), 1.1);
  EXPECT_DOUBLE_EQ(d.stamp(), 1.0);
  EXPECT_EQ(d.counts().filter_invalid, 1u);
  // No orientation packet at all; an error message from the device; a bad checksum.
  d.feed(message(kMidMtData2, {0x10, 0x20, 0x02, 0x00, 0x01}), 1.2);
  d.feed(message(kMidError, {0x04}), 1.2);
  auto bad = message(kMidMtData2, euler_payload(0, 0, 10, 0x0, 3));
  bad.back() ^= 1;
  d.feed(bad, 1.3);
  EXPECT_EQ(d.counts().no_orientation, 1u);
  EXPECT_EQ(d.counts().device_errors, 1u);
  EXPECT_EQ(d.rejected(), 2u);
  EXPECT_EQ(d.sequence(), 1u);
}

TEST(HeadingDecoder, NmeaHdt) {
  HeadingConfig c;
  c.protocol = HeadingProtocol::nmea_hdt;
  c.theta_rows = (90.0 - 17.5) * kDeg;
  HeadingDecoder d(c);
  d.feed(driver_test::bytes_of(driver_test::line("HEHDT,17.50,T")), 2.0);
  ASSERT_TRUE(d.has_heading());
  EXPECT_NEAR(d.heading(), 0.0, 1e-12);
  d.feed(driver_test::bytes_of(driver_test::line("HEHDT,107.50,T")), 2.1);
  EXPECT_NEAR(d.heading(), -kPi / 2, 1e-12);
  d.feed(driver_test::bytes_of("$HEHDT,10.0,T*00\r\n" + driver_test::line("HEROT,0.5,A")), 2.2);
  EXPECT_EQ(d.counts().bad_checksum, 1u);
  EXPECT_EQ(d.counts().other_messages, 1u);
  EXPECT_NEAR(d.heading(), -kPi / 2, 1e-12);
}

}  // namespace
}  // namespace trellis::drivers::xsens
