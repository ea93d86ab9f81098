// The driver blocks allocate nothing in their hooks: every driver stepped with data flowing (sentences, Xbus
// messages, input events, CAN frames, garbage among them) and through a disconnection, with the C allocator
// interposed (tests/support/allocation_counter.h) and counted only around the hook calls. The byte streams are prepared before counting.

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/input.h>

#include <cstddef>
#include <cstring>

#include "io/drivers/xsens.h"
#include "runtime/block_harness.h"
#include "runtime/metrics.h"
#include "tests/drivers/driver_test_util.h"
#include "tests/support/allocation_counter.h"

namespace trellis {
namespace {

using driver_test::CanPair;
using driver_test::opts;
using driver_test::Pipe;
using driver_test::write_all;

template <class F>
long count(F&& f) {
  return testing::count_allocations(f);
}

TEST(DriverAllocations, TheCounterCounts) {
  EXPECT_GT(count([] { delete new std::vector<int>(100); }), 0);
}

TEST(DriverAllocations, HooksAllocateNothing) {
  Pipe gnss_pipe, imu_pipe, pad_pipe;
  CanPair can;
  BlockHarness gnss("drivers.nmea_gnss",
                    "{device: '" + gnss_pipe.spec() + "', datum: [46.38, 11.29, 262], min_quality: single}",
                    opts(0.01));
  BlockHarness imu("drivers.imu_heading", "{device: '" + imu_pipe.spec() + "'}", opts(0.01));
  BlockHarness pad("drivers.evdev_joystick",
                   "{device: '" + pad_pipe.spec() + "', range_u: [-32768, 32767], range_r: [-32768, 32767]}",
                   opts(0.01));
  BlockHarness stick("drivers.can_side_stick",
                     "{interface: '" + can.spec() + "', message_map: io/drivers/maps/side_stick_example.yaml}",
                     opts(0.01, {"stiffness", "enable"}));
  gnss.initialize();
  imu.initialize();
  pad.initialize();
  stick.initialize();
  pad.set_input("target", {0.3, 0.1});
  stick.set_input("target", {0.3, 0.1});

  // One tick's worth of input for each, prepared up front.
  const std::string nmea =
      driver_test::line("GNGGA,101530.00,4622.8000000,N,01117.4000000,E,4,24,0.60,214.8820,M,47.118,M,1.0,0000") +
      driver_test::line("GNVTG,17.50,T,,M,1.361,N,2.520,K,R") + "$GPGGA,garbage\x01\r\n" +
      driver_test::sentence("GPGGA,bad") + "*00\r\n";
  std::vector<std::uint8_t> p = {0x20, 0x30, 12, 0, 0, 0, 0, 0, 0, 0, 0, 0x42, 0x20, 0, 0};
  std::vector<std::uint8_t> xbus(p.size() + 8);
  xbus.resize(drivers::xsens::build_message(0x36, p, xbus));
  xbus.push_back(0x13);  // noise
  input_event events[4] = {};
  events[0].type = EV_ABS, events[0].code = ABS_Y, events[0].value = -20000;
  events[1].type = EV_KEY, events[1].code = BTN_TL, events[1].value = 1;
  events[2].type = 0x77;  // garbage
  events[3].type = EV_SYN, events[3].code = SYN_REPORT;
  can_frame frames[2];
  std::memset(frames, 0, sizeof frames);
  frames[0].can_id = 0x181, frames[0].len = 4, frames[0].data[1] = 0x20;
  frames[1].can_id = 0x182, frames[1].len = 4;
  std::vector<std::uint8_t> drained(4096);

  long n = 0;
  for (int k = 0; k < 2000; ++k) {
    const double t = 0.01 * k;
    write_all(gnss_pipe.write_end, nmea);
    write_all(imu_pipe.write_end, xbus);
    write_all(pad_pipe.write_end, events, sizeof events);
    if (k % 3 != 0) {                                    // and sometimes late: stale, released
      write_all(can.bus, &frames[0], sizeof frames[0]);  // one record per frame, as a CAN_RAW socket delivers them
      write_all(can.bus, &frames[1], sizeof frames[1]);
    }
    n += count([&] {
      gnss.step(t, k);
      imu.step(t, k);
      pad.step(t, k);
      stick.step(t, k);
    });
    while (::recv(can.bus, drained.data(), drained.size(), MSG_DONTWAIT) > 0) {
    }
  }
  EXPECT_EQ(n, 0) << "allocations in 2000 ticks of the four drivers";
  MetricsReport m;
  gnss.block().report(m);
  imu.block().report(m);
  pad.block().report(m);
  stick.block().report(m);
  auto metric = [&](const char* name) { return std::get<std::int64_t>(*m.find(name)); };
  EXPECT_EQ(metric("drivers.gnss.fixes"), 2000) << "the data flowed";
  EXPECT_EQ(metric("drivers.gnss.bad_checksum"), 2000);
  EXPECT_EQ(metric("drivers.imu.samples"), 2000);
  EXPECT_EQ(metric("drivers.joystick.rejected"), 2000);
  EXPECT_EQ(metric("drivers.side_stick.frames"), 2 * 1333);
  EXPECT_GT(metric("drivers.side_stick.sent"), 3000);
  // Disconnections and the reopen attempts allocate nothing either.
  gnss_pipe.close_writer();
  imu_pipe.close_writer();
  pad_pipe.close_writer();
  can.close_bus();
  n = count([&] {
    for (int k = 2000; k < 2500; ++k) {
      gnss.step(0.01 * k, k);
      imu.step(0.01 * k, k);
      pad.step(0.01 * k, k);
      stick.step(0.01 * k, k);
    }
  });
  EXPECT_EQ(n, 0) << "allocations after the devices went away";
  EXPECT_EQ(gnss.output("link")[0], 0.0);
  EXPECT_EQ(pad.output("link")[0], 0.0);
}

// Reopening a device by path (an open(2) of a missing path, from the tick) allocates nothing.
TEST(DriverAllocations, ReopenAttemptsAllocateNothing) {
  driver_test::Pty pty;
  if (!pty.ok())
    GTEST_SKIP() << "no pseudo-terminals here (posix_openpt failed); the pipe tests cover the parsing";
  BlockHarness gnss("drivers.nmea_gnss",
                    "{device: '" + pty.slave + "', datum: [46.38, 11.29, 262], reopen_interval: 0.01}",
                    opts(0.01));
  gnss.initialize();
  gnss.step(0.0, 0);
  pty.hang_up();
  const long n = count([&] {
    for (int k = 1; k < 300; ++k) gnss.step(0.01 * k, k);
  });
  EXPECT_EQ(n, 0);
  EXPECT_EQ(gnss.output("link")[0], 0.0);
}

}  // namespace
}  // namespace trellis
