// drivers.imu_heading: the IMU's heading from a serial port (the Xsens MTi-630 of Sec. V in its MT binary
// protocol, MTData2 with a quaternion or Euler angles; or any device sending NMEA $--HDT), standing in for the
// simulated sensors.imu_heading: heading in the orchard frame, its time of validity and a valid flag, for
// estimation.pose_assembly's heading / imu_stamp / imu_valid. Decoding in heading_decoder.h.

#include <cmath>
#include <numbers>

#include "io/drivers/driver_support.h"
#include "io/drivers/geodesy.h"
#include "io/drivers/heading_decoder.h"
#include "io/drivers/serial_stream.h"
#include "runtime/registry.h"

namespace trellis::drivers {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

HeadingConfig config_of(const Params& p) {
  HeadingConfig c;
  c.protocol = p.text("protocol") == "nmea_hdt" ? HeadingProtocol::nmea_hdt : HeadingProtocol::xsens_mt;
  c.theta_rows = geodesy::LocalFrame({}, p.real("row_bearing")).theta();
  c.declination = p.real("declination") * kDeg;
  c.mounting_yaw = p.real("mounting_yaw");
  c.require_filter_valid = p.boolean("require_filter_valid");
  c.require_checksum = true;
  return c;
}

class ImuHeadingBlock final : public Block {
 public:
  ImuHeadingBlock(const Params& p, Declarations& d)
      : port_(device_of(p, "device"), p.integer("baud"), p.real("reopen_interval"), p.real("link_timeout")),
        deadline_(p.real("deadline")),
        prefix_(metric_prefix(p)),
        config_(config_of(p)),
        decoder_(config_) {
    if (!baud_constant(p.integer("baud")))
      throw ParamError("baud", "not a standard baud rate (4800, 9600, ..., 115200, ..., 921600)");
    heading_ = d.output("heading", 1,
                        "robot heading in the orchard frame (rad, wrapped to (-pi, pi]) of the last "
                        "accepted sample; 0 before the first");
    valid_ =
        d.output("valid", 1,
                 "1 while heading is an accepted sample (held between samples; its age says how old), 0 before "
                 "the first (estimation.pose_assembly.imu_valid)");
    new_sample_ = d.output("new_sample", 1, "1 on the hit that read a new accepted sample, else 0");
    stamp_ = d.output("stamp", 1,
                      "time of validity of heading: graph time of the hit that read it (s); NaN before the first");
    d.may_be_nan(stamp_);
    age_ = d.output("age", 1, "t - stamp (s); +inf before the first");
    d.may_be_infinite(age_);
    stale_ = d.output("stale", 1, "1 when the held sample is older than `deadline` (or there is none)");
    link_out_ = d.output("link", 1, "1 while the port is open and bytes arrived within link_timeout");
    yaw_enu_ = d.output("yaw_enu", 1, "the device's yaw as reported, counter-clockwise from east (rad; held)");
    rejected_ =
        d.output("rejected", 1, "messages rejected so far (checksum, malformed, no orientation, fixed point)");
    d.sample_time(SampleTime::periodic(Rational::make(1, 200)));
  }

  void check() const override { require_periodic(sample_period(), "drivers.imu_heading"); }

  void initialize() override {
    decoder_ = HeadingDecoder(config_);
    port_.open_or_throw("drivers.imu_heading",
                        "is the IMU plugged in, and may this user open it? docs/deploy.md, Hardware drivers");
    last_seq_ = 0;
    write_outputs(0.0, false);
  }

  void output(const Tick& tick) override {
    const double t = tick.t;
    port_.poll(
        t, [&](std::span<const std::uint8_t> bytes) { decoder_.feed(bytes, t); },
        [&] { decoder_.reset_stream(); });
    const bool fresh = decoder_.sequence() != last_seq_;
    last_seq_ = decoder_.sequence();
    write_outputs(t, fresh);
    stale_time_.record(out(stale_)[0] != 0.0, t);
    link_time_.record(out(link_out_)[0] == 0.0, t);
  }

  void terminate() override { port_.close(); }

  void report(MetricsReport& m) const override {
    const HeadingCounts& c = decoder_.counts();
    auto n = [&](const char* what, std::uint64_t v) { m.set(prefix_ + what, static_cast<std::int64_t>(v)); };
    n("samples", c.samples);
    n("bad_checksum", c.bad_checksum);
    n("malformed", c.malformed);
    n("no_orientation", c.no_orientation);
    n("filter_invalid", c.filter_invalid);
    n("unsupported_format", c.unsupported_format);
    n("other_messages", c.other_messages);
    n("device_errors", c.device_errors);
    n("garbage_bytes", decoder_.garbage_bytes());
    n("rejected", decoder_.rejected());
    stale_time_.report(m, prefix_, "stale");
    link_time_.report(m, prefix_, "link_lost");
    port_.report(m, prefix_);
  }

 private:
  void write_outputs(double t, bool fresh) {
    const bool has = decoder_.has_heading();
    out(heading_)[0] = decoder_.heading();
    out(valid_)[0] = has ? 1.0 : 0.0;
    out(new_sample_)[0] = fresh ? 1.0 : 0.0;
    out(stamp_)[0] = has ? decoder_.stamp() : kNaN;
    const double age = has ? t - decoder_.stamp() : kInf;
    out(age_)[0] = age;
    out(stale_)[0] = age <= deadline_ + 1e-9 ? 0.0 : 1.0;
    out(link_out_)[0] = port_.up(t) ? 1.0 : 0.0;
    out(yaw_enu_)[0] = decoder_.yaw_enu();
    out(rejected_)[0] = static_cast<double>(decoder_.rejected());
  }

  SerialStream port_;
  double deadline_;
  std::string prefix_;
  HeadingConfig config_;
  HeadingDecoder decoder_;
  std::uint64_t last_seq_ = 0;
  ConditionTime stale_time_, link_time_;
  OutputPort heading_, valid_, new_sample_, stamp_, age_, stale_, link_out_, yaw_enu_, rejected_;
};

BlockType imu_heading_type() {
  return {
      "drivers.imu_heading",
      "IMU heading from a serial port (Xsens MT binary MTData2, or NMEA HDT) in the orchard frame, with stamp.",
      "Reads the port at every hit without blocking (default 0.005 s, the MTi-630's 200 Hz; termios raw 8N1; "
      "fd:N uses an open descriptor). protocol xsens_mt: Xbus messages (0xFA 0xFF MID LEN data checksum; bad "
      "checksums are counted and the stream resynchronises at the next preamble), MTData2 (MID 0x36) with a "
      "Quaternion (0x201x) or EulerAngles (0x203x) packet in float32 or float64, ENU, NED or NWU; yaw from the "
      "quaternion (ZYX, atan2(2(q0q3 + q1q2), q0^2 + q1^2 - q2^2 - q3^2)), else from the Euler yaw. With "
      "require_filter_valid, a sample whose StatusWord (0xE020) lacks FilterValid (bit 1) is rejected. Configure "
      "the device (MT Manager) to output Quaternion or EulerAngles as Float32 and the StatusWord. protocol "
      "nmea_hdt: $--HDT,<deg>,T (true heading, clockwise from north), checksum required. The heading in the "
      "orchard frame is psi = wrap(yaw_enu - declination - theta_rows - mounting_yaw), theta_rows = 90 deg - "
      "row_bearing (the ENU angle of +X, the same row_bearing as drivers.nmea_gnss). Outputs hold between "
      "samples; "
      "new_sample = 1 on the hit that read a new one, valid = 1 once there is one (for the pose assembly, which "
      "judges the held sample by its stamp); stamp is the graph time of that hit. A read error or end of file "
      "is a lost link (reopened every reopen_interval); silence for link_timeout reads link = 0. A port missing "
      "at "
      "start is an error of initialize(). Set estimation.pose_assembly's heading_offset to 0 when mounting_yaw is "
      "set here (or the other way round), not both.",
      {param::text("device", "/dev/ttyUSB0",
                   "serial port of the IMU (the Xsens USB cable is a USB-serial port), or fd:N"),
       param::integer("baud", 115200, "baud rate (MTi-600 default 115200)").in(Interval::closed(1200, 921600)),
       param::choice("protocol", "xsens_mt", {"xsens_mt", "nmea_hdt"},
                     "xsens_mt: Xsens MT binary (MTData2); nmea_hdt: NMEA $--HDT true heading"),
       param::real(
           "row_bearing", 90.0, "deg",
           "direction of the orchard's +X axis as a bearing, clockwise from true north (as drivers.nmea_gnss)")
           .in(Interval::closed(-360, 360)),
       param::real("declination", 0.0, "deg",
                   "magnetic declination, east positive, when the device's yaw is referenced to magnetic north "
                   "(an AHRS with a magnetometer); 0 when it reports true north")
           .in(Interval::closed(-180, 180)),
       param::real("mounting_yaw", 0.0, "rad",
                   "yaw of the IMU's x axis relative to the robot's x axis, counter-clockwise")
           .in(Interval::closed(-3.14159266, 3.14159266)),
       param::boolean("require_filter_valid", true,
                      "xsens_mt: reject samples whose status word says the filter is not valid"),
       param::real("deadline", 0.05, "s", "largest sample age that is not stale (10 periods at 200 Hz)")
           .in(Interval::above(0)),
       param::real("link_timeout", 0.5, "s", "silence after which the port counts as lost (0: never)")
           .in(Interval::at_least(0)),
       reopen_param(), metrics_name_param("imu")},
      factory_of<ImuHeadingBlock>()};
}

TRELLIS_REGISTER_BLOCK(imu_heading_type());

}  // namespace
}  // namespace trellis::drivers
