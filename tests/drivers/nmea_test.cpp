// NMEA 0183: checksums against published sentences, the fields of GGA/RMC/VTG/HDT, malformed fields, and the
// line assembler on garbage, truncated and overlong input split across reads.

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <string>
#include <vector>

#include "io/drivers/nmea.h"
#include "tests/drivers/driver_test_util.h"

namespace trellis::drivers::nmea {
namespace {

using driver_test::bytes_of;

// Sentence fields are views into the line: keep the lines of a test alive.
const std::string& keep(std::string text) {
  static std::deque<std::string> lines;
  return lines.emplace_back(std::move(text));
}
const std::string& sentence(const std::string& body) { return keep(driver_test::sentence(body)); }

// The classic examples of the NMEA literature, with the checksums printed there.
constexpr const char* kGga = "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47";
constexpr const char* kRmc = "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A";
constexpr const char* kVtg = "$GPVTG,054.7,T,034.4,M,005.5,N,010.2,K*48";

TEST(Nmea, ChecksumOfPublishedSentences) {
  EXPECT_EQ(checksum("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), 0x47);
  EXPECT_EQ(checksum("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W"), 0x6A);
  EXPECT_EQ(checksum("GPVTG,054.7,T,034.4,M,005.5,N,010.2,K"), 0x48);
  Sentence s;
  for (const char* line : {kGga, kRmc, kVtg})
    EXPECT_EQ(parse_sentence(line, true, s), SentenceError::none) << line;
  EXPECT_EQ(parse_sentence("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*46", true, s),
            SentenceError::bad_checksum);
  EXPECT_EQ(parse_sentence("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*4g", true, s),
            SentenceError::bad_checksum);
  EXPECT_EQ(parse_sentence("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*4", true, s),
            SentenceError::bad_checksum);
  // A lower-case checksum is accepted (some receivers send it), a missing one only when not required.
  EXPECT_EQ(parse_sentence("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6a", true, s),
            SentenceError::none);
  EXPECT_EQ(parse_sentence("$GPHDT,274.07,T", true, s), SentenceError::no_checksum);
  EXPECT_EQ(parse_sentence("$GPHDT,274.07,T", false, s), SentenceError::none);
  EXPECT_FALSE(s.had_checksum);
  EXPECT_EQ(parse_sentence("GPHDT,274.07,T*03", true, s), SentenceError::no_start);
  EXPECT_EQ(parse_sentence(std::string("$GPHDT,27\x01"
                                       "4.07,T*03"),
                           true, s),
            SentenceError::not_printable);
  EXPECT_EQ(parse_sentence("$G*47", true, s), SentenceError::too_short);
}

TEST(Nmea, SplitsFieldsAndNamesTheType) {
  Sentence s;
  ASSERT_EQ(parse_sentence(keep(std::string(kGga) + "\r"), true, s), SentenceError::none);
  EXPECT_EQ(s.count, 15);
  EXPECT_EQ(s.type(), "GGA");
  EXPECT_EQ(s.field(0), "GPGGA");
  EXPECT_EQ(s.field(13), "");
  EXPECT_EQ(s.field(99), "");
  ASSERT_EQ(parse_sentence(sentence("PUBX,00,081350.00"), true, s), SentenceError::none);
  EXPECT_EQ(s.type(), "PUBX");
  std::string many = "GPXXX";
  for (int i = 0; i < kMaxFields; ++i) many += ",1";
  EXPECT_EQ(parse_sentence(sentence(many), true, s), SentenceError::too_many_fields);
}

TEST(Nmea, NumbersAnglesAndTimes) {
  EXPECT_EQ(parse_decimal("545.4"), 545.4);
  EXPECT_EQ(parse_decimal("-21.3"), -21.3);
  EXPECT_FALSE(parse_decimal(""));
  EXPECT_FALSE(parse_decimal("1e5"));
  EXPECT_FALSE(parse_decimal("12a"));
  EXPECT_FALSE(parse_decimal("+1"));
  EXPECT_FALSE(parse_decimal("nan"));
  EXPECT_FALSE(parse_decimal("inf"));
  EXPECT_NEAR(*parse_latitude("4807.038", "N"), 48.0 + 7.038 / 60.0, 1e-13);
  EXPECT_NEAR(*parse_latitude("4807.038", "S"), -(48.0 + 7.038 / 60.0), 1e-13);
  EXPECT_NEAR(*parse_longitude("01131.000", "E"), 11.0 + 31.0 / 60.0, 1e-13);
  EXPECT_NEAR(*parse_longitude("12118.85961", "W"), -(121.0 + 18.85961 / 60.0), 1e-13);
  // Seven decimals of minutes (u-blox high-precision NMEA) keep 0.2 mm.
  EXPECT_NEAR(*parse_latitude("4622.9680123", "N"), 46.0 + 22.9680123 / 60.0, 1e-13);
  EXPECT_FALSE(parse_latitude("4860.000", "N"));   // minutes >= 60
  EXPECT_FALSE(parse_latitude("9100.000", "N"));   // beyond the pole
  EXPECT_FALSE(parse_latitude("4807.038", "E"));   // wrong hemisphere letter
  EXPECT_FALSE(parse_latitude("04807.038", "N"));  // a longitude's width
  EXPECT_FALSE(parse_longitude("18100.000", "E"));
  EXPECT_FALSE(parse_longitude("1131.000", "E"));
  EXPECT_FALSE(parse_latitude("48a7.038", "N"));
  EXPECT_NEAR(*parse_utc_time("123519"), 12 * 3600 + 35 * 60 + 19, 1e-12);
  EXPECT_NEAR(*parse_utc_time("001043.25"), 10 * 60 + 43.25, 1e-12);
  EXPECT_FALSE(parse_utc_time("246000"));
  EXPECT_FALSE(parse_utc_time("12351"));
  EXPECT_FALSE(parse_utc_time("123519,5"));
}

TEST(Nmea, GgaFields) {
  Sentence s;
  Gga g;
  ASSERT_EQ(parse_sentence(kGga, true, s), SentenceError::none);
  ASSERT_EQ(parse_gga(s, g), ParseError::none);
  EXPECT_TRUE(g.has_position);
  EXPECT_NEAR(g.lat_deg, 48.1173, 1e-12);
  EXPECT_NEAR(g.lon_deg, 11.516666666666667, 1e-12);
  EXPECT_EQ(g.quality, 1);
  EXPECT_EQ(g.satellites, 8);
  EXPECT_DOUBLE_EQ(*g.hdop, 0.9);
  EXPECT_DOUBLE_EQ(*g.altitude_msl, 545.4);
  EXPECT_DOUBLE_EQ(*g.geoid_separation, 46.9);
  EXPECT_NEAR(*g.ellipsoidal_height(), 592.3, 1e-9);
  EXPECT_FALSE(g.correction_age_s);
  // RTK fixed with correction age and station id (as a u-blox F9P sends it).
  ASSERT_EQ(parse_sentence(
                sentence("GNGGA,101530.40,4622.96801234,N,01117.20812345,E,4,31,0.52,215.312,M,47.118,M,1.4,0000"),
                true, s),
            SentenceError::none);
  ASSERT_EQ(parse_gga(s, g), ParseError::none);
  EXPECT_EQ(g.quality, 4);
  EXPECT_EQ(g.satellites, 31);
  EXPECT_DOUBLE_EQ(*g.correction_age_s, 1.4);
  // No fix: empty position, quality 0.
  ASSERT_EQ(parse_sentence(sentence("GPGGA,101531.00,,,,,0,00,99.99,,,,,,"), true, s), SentenceError::none);
  ASSERT_EQ(parse_gga(s, g), ParseError::none);
  EXPECT_FALSE(g.has_position);
  EXPECT_EQ(g.quality, 0);
  // A fix quality without a position, an unknown quality, malformed numbers.
  ASSERT_EQ(parse_sentence(sentence("GPGGA,101531.00,,,,,4,12,0.5,215.3,M,47.1,M,,"), true, s),
            SentenceError::none);
  EXPECT_EQ(parse_gga(s, g), ParseError::missing_field);
  ASSERT_EQ(parse_sentence(sentence("GPGGA,101531.00,4622.968,N,01117.208,E,9,12,0.5,215.3,M,47.1,M,,"), true, s),
            SentenceError::none);
  EXPECT_EQ(parse_gga(s, g), ParseError::out_of_range);
  ASSERT_EQ(parse_sentence(sentence("GPGGA,101531.00,4622.968,N,01117.208,E,4,12,0.x5,215.3,M,47.1,M,,"), true, s),
            SentenceError::none);
  EXPECT_EQ(parse_gga(s, g), ParseError::bad_field);
  ASSERT_EQ(parse_sentence(sentence("GPGGA,101531.00,4622.968,N"), true, s), SentenceError::none);
  EXPECT_EQ(parse_gga(s, g), ParseError::missing_field);
  ASSERT_EQ(parse_sentence(kRmc, true, s), SentenceError::none);
  EXPECT_EQ(parse_gga(s, g), ParseError::wrong_type);
}

TEST(Nmea, RmcVtgHdtFields) {
  Sentence s;
  Rmc r;
  ASSERT_EQ(parse_sentence(kRmc, true, s), SentenceError::none);
  ASSERT_EQ(parse_rmc(s, r), ParseError::none);
  EXPECT_TRUE(r.active);
  EXPECT_NEAR(*r.speed_mps, 22.4 * 1852.0 / 3600.0, 1e-12);
  EXPECT_DOUBLE_EQ(*r.course_deg, 84.4);
  EXPECT_EQ(r.mode, 0);
  ASSERT_EQ(parse_sentence(sentence("GNRMC,101530.40,V,,,,,,,130524,,,N,V"), true, s), SentenceError::none);
  ASSERT_EQ(parse_rmc(s, r), ParseError::none);
  EXPECT_FALSE(r.active);
  EXPECT_FALSE(r.has_position);
  EXPECT_EQ(r.mode, 'N');
  Vtg v;
  ASSERT_EQ(parse_sentence(kVtg, true, s), SentenceError::none);
  ASSERT_EQ(parse_vtg(s, v), ParseError::none);
  EXPECT_DOUBLE_EQ(*v.course_deg, 54.7);
  EXPECT_NEAR(*v.speed_mps, 10.2 / 3.6, 1e-12);
  ASSERT_EQ(parse_sentence(sentence("GNVTG,,T,,M,0.012,N,0.022,K,R"), true, s), SentenceError::none);
  ASSERT_EQ(parse_vtg(s, v), ParseError::none);
  EXPECT_FALSE(v.course_deg);
  EXPECT_EQ(v.mode, 'R');
  Hdt h;
  ASSERT_EQ(parse_sentence(sentence("GPHDT,274.07,T"), true, s), SentenceError::none);
  ASSERT_EQ(parse_hdt(s, h), ParseError::none);
  EXPECT_DOUBLE_EQ(h.heading_deg, 274.07);
  ASSERT_EQ(parse_sentence(sentence("GPHDT,,T"), true, s), SentenceError::none);
  EXPECT_EQ(parse_hdt(s, h), ParseError::missing_field);
  ASSERT_EQ(parse_sentence(sentence("GPHDT,361.0,T"), true, s), SentenceError::none);
  EXPECT_EQ(parse_hdt(s, h), ParseError::out_of_range);
  ASSERT_EQ(parse_sentence(sentence("GPHDT,12.0,M"), true, s), SentenceError::none);
  EXPECT_EQ(parse_hdt(s, h), ParseError::bad_field);
}

struct Collected {
  LineAssembler a;
  std::vector<std::string> lines;
  void feed(const std::string& text) {
    const auto b = bytes_of(text);
    a.feed(b, [&](std::string_view l) { lines.emplace_back(l); });
  }
};

TEST(Nmea, AssemblerKeepsPartialLinesAcrossReads) {
  Collected c;
  const std::string gga = std::string(kGga) + "\r\n";
  c.feed(gga.substr(0, 20));
  EXPECT_TRUE(c.lines.empty());
  EXPECT_EQ(c.a.pending(), 20u);
  c.feed(gga.substr(20));
  ASSERT_EQ(c.lines.size(), 1u);
  EXPECT_EQ(c.lines[0], kGga);
  // Byte by byte, two sentences and bare LF line ends.
  for (const char ch : std::string(kRmc) + "\n" + kVtg + "\n") c.feed(std::string(1, ch));
  ASSERT_EQ(c.lines.size(), 3u);
  EXPECT_EQ(c.lines[2], kVtg);
  EXPECT_EQ(c.a.counts().garbage_bytes, 0u);
}

TEST(Nmea, AssemblerCountsGarbageTruncatedAndOverlongLines) {
  Collected c;
  // Binary noise (a UBX frame header) before a sentence, a sentence cut short by the next one, a line of 300
  // characters, and a sentence after it.
  c.feed(std::string("\xb5\x62\x01\x07\x5c\x00", 6) + kGga + "\r\n");
  EXPECT_EQ(c.a.counts().garbage_bytes, 6u);
  c.feed("$GPGGA,1235");
  c.feed(std::string(kRmc) + "\r\n");
  EXPECT_EQ(c.a.counts().truncated, 1u);
  c.feed("$GPTXT," + std::string(300, 'A') + "\r\n" + kVtg + "\r\n");
  EXPECT_EQ(c.a.counts().overlong, 1u);
  ASSERT_EQ(c.lines.size(), 3u);
  EXPECT_EQ(c.lines[0], kGga);
  EXPECT_EQ(c.lines[1], kRmc);
  EXPECT_EQ(c.lines[2], kVtg);
  // A reset (reconnect) drops a partial line and counts it.
  c.feed("$GPGGA,12");
  c.a.reset();
  c.feed("345*00\r\n");
  EXPECT_EQ(c.a.counts().truncated, 2u);
  EXPECT_EQ(c.lines.size(), 3u);
}

TEST(Nmea, RandomBytesNeverCrashAndNeverPass) {
  // 200 kB of pseudo-random bytes with '$' and line ends sprinkled in: lines come out, none passes the checksum
  // by accident often (1 in 256 could), and nothing is out of bounds.
  LineAssembler a;
  Sentence s;
  std::uint64_t x = 88172645463325252ull;
  std::vector<std::uint8_t> chunk(997);
  int passed = 0, lines = 0;
  for (int round = 0; round < 200; ++round) {
    for (auto& b : chunk) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      const unsigned r = static_cast<unsigned>(x % 64);
      b = r == 0   ? '$'
          : r == 1 ? '\n'
          : r < 40 ? static_cast<std::uint8_t>(0x20 + (x >> 8) % 95)
                   : static_cast<std::uint8_t>(x >> 16);
    }
    a.feed(chunk, [&](std::string_view line) {
      ++lines;
      Gga g;
      if (parse_sentence(line, true, s) == SentenceError::none) {
        ++passed;
        (void)parse_gga(s, g);
      }
    });
  }
  EXPECT_GT(lines, 1000);
  EXPECT_LT(passed, lines / 50);
}

}  // namespace
}  // namespace trellis::drivers::nmea
