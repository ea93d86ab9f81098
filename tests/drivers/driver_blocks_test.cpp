// The driver blocks with real byte streams and no hardware: NMEA through a pseudo-terminal and a pipe, Xsens MT
// binary through a pseudo-terminal, struct input_event records through a FIFO, struct can_frame records through a
// socket pair. Parsing, gating, normalisation, dead zones, deadman, e-stop, checksum failures, truncated and
// garbage input (rejected and counted, never a crash), stale and disconnect paths, reopening.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/input.h>
#include <net/if.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "io/drivers/device.h"
#include "io/drivers/xsens.h"
#include "runtime/block_harness.h"
#include "runtime/diagnostics.h"
#include "runtime/metrics.h"
#include "tests/drivers/driver_test_util.h"
#include "tests/drivers/vincenty.h"

namespace trellis {
namespace {

using driver_test::CanPair;
using driver_test::gga_body;
using driver_test::line;
using driver_test::opts;
using driver_test::Pipe;
using driver_test::Pty;
using driver_test::TempDir;
using driver_test::write_all;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
const char* kDatumYaml = "[46.3821, 11.2883, 0.0]";  // on the ellipsoid, where Vincenty's points lie
constexpr double kLat0 = 46.3821, kLon0 = 11.2883, kH0 = 0.0, kBearing = 17.5;

std::string gga_at(const char* time, double x, double y, int q) {
  const double s = std::hypot(x, y), az = kBearing - std::atan2(y, x) / kDeg;
  const auto p = drivers::geodesy::vincenty::vincenty_direct({kLat0, kLon0}, az, s);
  return line(gga_body(time, p.lat_deg, p.lon_deg, q, kH0));
}

double out1(BlockHarness& b, const char* port) { return b.output(port)[0]; }

std::int64_t metric(const BlockHarness& b, const std::string& name) {
  MetricsReport m;
  const_cast<BlockHarness&>(b).block().report(m);
  const auto* v = m.find(name);
  if (v == nullptr) {
    ADD_FAILURE() << "no metric " << name;
    return -1;
  }
  return std::get<std::int64_t>(*v);
}

// ---- GNSS ------------------------------------------------------------------------------------------------

std::string gnss_params(const std::string& device, const std::string& extra = "") {
  return "{device: '" + device + "', datum: " + kDatumYaml + ", row_bearing: 17.5" + extra + "}";
}

TEST(NmeaGnssBlock, ReadsAPseudoTerminalGatesAndGoesStale) {
  Pty pty;
  if (!pty.ok())
    GTEST_SKIP() << "no pseudo-terminals here (posix_openpt failed); the pipe tests cover the parsing";
  BlockHarness b("drivers.nmea_gnss", gnss_params(pty.slave, ", min_quality: rtk_fixed, deadline: 0.25"),
                 opts(0.01));
  b.check();
  b.initialize();
  pty.attach_probe();
  b.step(0.0, 0);
  EXPECT_EQ(out1(b, "valid"), 0.0);
  EXPECT_EQ(out1(b, "new_fix"), 0.0);
  EXPECT_EQ(out1(b, "stale"), 1.0);
  EXPECT_TRUE(std::isnan(out1(b, "stamp")));
  EXPECT_TRUE(std::isinf(out1(b, "age")));
  EXPECT_EQ(out1(b, "link"), 1.0);
  // An epoch as the F9P sends it at 10 Hz: GGA (RTK fixed), RMC, VTG.
  pty.send(gga_at("101530.00", 12.0, 2.7, 4) +
           line("GNRMC,101530.00,A,4622.92600,N,01116.99800,E,1.361,17.50,130524,,,R,V") +
           line("GNVTG,17.50,T,,M,1.361,N,2.520,K,R"));
  b.step(0.01, 1);
  EXPECT_EQ(out1(b, "new_fix"), 1.0);
  EXPECT_EQ(out1(b, "valid"), 1.0);
  EXPECT_NEAR(b.output("position")[0], 12.0, 1e-3);
  EXPECT_NEAR(b.output("position")[1], 2.7, 1e-3);
  EXPECT_NEAR(out1(b, "height"), 0.0, 1e-3);
  EXPECT_DOUBLE_EQ(out1(b, "stamp"), 0.01);
  EXPECT_EQ(out1(b, "quality"), 4.0);
  EXPECT_EQ(out1(b, "stale"), 0.0);
  EXPECT_NEAR(out1(b, "course"), 0.0, 1e-12);
  EXPECT_NEAR(out1(b, "speed"), 0.7, 1e-3);
  b.step(0.02, 2);
  EXPECT_EQ(out1(b, "new_fix"), 0.0) << "new_fix marks the hit that read the fix";
  EXPECT_EQ(out1(b, "valid"), 1.0) << "valid holds: the position is a fix, its stamp says when";
  EXPECT_DOUBLE_EQ(out1(b, "stamp"), 0.01);
  EXPECT_NEAR(out1(b, "age"), 0.01, 1e-12);
  // RTK float is below min_quality: gated, the fixed position holds and ages.
  pty.send(gga_at("101530.10", 12.5, 2.7, 5));
  b.step(0.11, 11);
  EXPECT_EQ(out1(b, "new_fix"), 0.0);
  EXPECT_EQ(out1(b, "quality"), 5.0);
  EXPECT_NEAR(b.output("position")[0], 12.0, 1e-3);
  // A sentence split across two reads (and two hits) is assembled.
  const std::string next = gga_at("101530.20", 13.0, 2.7, 4);
  pty.send(next.substr(0, 25));
  b.step(0.21, 21);
  EXPECT_EQ(out1(b, "new_fix"), 0.0);
  pty.send(next.substr(25));
  b.step(0.22, 22);
  EXPECT_EQ(out1(b, "new_fix"), 1.0);
  EXPECT_NEAR(b.output("position")[0], 13.0, 1e-3);
  // Nothing more: stale once older than 0.25 s.
  b.step(0.47, 47);
  EXPECT_EQ(out1(b, "stale"), 0.0);
  b.step(0.48, 48);
  EXPECT_EQ(out1(b, "stale"), 1.0);
  EXPECT_EQ(out1(b, "link"), 1.0) << "silent for less than link_timeout";
  EXPECT_EQ(metric(b, "drivers.gnss.fixes"), 2);
  EXPECT_EQ(metric(b, "drivers.gnss.gated_quality"), 1);
  // The receiver is unplugged (the pty hangs up): a lost link; the port cannot be reopened.
  pty.hang_up();
  b.step(0.49, 49);
  EXPECT_EQ(out1(b, "link"), 0.0);
  EXPECT_EQ(out1(b, "stale"), 1.0);
  EXPECT_NEAR(b.output("position")[0], 13.0, 1e-3) << "the last fix is held (and stale)";
  b.step(1.5, 150);
  b.step(2.6, 260);
  EXPECT_EQ(out1(b, "link"), 0.0);
  EXPECT_EQ(metric(b, "drivers.gnss.disconnects"), 1);
  EXPECT_GE(metric(b, "drivers.gnss.reopen_failures"), 1);
  b.block().terminate();
}

TEST(NmeaGnssBlock, GarbageBadChecksumsAndLongLinesAreRejectedAndCounted) {
  Pipe pipe;
  BlockHarness b("drivers.nmea_gnss", gnss_params(pipe.spec(), ", min_quality: rtk_float"), opts(0.01));
  b.initialize();
  std::string good = gga_at("101530.00", 3.0, 0.0, 5);
  std::string bad = good;
  bad[bad.size() - 4] ^= 0x01;  // one checksum digit wrong
  std::string noise;
  for (int i = 0; i < 5000; ++i) {
    const char c = static_cast<char>((i * 7919 + 13) & 0xFF);
    if (c != '$' && c != '!' && c != '\n') noise.push_back(c);  // binary noise between sentences
  }
  std::string stream = noise + bad + "$GPGGA,101530.00,4622.9" + "\r\n" /* truncated: no checksum */ + "$GPTXT," +
                       std::string(2000, 'Z') + "\r\n" + line("GNGGA,101530.00,,,,,0,00,99.99,,,,,,") +
                       line("GNGGA,101530.00,4622.968,N,01117.2X8,E,4,12,0.5,215.3,M,47.1,M,,");
  write_all(pipe.write_end, stream);
  b.step(0.0, 0);
  EXPECT_EQ(out1(b, "valid"), 0.0);
  EXPECT_GE(out1(b, "rejected"), 4.0);
  write_all(pipe.write_end, good);
  b.step(0.01, 1);
  EXPECT_EQ(out1(b, "new_fix"), 1.0) << "the stream recovers";
  EXPECT_NEAR(b.output("position")[0], 3.0, 1e-3);
  EXPECT_EQ(metric(b, "drivers.gnss.bad_checksum"), 1);
  EXPECT_EQ(metric(b, "drivers.gnss.no_checksum"), 1);
  EXPECT_EQ(metric(b, "drivers.gnss.overlong"), 1);
  EXPECT_EQ(metric(b, "drivers.gnss.malformed"), 1);
  EXPECT_EQ(metric(b, "drivers.gnss.gated_quality"), 1);
  EXPECT_GT(metric(b, "drivers.gnss.garbage_bytes"), 1000);
  // The writer goes away: end of file is a lost link; an inherited descriptor is not reopened.
  pipe.close_writer();
  b.step(0.02, 2);
  EXPECT_EQ(out1(b, "link"), 0.0);
  b.step(5.0, 500);
  EXPECT_EQ(out1(b, "link"), 0.0);
  EXPECT_EQ(metric(b, "drivers.gnss.reopens"), 0);
}

// A recorded log replayed from a file, named by its path: the end of the file is a lost link, the port is reopened
// every reopen_interval (and read again from the start), and the sentence cut by the end of the file is dropped
// with the old stream instead of being joined to the first line of the new one (which here, as in a log cut out
// of a longer one, starts with the end of a line).
TEST(NmeaGnssBlock, APortNamedByPathIsReopenedAfterItIsLost) {
  TempDir dir;
  const std::string cut = gga_at("101530.10", 9.0, 2.7, 4).substr(0, 30);
  const std::string log = dir.file("replay.nmea", "\r\n" + gga_at("101530.00", 8.0, 2.7, 4) + cut);
  BlockHarness b("drivers.nmea_gnss", gnss_params(log, ", reopen_interval: 0.5, link_timeout: 0"), opts(0.01));
  b.initialize();
  b.step(0.0, 0);
  EXPECT_EQ(out1(b, "new_fix"), 1.0);
  EXPECT_NEAR(b.output("position")[0], 8.0, 1e-3);
  b.step(0.01, 1);  // end of file
  EXPECT_EQ(out1(b, "link"), 0.0);
  b.step(0.5, 50);
  EXPECT_EQ(out1(b, "link"), 0.0) << "the next attempt is due at 0.51 s";
  EXPECT_EQ(metric(b, "drivers.gnss.reopens"), 0);
  b.step(0.51, 51);
  EXPECT_EQ(out1(b, "link"), 1.0);
  EXPECT_EQ(out1(b, "new_fix"), 1.0) << "the reopened port is read at the same hit";
  EXPECT_DOUBLE_EQ(out1(b, "stamp"), 0.51);
  EXPECT_EQ(metric(b, "drivers.gnss.disconnects"), 1);
  EXPECT_EQ(metric(b, "drivers.gnss.reopens"), 1);
  EXPECT_EQ(metric(b, "drivers.gnss.reopen_failures"), 0);
  EXPECT_EQ(metric(b, "drivers.gnss.fixes"), 2);
  EXPECT_EQ(metric(b, "drivers.gnss.truncated"), 1) << "the cut sentence, dropped at the end of the file";
  EXPECT_EQ(metric(b, "drivers.gnss.no_checksum"), 0) << "the cut sentence was joined to the next line";
  EXPECT_EQ(metric(b, "drivers.gnss.bad_checksum"), 0);
  EXPECT_EQ(metric(b, "drivers.gnss.malformed"), 0);
  b.block().terminate();
}

TEST(NmeaGnssBlock, MissingDeviceAndBadParametersAreErrorsBeforeTickZero) {
  BlockHarness b("drivers.nmea_gnss", gnss_params("/dev/trellis-no-such-receiver"), opts(0.01));
  try {
    b.initialize();
    ADD_FAILURE() << "a missing port must be an error of initialize()";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/trellis-no-such-receiver"), std::string::npos) << e.what();
  }
  EXPECT_THROW(BlockHarness("drivers.nmea_gnss", gnss_params("/dev/null", ", baud: 12345"), opts(0.01)),
               GraphError);
  EXPECT_THROW(BlockHarness("drivers.nmea_gnss", "{device: '/dev/null', datum: [95, 0, 0]}", opts(0.01)),
               GraphError);
  EXPECT_THROW(BlockHarness("drivers.nmea_gnss", "{device: ''}", opts(0.01)), GraphError);
  BlockHarness continuous("drivers.nmea_gnss", gnss_params("/dev/null"), opts(0.0));
  EXPECT_THROW(continuous.check(), std::invalid_argument);
  BlockHarness warned("drivers.nmea_gnss", "{device: /dev/null}", opts(0.01));
  EXPECT_EQ(warned.declarations().warnings().size(), 1u) << "a datum left at (0, 0)";
}

// ---- IMU ---------------------------------------------------------------------------------------------------

std::vector<std::uint8_t> xsens_euler(double yaw_deg, std::uint32_t status = 3) {
  std::vector<std::uint8_t> p = {0x20, 0x30, 12};
  for (float a : {0.5f, -1.0f, static_cast<float>(yaw_deg)}) {
    std::uint32_t u;
    std::memcpy(&u, &a, 4);
    for (int s = 24; s >= 0; s -= 8) p.push_back(static_cast<std::uint8_t>(u >> s));
  }
  p.insert(p.end(),
           {0xE0, 0x20, 4, static_cast<std::uint8_t>(status >> 24), static_cast<std::uint8_t>(status >> 16),
            static_cast<std::uint8_t>(status >> 8), static_cast<std::uint8_t>(status)});
  std::vector<std::uint8_t> m(p.size() + 8);
  m.resize(drivers::xsens::build_message(drivers::xsens::kMidMtData2, p, m));
  return m;
}

TEST(ImuHeadingBlock, XsensThroughAPseudoTerminal) {
  Pty pty;
  if (!pty.ok())
    GTEST_SKIP() << "no pseudo-terminals here (posix_openpt failed); the pipe tests cover the parsing";
  BlockHarness b("drivers.imu_heading", "{device: '" + pty.slave + "', row_bearing: 17.5, mounting_yaw: 0.05}",
                 opts(0.005));
  b.check();
  b.initialize();
  pty.attach_probe();
  b.step(0.0, 0);
  EXPECT_EQ(out1(b, "valid"), 0.0);
  EXPECT_EQ(out1(b, "stale"), 1.0);
  // Two samples in one hit (the device runs at 200 Hz, the read may catch two): the newer wins.
  auto two = xsens_euler(72.5);
  const auto second = xsens_euler(82.5);
  two.insert(two.end(), second.begin(), second.end());
  pty.send(two);
  b.step(0.005, 1);
  EXPECT_EQ(out1(b, "new_sample"), 1.0);
  EXPECT_EQ(out1(b, "valid"), 1.0);
  EXPECT_NEAR(out1(b, "heading"), 10 * kDeg - 0.05, 1e-6);
  EXPECT_NEAR(out1(b, "yaw_enu"), 82.5 * kDeg, 1e-6);
  EXPECT_DOUBLE_EQ(out1(b, "stamp"), 0.005);
  // Corrupted bytes, then a good sample; a sample whose filter is not valid is not taken.
  auto bad = xsens_euler(0.0);
  bad[8] ^= 0x10;
  pty.send(bad);
  pty.send(xsens_euler(40.0, 1));
  b.step(0.010, 2);
  EXPECT_EQ(out1(b, "new_sample"), 0.0);
  EXPECT_EQ(out1(b, "valid"), 1.0) << "the earlier sample is held";
  EXPECT_EQ(out1(b, "rejected"), 1.0);
  pty.send(xsens_euler(72.5));
  b.step(0.015, 3);
  EXPECT_EQ(out1(b, "new_sample"), 1.0);
  EXPECT_NEAR(out1(b, "heading"), -0.05, 1e-6);
  b.step(0.065, 13);
  EXPECT_EQ(out1(b, "stale"), 0.0);
  b.step(0.070, 14);
  EXPECT_EQ(out1(b, "stale"), 1.0) << "older than 0.05 s";
  EXPECT_EQ(metric(b, "drivers.imu.filter_invalid"), 1);
  pty.hang_up();
  b.step(0.075, 15);
  EXPECT_EQ(out1(b, "link"), 0.0);
  EXPECT_EQ(metric(b, "drivers.imu.disconnects"), 1);
}

TEST(ImuHeadingBlock, NmeaHdtThroughAPipe) {
  Pipe pipe;
  BlockHarness b("drivers.imu_heading", "{device: '" + pipe.spec() + "', protocol: nmea_hdt, row_bearing: 90}",
                 opts(0.005));
  b.initialize();
  write_all(pipe.write_end, line("HCHDT,45.0,T") + "$HCHDT,4");
  b.step(0.0, 0);
  EXPECT_EQ(out1(b, "new_sample"), 1.0);
  EXPECT_NEAR(out1(b, "heading"), kPi / 4, 1e-12);              // rows east, bearing 45 = 45 deg left of them
  write_all(pipe.write_end, std::string("6.0,T*") + "00\r\n");  // the rest of a sentence, with a wrong checksum
  b.step(0.005, 1);
  EXPECT_EQ(out1(b, "new_sample"), 0.0);
  EXPECT_EQ(out1(b, "rejected"), 1.0);
}

// ---- evdev -------------------------------------------------------------------------------------------------

struct EventWriter {
  std::string path;
  int fd = -1;
  explicit EventWriter(const std::string& p) : path(p) { open(); }
  ~EventWriter() { close(); }
  void open() { fd = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC); }
  void close() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
  static input_event ev(int type, int code, int value) {
    input_event e{};
    e.type = static_cast<__u16>(type);
    e.code = static_cast<__u16>(code);
    e.value = value;
    return e;
  }
  void send(std::initializer_list<input_event> events) {
    for (const input_event& e : events) write_all(fd, &e, sizeof e);
  }
  void frame(std::initializer_list<input_event> events) {
    send(events);
    send({ev(EV_SYN, SYN_REPORT, 0)});
  }
};

constexpr const char* kPadRanges = "range_u: [-32768, 32767], range_r: [-32768, 32767]";

TEST(EvdevJoystickBlock, DeadmanDeadZonesEstopAndDisconnect) {
  TempDir dir;
  const std::string path = (dir.path / "event-pad").string();
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  EventWriter pad(path);
  ASSERT_GE(pad.fd, 0);
  BlockHarness b("drivers.evdev_joystick", "{device: '" + path + "', " + kPadRanges + ", reopen_interval: 0.05}",
                 opts(0.01));
  b.check();
  b.initialize();
  const std::vector<double> target = {0.47, 0.1};
  b.set_input("target", target);
  b.step(0.0, 0);
  EXPECT_EQ(out1(b, "link"), 1.0);
  EXPECT_EQ(out1(b, "valid"), 1.0);
  EXPECT_TRUE(std::isinf(out1(b, "age")));
  EXPECT_EQ(out1(b, "released"), 1.0);
  EXPECT_EQ(b.output("stick")[0], 0.47) << "released: the stick reads as the target, exactly";
  EXPECT_EQ(b.output("stick")[1], 0.1);
  // Full forward and half right, deadman not held yet: still the target.
  using E = EventWriter;
  pad.frame({E::ev(EV_ABS, ABS_Y, -32768), E::ev(EV_ABS, ABS_X, 16384)});
  b.step(0.01, 1);
  EXPECT_EQ(b.output("stick")[0], 0.47);
  EXPECT_EQ(out1(b, "age"), 0.0);
  EXPECT_NEAR(b.output("raw")[0], 1.0, 1e-12);
  EXPECT_NEAR(b.output("raw")[1], -((16384.5 / 32767.5) - 0.05) / 0.95, 1e-12);
  // Deadman held: the operator's axes.
  pad.frame({E::ev(EV_KEY, BTN_TL, 1)});
  b.step(0.02, 2);
  EXPECT_EQ(out1(b, "deadman"), 1.0);
  EXPECT_EQ(out1(b, "released"), 0.0);
  EXPECT_NEAR(b.output("stick")[0], 1.0, 1e-12);
  EXPECT_LT(b.output("stick")[1], -0.4);
  // Back near the centre, inside the dead zones: exactly 0 (a stop request to the blend).
  pad.frame({E::ev(EV_ABS, ABS_Y, 900), E::ev(EV_ABS, ABS_X, -1200)});
  b.step(0.03, 3);
  EXPECT_EQ(b.output("stick")[0], 0.0);
  EXPECT_EQ(b.output("stick")[1], 0.0);
  // A record split across two hits applies when complete (and the frame at its SYN_REPORT).
  const input_event half = E::ev(EV_ABS, ABS_Y, -16384);
  write_all(pad.fd, &half, 10);
  b.step(0.04, 4);
  EXPECT_EQ(b.output("stick")[0], 0.0);
  write_all(pad.fd, reinterpret_cast<const std::uint8_t*>(&half) + 10, sizeof half - 10);
  pad.send({E::ev(EV_SYN, SYN_REPORT, 0)});
  b.step(0.05, 5);
  EXPECT_NEAR(b.output("stick")[0], ((16383.5 / 32767.5) - 0.05) / 0.95, 1e-12);
  // Garbage records are rejected and counted.
  pad.send({E::ev(0x55, 3, 3), E::ev(EV_KEY, 0xFFF0, 1), E::ev(EV_ABS, 0x3FF, 1)});
  b.step(0.06, 6);
  EXPECT_EQ(out1(b, "rejected"), 3.0);
  EXPECT_EQ(out1(b, "deadman"), 1.0);
  // Deadman released: the target again, bit for bit.
  pad.frame({E::ev(EV_KEY, BTN_TL, 0)});
  b.step(0.07, 7);
  EXPECT_EQ(b.output("stick")[0], 0.47);
  EXPECT_EQ(b.output("stick")[1], 0.1);
  EXPECT_EQ(out1(b, "stop"), 0.0);
  // E-stop: stop, latched after the button is up, cleared by a fresh deadman press.
  pad.frame({E::ev(EV_KEY, BTN_EAST, 1)});
  b.step(0.08, 8);
  EXPECT_EQ(out1(b, "stop"), 1.0);
  EXPECT_EQ(b.output("buttons")[1], 1.0);
  EXPECT_EQ(b.output("buttons")[2], 1.0);
  pad.frame({E::ev(EV_KEY, BTN_EAST, 0)});
  b.step(0.09, 9);
  EXPECT_EQ(out1(b, "estop"), 1.0);
  pad.frame({E::ev(EV_KEY, BTN_TL, 1)});
  b.step(0.10, 10);
  EXPECT_EQ(out1(b, "estop"), 0.0);
  EXPECT_EQ(out1(b, "stop"), 0.0);
  // Unplugged (the writer closes: end of file): a lost link, the stick reads as the target.
  pad.close();
  b.step(0.11, 11);
  EXPECT_EQ(out1(b, "link"), 0.0);
  EXPECT_EQ(out1(b, "stale"), 1.0);
  EXPECT_NEAR(out1(b, "age"), 0.01, 1e-12);
  EXPECT_EQ(out1(b, "released"), 1.0);
  EXPECT_EQ(out1(b, "stop"), 0.0) << "on_loss: release";
  EXPECT_EQ(b.output("stick")[0], 0.47);
  // Plugged in again: reopened from the tick after reopen_interval; the deadman counts only once pressed again.
  pad.open();
  b.step(0.12, 12);
  EXPECT_EQ(out1(b, "link"), 0.0) << "not before reopen_interval";
  b.step(0.16, 16);
  EXPECT_EQ(out1(b, "link"), 1.0);
  EXPECT_EQ(out1(b, "released"), 1.0);
  pad.frame({E::ev(EV_KEY, BTN_TL, 1), E::ev(EV_ABS, ABS_Y, -32768)});
  b.step(0.17, 17);
  EXPECT_EQ(out1(b, "released"), 0.0);
  EXPECT_NEAR(b.output("stick")[0], 1.0, 1e-12);
  EXPECT_EQ(metric(b, "drivers.joystick.disconnects"), 1);
  EXPECT_EQ(metric(b, "drivers.joystick.reopens"), 1);
  EXPECT_EQ(metric(b, "drivers.joystick.rejected"), 3);
}

TEST(EvdevJoystickBlock, LossCanRequestAStopAndBadSetupsFailAtInitialize) {
  Pipe pipe;
  BlockHarness b("drivers.evdev_joystick", "{device: '" + pipe.spec() + "', " + kPadRanges + ", on_loss: stop}",
                 opts(0.01));
  b.initialize();
  b.set_input("target", {0.2, 0.0});
  b.step(0.0, 0);
  EXPECT_EQ(out1(b, "stop"), 0.0);
  pipe.close_writer();
  b.step(0.01, 1);
  EXPECT_EQ(out1(b, "link"), 0.0);
  EXPECT_EQ(out1(b, "stop"), 1.0);
  EXPECT_EQ(b.output("stick")[0], 0.2);
  // No range given and the descriptor is not an input device: the user must say.
  Pipe other;
  BlockHarness no_range("drivers.evdev_joystick", "{device: '" + other.spec() + "'}", opts(0.01));
  EXPECT_THROW(no_range.initialize(), std::runtime_error);
  BlockHarness missing("drivers.evdev_joystick", "{device: /dev/input/trellis-no-such-pad}", opts(0.01));
  EXPECT_THROW(missing.initialize(), std::runtime_error);
  EXPECT_THROW(BlockHarness("drivers.evdev_joystick", "{axis_u: 1, axis_r: 1}", opts(0.01)), GraphError);
  EXPECT_THROW(BlockHarness("drivers.evdev_joystick", "{estop_button: 310}", opts(0.01)), GraphError);
  EXPECT_THROW(BlockHarness("drivers.evdev_joystick", "{range_u: [5, 1]}", opts(0.01)), GraphError);
}

// ---- CAN ---------------------------------------------------------------------------------------------------

const char* kExampleMap = "io/drivers/maps/side_stick_example.yaml";

can_frame position_frame(canid_t id, int raw, int flags = 0) {
  can_frame f;
  std::memset(&f, 0, sizeof f);
  f.can_id = id;
  f.len = 4;
  f.data[0] = static_cast<__u8>(raw & 0xFF);
  f.data[1] = static_cast<__u8>((raw >> 8) & 0xFF);
  f.data[2] = static_cast<__u8>(flags);
  return f;
}

struct Bus {
  CanPair pair;
  Bus() { ::fcntl(pair.bus, F_SETFL, O_NONBLOCK); }
  void put(const can_frame& f) { write_all(pair.bus, &f, sizeof f); }
  void position(double pitch, double roll, int flags = 0) {
    put(position_frame(0x181, static_cast<int>(std::lround(pitch * 32767)), flags));
    put(position_frame(0x182, static_cast<int>(std::lround(-roll * 32767))));  // the map's roll scale is negative
  }
  // Every frame the driver sent since the last call.
  std::vector<can_frame> sent() {
    std::vector<can_frame> v;
    can_frame f;
    while (::read(pair.bus, &f, sizeof f) == static_cast<ssize_t>(sizeof f)) v.push_back(f);
    return v;
  }
};

std::string can_params(const Bus& bus, const std::string& map, const std::string& extra = "") {
  return "{interface: '" + bus.pair.spec() + "', message_map: '" + map + "', deadline: 0.05" + extra + "}";
}

TEST(CanSideStickBlock, PositionInTargetAndStiffnessOutThroughASocketPair) {
  Bus bus;
  BlockHarness b("drivers.can_side_stick", can_params(bus, kExampleMap), opts(0.01, {"enable"}));
  b.check();
  b.initialize();
  b.set_input("target", {0.47, -0.2});
  b.set_input("stiffness", {900, 700});
  b.step(0.0, 0);
  EXPECT_EQ(out1(b, "link"), 0.0) << "no frame yet";
  EXPECT_EQ(out1(b, "stale"), 1.0);
  EXPECT_EQ(b.output("stick")[0], 0.47);
  // The command frames went out: target and stiffness as the map packs them.
  auto sent = bus.sent();
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0].can_id, 0x201u);
  EXPECT_EQ(static_cast<std::int16_t>(sent[0].data[0] | (sent[0].data[1] << 8)), std::lround(0.47 * 32767));
  EXPECT_EQ(sent[0].data[2] | (sent[0].data[3] << 8), 900);
  EXPECT_EQ(sent[0].data[4], 1) << "enable";
  EXPECT_EQ(sent[1].can_id, 0x202u);
  EXPECT_EQ(static_cast<std::int16_t>(sent[1].data[0] | (sent[1].data[1] << 8)), std::lround(0.2 * 32767));
  EXPECT_EQ(sent[1].data[2] | (sent[1].data[3] << 8), 700);
  // The operator holds the stick back against the feedback.
  bus.position(0.1, -0.3);
  b.step(0.01, 1);
  EXPECT_EQ(out1(b, "link"), 1.0);
  EXPECT_EQ(out1(b, "released"), 0.0);
  EXPECT_NEAR(b.output("stick")[0], 0.1, 1e-4);
  EXPECT_NEAR(b.output("stick")[1], -0.3, 1e-4);
  EXPECT_EQ(bus.sent().size(), 2u) << "a command every hit";
  // Other nodes' frames and truncated frames: ignored / rejected, counted.
  bus.put(position_frame(0x700, 5));
  can_frame short_frame = position_frame(0x181, 100);
  short_frame.len = 2;
  bus.put(short_frame);
  const std::uint8_t stub[5] = {1, 2, 3, 4, 5};
  write_all(bus.pair.bus, stub, sizeof stub);  // not a whole struct can_frame
  bus.position(0.1, -0.3);
  b.step(0.02, 2);
  EXPECT_EQ(out1(b, "rejected"), 2.0);
  EXPECT_EQ(out1(b, "link"), 1.0);
  // The pitch frames stop (only roll comes): stale after the deadline; the stick reads as the target.
  for (int k = 3; k <= 8; ++k) {
    bus.put(position_frame(0x182, 0));
    b.step(0.01 * k, k);
  }
  EXPECT_EQ(out1(b, "stale"), 1.0);
  EXPECT_EQ(out1(b, "released"), 1.0);
  EXPECT_EQ(b.output("stick")[0], 0.47);
  bus.position(0.0, 0.0);
  b.step(0.09, 9);
  EXPECT_EQ(out1(b, "link"), 1.0);
  // Bus-off: the link is down at once; a restart brings it back.
  can_frame err;
  std::memset(&err, 0, sizeof err);
  err.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  err.len = CAN_ERR_DLC;
  bus.put(err);
  b.step(0.10, 10);
  EXPECT_EQ(out1(b, "bus_off"), 1.0);
  EXPECT_EQ(out1(b, "link"), 0.0);
  EXPECT_EQ(out1(b, "released"), 1.0);
  err.can_id = CAN_ERR_FLAG | CAN_ERR_RESTARTED;
  bus.put(err);
  bus.position(0.2, 0.0);
  b.step(0.11, 11);
  EXPECT_EQ(out1(b, "bus_off"), 0.0);
  EXPECT_EQ(out1(b, "link"), 1.0);
  EXPECT_EQ(out1(b, "error_frames"), 2.0);
  // A target that is not finite: the command goes out centred and disabled.
  bus.sent();
  b.set_input("target", {std::nan(""), 0.0});
  bus.position(0.2, 0.0);
  b.step(0.12, 12);
  sent = bus.sent();
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0].data[0] | sent[0].data[1], 0);
  EXPECT_EQ(sent[0].data[4], 0);
  // terminate() sends the target centred with enable = 0.
  b.set_input("target", {0.5, 0.5});
  b.block().terminate();
  sent = bus.sent();
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0].data[0] | sent[0].data[1], 0);
  EXPECT_EQ(sent[0].data[4], 0);
  EXPECT_EQ(metric(b, "drivers.side_stick.bus_off_events"), 1);
  EXPECT_EQ(metric(b, "drivers.side_stick.unknown_id"), 1);
  EXPECT_EQ(metric(b, "drivers.side_stick.final_frames_sent"), 2);
}

TEST(CanSideStickBlock, MappedDeadmanEstopAndFaultAndTheLostBus) {
  TempDir dir;
  const std::string map = dir.file("stick.yaml", R"(
description: test stick with a deadman and an e-stop on its grip
receive:
  - {id: 0x181, signals: {pitch: {byte: 0, scale: 3.0518509475997192e-05}, deadman: {byte: 2, bit: 0}, estop: {byte: 2, bit: 1}, fault: {byte: 2, bit: 7}}}
  - {id: 0x182, signals: {roll: {byte: 0, scale: -3.0518509475997192e-05}}}
)");
  Bus bus;
  BlockHarness b("drivers.can_side_stick", can_params(bus, map, ", on_loss: stop"),
                 opts(0.01, {"stiffness", "enable"}));
  b.initialize();
  b.set_input("target", {0.3, 0.0});
  bus.position(0.9, 0.0, 0x00);  // deadman up
  b.step(0.0, 0);
  EXPECT_EQ(out1(b, "link"), 1.0);
  EXPECT_EQ(out1(b, "released"), 1.0);
  EXPECT_EQ(b.output("stick")[0], 0.3);
  bus.position(0.9, 0.0, 0x01);  // deadman held
  b.step(0.01, 1);
  EXPECT_NEAR(b.output("stick")[0], 0.9, 1e-4);
  EXPECT_EQ(b.output("buttons")[0], 1.0);
  bus.position(0.9, 0.0, 0x03);  // e-stop
  b.step(0.02, 2);
  EXPECT_EQ(out1(b, "stop"), 1.0);
  bus.position(0.9, 0.0, 0x81);  // a drive fault: not a usable stick
  b.step(0.03, 3);
  EXPECT_EQ(out1(b, "link"), 0.0);
  EXPECT_EQ(out1(b, "stop"), 1.0) << "on_loss: stop";
  EXPECT_EQ(bus.sent().size(), 0u) << "this map sends nothing";
  // The bus end closes: end of file, a lost link that stays lost (inherited descriptor).
  bus.pair.close_bus();
  b.step(0.04, 4);
  b.step(2.0, 200);
  EXPECT_EQ(out1(b, "link"), 0.0);
  EXPECT_EQ(out1(b, "stop"), 1.0);
  EXPECT_EQ(metric(b, "drivers.side_stick.disconnects"), 1);
}

TEST(CanSideStickBlock, MapErrorsAreParameterErrors) {
  TempDir dir;
  const std::string bad = dir.file("bad.yaml", "receive:\n  - {id: 0x181, signals: {pitch: {byte: 0}}}\n");
  try {
    BlockHarness b("drivers.can_side_stick", "{message_map: '" + bad + "'}", opts(0.01));
    ADD_FAILURE() << "a map without roll must be refused";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("roll"), std::string::npos) << e.what();
  }
  BlockHarness none("drivers.can_side_stick", "{}", opts(0.01));
  EXPECT_THROW(none.check(), ParamError);
  // A real SocketCAN interface that does not exist: an error of initialize().
  BlockHarness missing("drivers.can_side_stick",
                       std::string("{interface: trellisnocan9, message_map: '") + kExampleMap + "'}", opts(0.01));
  EXPECT_THROW(missing.initialize(), std::runtime_error);
}

// The same read and write path on a real SocketCAN interface, when a virtual one exists (creating it needs root
// and the vcan module: `ip link add dev vcan0 type vcan && ip link set vcan0 up`); skipped otherwise.
TEST(CanSideStickBlock, RealSocketCanOnVcanWhenAvailable) {
  const char* name = std::getenv("TRELLIS_TEST_VCAN") != nullptr ? std::getenv("TRELLIS_TEST_VCAN") : "vcan0";
  if (::if_nametoindex(name) == 0) GTEST_SKIP() << "no " << name << " interface";
  drivers::OpenError e;
  const int stick_side = drivers::open_can(name, {}, e);
  if (stick_side < 0) GTEST_SKIP() << e.message(name);
  BlockHarness b("drivers.can_side_stick",
                 std::string("{interface: ") + name + ", message_map: '" + kExampleMap + "'}",
                 opts(0.01, {"stiffness", "enable"}));
  b.initialize();
  b.set_input("target", {0.25, 0.0});
  for (int k = 0; k < 5; ++k) {
    for (const can_frame& f : {position_frame(0x181, 6553), position_frame(0x182, 0)})
      ASSERT_EQ(::write(stick_side, &f, sizeof f), static_cast<ssize_t>(sizeof f));
    ::usleep(2000);
    b.step(0.01 * k, k);
  }
  EXPECT_EQ(out1(b, "link"), 1.0);
  EXPECT_NEAR(b.output("stick")[0], 0.2, 1e-4);
  can_frame cmd;
  int commands = 0;
  while (::read(stick_side, &cmd, sizeof cmd) == static_cast<ssize_t>(sizeof cmd))
    if (cmd.can_id == 0x201) ++commands;
  EXPECT_GE(commands, 4);
  ::close(stick_side);
}

}  // namespace
}  // namespace trellis
