// The GNSS receiver logic on recorded-style NMEA: fix-quality gating (RTK fixed 4, float 5, single 1, no fix 0),
// HDOP and distance gates, checksum failures and malformed sentences counted, course and HDT heading in the
// orchard frame, and positions through NMEA text to the orchard frame at millimetres (Vincenty as reference).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "io/drivers/gnss_receiver.h"
#include "tests/drivers/driver_test_util.h"
#include "tests/drivers/vincenty.h"

namespace trellis::drivers {
namespace {

using driver_test::bytes_of;
using driver_test::gga_body;
using driver_test::line;
using geodesy::vincenty::Point;
using geodesy::vincenty::vincenty_direct;

constexpr double kPi = std::numbers::pi;
// On the ellipsoid (height 0), where Vincenty's points lie; the height scale is checked in geodesy_test.cpp.
const geodesy::Geodetic kDatum{46.3821, 11.2883, 0.0};
constexpr double kRowBearing = 17.5;  // the rows run 17.5 degrees east of north

GnssConfig config(MinFixQuality q = MinFixQuality::rtk_float) {
  GnssConfig c;
  c.frame = geodesy::LocalFrame(kDatum, kRowBearing);
  c.min_quality = q;
  return c;
}

// The geodetic position of the orchard point (x along the rows, y to the left), by Vincenty from the datum.
Point at(double x, double y) {
  const double s = std::hypot(x, y);
  const double azimuth = kRowBearing - std::atan2(y, x) * 180.0 / kPi;
  return vincenty_direct({kDatum.lat_deg, kDatum.lon_deg}, azimuth, s);
}

std::string gga(const char* time, double x, double y, int q, double hdop = 0.6) {
  const Point p = at(x, y);
  return line(gga_body(time, p.lat_deg, p.lon_deg, q, kDatum.h, hdop));
}

TEST(GnssReceiver, NmeaToOrchardFrameAtMillimetres) {
  GnssReceiver r(config(MinFixQuality::rtk_fixed));
  double worst = 0.0;
  int n = 0;
  for (double x : {0.0, 0.5, 12.0, 26.0, 150.0, -80.0, 300.0})
    for (double y : {0.0, 2.7, 8.1, -1.35, 250.0}) {
      r.feed(bytes_of(gga("101530.40", x, y, 4)), 1.0 + n);
      ASSERT_EQ(r.fix_sequence(), static_cast<std::uint64_t>(++n));
      worst = std::max(worst, std::hypot(r.local().x() - x, r.local().y() - y));
    }
  // 7 decimals of minutes quantise at 0.19 mm (latitude) and 0.13 mm (longitude); the rest is the geodesy.
  EXPECT_LT(worst, 5e-4) << "m over 300 m: NMEA -> WGS-84 -> ECEF -> ENU -> rows against Vincenty";
  EXPECT_EQ(r.counts().fixes, static_cast<std::uint64_t>(n));
}

TEST(GnssReceiver, GatesOnFixQuality) {
  struct Case {
    MinFixQuality min;
    std::array<bool, 5> accepts;  // qualities 4, 5, 2, 1, 0
  };
  const Case cases[] = {{MinFixQuality::rtk_fixed, {true, false, false, false, false}},
                        {MinFixQuality::rtk_float, {true, true, false, false, false}},
                        {MinFixQuality::dgps, {true, true, true, false, false}},
                        {MinFixQuality::single, {true, true, true, true, false}}};
  const int qualities[] = {4, 5, 2, 1, 0};
  for (const Case& c : cases) {
    for (int i = 0; i < 5; ++i) {
      GnssReceiver r(config(c.min));
      const std::string text =
          qualities[i] == 0 ? line("GNGGA,101531.00,,,,,0,00,99.99,,,,,,") : gga("101531.00", 3, 1, qualities[i]);
      r.feed(bytes_of(text), 2.0);
      EXPECT_EQ(r.has_fix(), c.accepts[static_cast<std::size_t>(i)])
          << "min " << static_cast<int>(c.min) << " q " << qualities[i];
      EXPECT_EQ(r.last_quality(), qualities[i]);
      EXPECT_EQ(r.counts().gated_quality, c.accepts[static_cast<std::size_t>(i)] ? 0u : 1u);
      EXPECT_EQ(r.rejected(), 0u) << "gating is not a rejection of bad input";
    }
  }
  // Estimated (6), manual (7) and simulation (8) never count as fixes.
  for (int q : {6, 7, 8}) {
    GnssReceiver r(config(MinFixQuality::single));
    r.feed(bytes_of(gga("101531.00", 3, 1, q)), 2.0);
    EXPECT_FALSE(r.has_fix()) << q;
  }
}

TEST(GnssReceiver, FixHoldsThroughGatedEpochsAndTakesTheNextGoodOne) {
  GnssReceiver r(config(MinFixQuality::rtk_float));
  r.feed(bytes_of(gga("101530.00", 10, 2.7, 4)), 1.0);
  ASSERT_TRUE(r.has_fix());
  EXPECT_EQ(r.fix_quality(), 4);
  EXPECT_DOUBLE_EQ(r.fix_stamp(), 1.0);
  r.feed(bytes_of(gga("101530.10", 10.5, 2.7, 1)), 1.1);  // single: gated, the RTK fix holds
  r.feed(bytes_of(line("GNGGA,101530.20,,,,,0,00,99.99,,,,,,")), 1.2);
  EXPECT_DOUBLE_EQ(r.fix_stamp(), 1.0);
  EXPECT_NEAR(r.local().x(), 10.0, 1e-3);
  EXPECT_EQ(r.last_quality(), 0);
  EXPECT_EQ(r.counts().gated_quality, 2u);
  r.feed(bytes_of(gga("101530.30", 11.0, 2.7, 5)), 1.3);  // float: accepted
  EXPECT_DOUBLE_EQ(r.fix_stamp(), 1.3);
  EXPECT_EQ(r.fix_quality(), 5);
  EXPECT_NEAR(r.local().x(), 11.0, 1e-3);
  EXPECT_NEAR(r.fix_utc(), 10 * 3600 + 15 * 60 + 30.3, 1e-9);
}

TEST(GnssReceiver, HdopAndDistanceGates) {
  GnssConfig c = config(MinFixQuality::rtk_fixed);
  c.max_hdop = 2.0;
  c.max_distance = 1000.0;
  GnssReceiver r(c);
  r.feed(bytes_of(gga("101530.00", 10, 0, 4, 2.5)), 1.0);
  EXPECT_FALSE(r.has_fix());
  EXPECT_EQ(r.counts().gated_hdop, 1u);
  r.feed(bytes_of(gga("101530.10", 1500, 0, 4, 0.5)), 1.1);  // 1.5 km away: a wrong datum or corrupted data
  EXPECT_FALSE(r.has_fix());
  EXPECT_EQ(r.counts().out_of_range, 1u);
  r.feed(bytes_of(gga("101530.20", 999, 0, 4, 0.5)), 1.2);
  EXPECT_TRUE(r.has_fix());
}

TEST(GnssReceiver, RejectsAndCountsBadInputWithoutLosingTheStream) {
  GnssReceiver r(config());
  std::string good = gga("101530.00", 5, 0, 4);
  std::string bad_checksum = good;
  bad_checksum[bad_checksum.size() - 3] = bad_checksum[bad_checksum.size() - 3] == '0' ? '1' : '0';
  std::string no_checksum = good.substr(0, good.find('*')) + "\r\n";
  std::string malformed = line("GNGGA,101530.00,46A2.968,N,01117.208,E,4,12,0.5,215.3,M,47.1,M,,");
  std::string truncated = good.substr(0, 30);  // then the next sentence starts
  std::string overlong = "$GPTXT," + std::string(400, 'x') + "\r\n";
  std::string garbage = "\x01\x02\xff\xfe garbage \x7f";
  r.feed(bytes_of(bad_checksum + no_checksum + malformed + truncated + overlong + garbage), 1.0);
  EXPECT_FALSE(r.has_fix());
  EXPECT_EQ(r.counts().bad_checksum, 1u);
  EXPECT_EQ(r.counts().no_checksum, 1u);
  EXPECT_EQ(r.counts().malformed, 1u);
  EXPECT_EQ(r.stream_counts().truncated, 1u);  // cut short by the next '$'
  r.feed(bytes_of(good), 1.1);                 // the stream goes on: the next good sentence is a fix
  EXPECT_TRUE(r.has_fix());
  EXPECT_EQ(r.stream_counts().overlong, 1u);
  EXPECT_GT(r.stream_counts().garbage_bytes, 0u);
  EXPECT_EQ(r.rejected(), 5u);  // checksum, no checksum, malformed, truncated, overlong
}

TEST(GnssReceiver, CourseSpeedAndDualAntennaHeading) {
  GnssReceiver r(config());
  // Moving along the rows at 0.7 m/s: course over ground = the row bearing = heading 0 in the orchard frame.
  char body[128];
  std::snprintf(body, sizeof body, "GNVTG,%.2f,T,,M,%.3f,N,%.3f,K,R", kRowBearing, 0.7 * 3600 / 1852, 0.7 * 3.6);
  r.feed(bytes_of(line(body)), 1.0);
  ASSERT_TRUE(r.has_course());
  EXPECT_NEAR(r.course(), 0.0, 1e-12);
  EXPECT_NEAR(r.speed(), 0.7, 1e-9);
  // Standing still, the course is not updated (it is noise), the speed is.
  r.feed(bytes_of(line("GNVTG,200.00,T,,M,0.010,N,0.019,K,R")), 1.1);
  EXPECT_NEAR(r.course(), 0.0, 1e-12);
  EXPECT_LT(r.speed(), 0.01);
  // RMC with status A: course 107.5 (90 degrees clockwise of the rows) = -pi/2; status V is ignored.
  r.feed(bytes_of(line("GNRMC,101530.40,A,4622.96800,N,01117.29800,E,1.000,107.50,130524,,,R,V")), 1.2);
  EXPECT_NEAR(r.course(), -kPi / 2, 1e-12);
  r.feed(bytes_of(line("GNRMC,101530.50,V,,,,,5.000,10.00,130524,,,N,V")), 1.3);
  EXPECT_NEAR(r.course(), -kPi / 2, 1e-12);
  // HDT: heading 17.5 + 180 = facing back down the rows = pi; an empty HDT is no solution, not an error.
  r.feed(bytes_of(line("GPHDT,197.50,T")), 1.4);
  ASSERT_TRUE(r.has_heading());
  EXPECT_NEAR(std::abs(r.heading()), kPi, 1e-12);
  EXPECT_DOUBLE_EQ(r.heading_stamp(), 1.4);
  r.feed(bytes_of(line("GPHDT,,T")), 1.5);
  EXPECT_DOUBLE_EQ(r.heading_stamp(), 1.4);
  EXPECT_EQ(r.rejected(), 0u);
  EXPECT_EQ(r.counts().hdt, 2u);
}

}  // namespace
}  // namespace trellis::drivers
