// CAN message maps: signal layouts (byte order, signedness, scaling, flags), the YAML loader and its errors, frame
// decoding (truncated, out of range, unknown ids), error frames (bus-off, restart, no ack), the stick monitor's
// frame ages, and command encoding.

#include <gtest/gtest.h>
#include <linux/can/error.h>
#include <yaml-cpp/yaml.h>

#include <cstring>

#include "io/drivers/can_map.h"
#include "io/drivers/can_stick.h"

namespace trellis::drivers::can {
namespace {

const char* kExampleMap = "io/drivers/maps/side_stick_example.yaml";

can_frame frame(canid_t id, std::initializer_list<int> data) {
  can_frame f;
  std::memset(&f, 0, sizeof f);
  f.can_id = id;
  f.len = static_cast<__u8>(data.size());
  int i = 0;
  for (const int b : data) f.data[i++] = static_cast<__u8>(b);
  return f;
}

can_frame error_frame(canid_t classes, std::uint8_t ctrl = 0) {
  can_frame f = frame(CAN_ERR_FLAG | classes, {0, ctrl, 0, 0, 0, 0, 0, 0});
  return f;
}

TEST(CanMap, SignalByteOrderSignednessAndScaling) {
  const std::uint8_t d[8] = {0x34, 0x12, 0xFE, 0xFF, 0x80, 0x00, 0x00, 0x01};
  SignalLayout le{0, 2, -1, false, false, 1.0, 0.0};
  EXPECT_EQ(*decode(d, 8, le), 0x1234);
  SignalLayout be = le;
  be.big_endian = true;
  EXPECT_EQ(*decode(d, 8, be), 0x3412);
  SignalLayout s16{2, 2, -1, false, true, 1.0, 0.0};
  EXPECT_EQ(*decode(d, 8, s16), -2);
  SignalLayout u16 = s16;
  u16.is_signed = false;
  EXPECT_EQ(*decode(d, 8, u16), 65534);
  SignalLayout s8{4, 1, -1, false, true, 0.5, 10.0};
  EXPECT_EQ(*decode(d, 8, s8), -128 * 0.5 + 10.0);
  SignalLayout s32be{4, 4, -1, true, true, 1.0, 0.0};
  EXPECT_EQ(*decode(d, 8, s32be), static_cast<double>(static_cast<std::int32_t>(0x80000001u)));
  SignalLayout flag{7, 1, 0, false, false, 1.0, 0.0};
  EXPECT_EQ(*decode(d, 8, flag), 1.0);
  flag.bit = 1;
  EXPECT_EQ(*decode(d, 8, flag), 0.0);
  EXPECT_FALSE(decode(d, 3, s16)) << "the frame is too short for bytes 2..3";
  // Encoding rounds, clamps to the field, and reports it.
  std::uint8_t out[8] = {};
  SignalLayout pos{0, 2, -1, false, true, 1.0 / 32767.0, 0.0};
  EXPECT_TRUE(encode(0.6, pos, out));
  EXPECT_EQ(out[0] | (out[1] << 8), 19660);  // round(0.6 * 32767 = 19660.2)
  EXPECT_FALSE(encode(1.5, pos, out));
  EXPECT_NEAR(*decode(out, 8, pos), 1.0, 1e-12);
  EXPECT_FALSE(encode(-3.0, pos, out));
  EXPECT_NEAR(*decode(out, 8, pos), -32768.0 / 32767.0, 1e-12);
  EXPECT_FALSE(encode(std::nan(""), pos, out));
  EXPECT_EQ(*decode(out, 8, pos), 0.0);
  SignalLayout big{2, 3, -1, true, false, 1.0, 0.0};
  EXPECT_TRUE(encode(0x123456, big, out));
  EXPECT_EQ(out[2], 0x12);
  EXPECT_EQ(out[3], 0x34);
  EXPECT_EQ(out[4], 0x56);
  SignalLayout bit3{6, 1, 3, false, false, 1.0, 0.0};
  out[6] = 0xF0;
  encode(1.0, bit3, out);
  EXPECT_EQ(out[6], 0xF8);
  encode(0.0, bit3, out);
  EXPECT_EQ(out[6], 0xF0);
}

TEST(CanMap, LoadsTheExampleMap) {
  const MessageMap m = load_message_map(kExampleMap);
  ASSERT_EQ(m.receive.size(), 2u);
  ASSERT_EQ(m.send.size(), 2u);
  EXPECT_EQ(m.receive[0].id, 0x181u);
  EXPECT_EQ(m.receive[0].min_dlc, 4);
  EXPECT_TRUE(m.has(RxSignal::pitch));
  EXPECT_TRUE(m.has(RxSignal::roll));
  EXPECT_TRUE(m.has(RxSignal::fault));
  EXPECT_FALSE(m.has(RxSignal::deadman));
  EXPECT_TRUE(m.has(TxSignal::pitch_target));
  EXPECT_TRUE(m.has(TxSignal::roll_stiffness));
  EXPECT_EQ(m.send[0].constants.size(), 1u);
}

std::string error_of(const std::string& yaml) {
  try {
    (void)parse_message_map(YAML::Load(yaml), "map.yaml");
  } catch (const MapError& e) {
    return e.what();
  }
  return "";
}

TEST(CanMap, ReportsMistakesWithTheirPosition) {
  const std::string rx = "receive:\n  - {id: 0x181, signals: {pitch: {byte: 0}, roll: {byte: 2}}}\n";
  EXPECT_EQ(error_of(rx), "");
  EXPECT_NE(error_of("receive: []").find("at least one"), std::string::npos);
  EXPECT_NE(error_of("receive:\n  - {id: 0x181, signals: {pitch: {byte: 0}}}\n").find("both 'pitch' and 'roll'"),
            std::string::npos);
  EXPECT_NE(error_of("receive:\n  - {id: 0x800, signals: {pitch: {byte: 0}, roll: {byte: 2}}}\n").find("11-bit"),
            std::string::npos);
  EXPECT_EQ(error_of("receive:\n  - {id: 0x800, extended: true, signals: {pitch: {byte: 0}, roll: {byte: 2}}}\n"),
            "");
  EXPECT_NE(
      error_of("receive:\n  - {id: 0x181, signals: {pitch: {byte: 7}, roll: {byte: 2}}}\n").find("do not fit"),
      std::string::npos);
  EXPECT_NE(error_of("receive:\n  - {id: 0x181, signals: {pitch: {byte: 0, endian: middle}, roll: {byte: 2}}}\n")
                .find("endian"),
            std::string::npos);
  EXPECT_NE(error_of("receive:\n  - {id: 0x181, signals: {pitch: {byte: 0, scale: 0}, roll: {byte: 2}}}\n")
                .find("must not be 0"),
            std::string::npos);
  EXPECT_NE(error_of("receive:\n  - {id: 0x181, signals: {yaw: {byte: 0}, roll: {byte: 2}}}\n")
                .find("unknown receive signal 'yaw'"),
            std::string::npos);
  EXPECT_NE(error_of("receive:\n  - {id: 0x181, signals: {pitch: {byte: 0, bits: 3}, roll: {byte: 2}}}\n")
                .find("unknown key 'bits'"),
            std::string::npos);
  EXPECT_NE(error_of("receive:\n  - {id: 0x181, min_dlc: 2, signals: {pitch: {byte: 0}, roll: {byte: 2}}}\n")
                .find("min_dlc"),
            std::string::npos);
  EXPECT_NE(error_of(rx + "  - {id: 0x181, signals: {deadman: {byte: 0, bit: 0}}}\n").find("id used twice"),
            std::string::npos);
  EXPECT_NE(
      error_of(rx + "send:\n  - {id: 0x201, dlc: 8, signals: {pitch_target: {byte: 0}, roll_target: {byte: 1}}}\n")
          .find("overlaps"),
      std::string::npos);
  EXPECT_NE(error_of(rx + "send:\n  - {id: 0x201, dlc: 2, signals: {pitch_target: {byte: 1}}}\n")
                .find("beyond the frame's dlc"),
            std::string::npos);
  EXPECT_NE(
      error_of(rx + "send:\n  - {id: 0x201, constants: [{byte: 0, size: 1, value: 300}]}\n").find("does not fit"),
      std::string::npos);
  EXPECT_NE(error_of(rx + "bogus: 1\n").find("unknown key 'bogus'"), std::string::npos);
  // The position: file:line:column.
  EXPECT_EQ(error_of("receive:\n  - {id: 0x181, signals: {pitch: {byte: 9}, roll: {byte: 2}}}\n")
                .rfind("map.yaml:2:", 0),
            0u);
}

TEST(CanMap, DecodesFramesAndRejectsBadOnes) {
  const MessageMap m = load_message_map(kExampleMap);
  StickReading r;
  int index = -1;
  // Pitch +16384 of 32767; roll raw -32767 reads +1 (the example's roll scale is negative: device right is r < 0).
  EXPECT_EQ(decode_frame(frame(0x181, {0x00, 0x40, 0x00, 0x00}), m, 0.05, r, index), FrameVerdict::accepted);
  EXPECT_EQ(index, 0);
  EXPECT_NEAR(r.pitch, 16384.0 / 32767.0, 1e-12);
  EXPECT_EQ(decode_frame(frame(0x182, {0x01, 0x80, 0x00, 0x00}), m, 0.05, r, index), FrameVerdict::accepted);
  EXPECT_NEAR(r.roll, 1.0, 1e-12);
  EXPECT_FALSE(r.fault);
  EXPECT_EQ(decode_frame(frame(0x181, {0x00, 0x40, 0x80, 0x00}), m, 0.05, r, index), FrameVerdict::accepted);
  EXPECT_TRUE(r.fault);
  // Too short, an unknown id, an extended id that matches only in its low bits, a remote request.
  EXPECT_EQ(decode_frame(frame(0x181, {0x00, 0x40, 0x00}), m, 0.05, r, index), FrameVerdict::truncated);
  EXPECT_EQ(decode_frame(frame(0x123, {0, 0, 0, 0}), m, 0.05, r, index), FrameVerdict::unknown_id);
  EXPECT_EQ(decode_frame(frame(CAN_EFF_FLAG | 0x181, {0, 0, 0, 0}), m, 0.05, r, index), FrameVerdict::unknown_id);
  EXPECT_EQ(decode_frame(frame(CAN_RTR_FLAG | 0x181, {}), m, 0.05, r, index), FrameVerdict::remote);
  can_frame bad_len = frame(0x181, {0, 0, 0, 0});
  bad_len.len = 15;
  EXPECT_EQ(decode_frame(bad_len, m, 0.05, r, index), FrameVerdict::truncated);
  // Out of range: a layout whose full scale exceeds 1 + tolerance.
  MessageMap wide = parse_message_map(YAML::Load("receive:\n  - {id: 0x10, signals: {pitch: {byte: 0, scale: "
                                                 "0.0001}, roll: {byte: 2, scale: 0.0001}}}\n"),
                                      "m");
  StickReading w;
  EXPECT_EQ(decode_frame(frame(0x10, {0xA0, 0x28, 0, 0}), wide, 0.05, w, index),
            FrameVerdict::accepted);  // 10400 -> 1.04 -> 1
  EXPECT_EQ(w.pitch, 1.0);
  EXPECT_EQ(decode_frame(frame(0x10, {0x10, 0x27, 0xF0, 0xD8}), wide, 0.05, w, index),
            FrameVerdict::accepted);  // 1.0, -1.0
  EXPECT_EQ(decode_frame(frame(0x10, {0x30, 0x75, 0, 0}), wide, 0.05, w, index),
            FrameVerdict::out_of_range);  // 3.0
  EXPECT_EQ(w.pitch, 1.0) << "a rejected frame changes nothing";
  EXPECT_EQ(w.roll, -1.0);
  EXPECT_EQ(decode_frame(error_frame(CAN_ERR_BUSOFF), m, 0.05, r, index), FrameVerdict::error_frame);
}

TEST(CanMap, ErrorFrames) {
  BusErrors e;
  EXPECT_FALSE(decode_error_frame(frame(0x181, {}), e));
  ASSERT_TRUE(decode_error_frame(error_frame(CAN_ERR_BUSOFF), e));
  EXPECT_TRUE(e.bus_off);
  ASSERT_TRUE(decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE), e));
  EXPECT_TRUE(e.error_passive);
  EXPECT_FALSE(e.bus_off);
  ASSERT_TRUE(decode_error_frame(error_frame(CAN_ERR_ACK | CAN_ERR_TX_TIMEOUT), e));
  EXPECT_TRUE(e.no_ack);
  EXPECT_TRUE(e.tx_timeout);
  ASSERT_TRUE(decode_error_frame(error_frame(CAN_ERR_RESTARTED), e));
  EXPECT_TRUE(e.restarted);
  ASSERT_TRUE(decode_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW), e));
  EXPECT_TRUE(e.overflow);
}

TEST(CanStickMonitor, FrameAgesBusOffAndRecovery) {
  const MessageMap m = load_message_map(kExampleMap);
  StickMonitor mon(m, 0.05);
  EXPECT_FALSE(mon.fresh(0.0, 0.05));
  mon.on_frame(frame(0x181, {0, 0x40, 0, 0}), 0.00);
  EXPECT_FALSE(mon.fresh(0.0, 0.05)) << "the roll frame has not come yet";
  EXPECT_FALSE(mon.has_reading());
  mon.on_frame(frame(0x182, {0, 0, 0, 0}), 0.01);
  EXPECT_TRUE(mon.has_reading());
  EXPECT_TRUE(mon.fresh(0.02, 0.05));
  EXPECT_NEAR(mon.oldest_age(0.02), 0.02, 1e-12);
  // The pitch frame stops: stale once it is older than the deadline, though roll keeps coming.
  for (int k = 2; k <= 10; ++k) mon.on_frame(frame(0x182, {0, 0, 0, 0}), 0.01 * k);
  EXPECT_TRUE(mon.fresh(0.05, 0.05));
  EXPECT_FALSE(mon.fresh(0.06, 0.05));
  // Bus-off, then a restart; a good frame also ends it.
  mon.on_frame(error_frame(CAN_ERR_BUSOFF), 0.2);
  mon.on_frame(error_frame(CAN_ERR_BUSOFF), 0.21);
  EXPECT_TRUE(mon.bus_off());
  EXPECT_EQ(mon.counts().bus_off, 1u) << "one event, two frames";
  mon.on_frame(error_frame(CAN_ERR_RESTARTED), 0.3);
  EXPECT_FALSE(mon.bus_off());
  mon.on_frame(error_frame(CAN_ERR_BUSOFF), 0.4);
  mon.on_frame(frame(0x181, {0, 0, 0, 0}), 0.41);
  EXPECT_FALSE(mon.bus_off());
  EXPECT_EQ(mon.counts().error_frames, 4u);
  mon.on_frame(frame(0x181, {0, 0}), 0.42);
  mon.on_short_record();
  EXPECT_EQ(mon.rejected(), 2u);
  mon.reset();
  EXPECT_FALSE(mon.has_reading());
  EXPECT_FALSE(mon.fresh(0.42, 1.0));
}

TEST(CanMap, EncodesCommandFrames) {
  const MessageMap m = load_message_map(kExampleMap);
  CommandValues v;
  v.pitch_target = 0.6;
  v.roll_target = 0.25;
  v.pitch_stiffness = 1000;
  v.roll_stiffness = 800;
  v.enable = true;
  v.counter = 257;
  can_frame f;
  EXPECT_TRUE(encode_command(m.send[0], v, f));
  EXPECT_EQ(f.can_id, 0x201u);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.data[0] | (f.data[1] << 8), 19660);  // round(0.6 * 32767)
  EXPECT_EQ(f.data[2] | (f.data[3] << 8), 1000);
  EXPECT_EQ(f.data[4], 1);  // enable
  EXPECT_EQ(f.data[5], 1);  // counter 257 wraps to 1 in a byte
  EXPECT_EQ(f.data[7], 1);  // the constant
  EXPECT_TRUE(encode_command(m.send[1], v, f));
  EXPECT_EQ(static_cast<std::int16_t>(f.data[0] | (f.data[1] << 8)), -8192);  // negative roll scale
  EXPECT_EQ(f.data[2] | (f.data[3] << 8), 800);
  v.pitch_stiffness = 1e6;  // does not fit 16 bits: clamped and reported
  EXPECT_FALSE(encode_command(m.send[0], v, f));
  EXPECT_EQ(f.data[2] | (f.data[3] << 8), 65535);
}

}  // namespace
}  // namespace trellis::drivers::can
