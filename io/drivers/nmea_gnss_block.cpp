// drivers.nmea_gnss: an NMEA 0183 GNSS receiver on a serial port (the ArduSimple simpleRTK2B, u-blox ZED-F9P, of
// Sec. V; any receiver that sends GGA), standing in for the simulated sensors.gnss: the antenna position in the
// orchard frame (WGS-84 -> ECEF -> ENU at the datum -> rows), its time of validity and a valid flag, for
// estimation.pose_assembly's gnss_position / gnss_stamp / gnss_valid. The parsing and gating live in
// gnss_receiver.h, the geodesy in geodesy.h; this block reads the port without blocking.

#include <cmath>

#include "io/drivers/driver_support.h"
#include "io/drivers/gnss_receiver.h"
#include "io/drivers/serial_stream.h"
#include "runtime/registry.h"

namespace trellis::drivers {
namespace {

MinFixQuality min_quality_of(const std::string& s) {
  if (s == "rtk_fixed") return MinFixQuality::rtk_fixed;
  if (s == "rtk_float") return MinFixQuality::rtk_float;
  if (s == "dgps") return MinFixQuality::dgps;
  return MinFixQuality::single;
}

GnssConfig config_of(const Params& p) {
  const std::vector<double>& d = p.vector("datum");
  GnssConfig c;
  c.frame = geodesy::LocalFrame({d[0], d[1], d[2]}, p.real("row_bearing"));
  c.min_quality = min_quality_of(p.text("min_quality"));
  c.max_hdop = p.real("max_hdop");
  c.max_distance = p.real("max_distance");
  c.require_checksum = p.boolean("require_checksum");
  c.min_course_speed = p.real("min_course_speed");
  return c;
}

class NmeaGnssBlock final : public Block {
 public:
  NmeaGnssBlock(const Params& p, Declarations& d)
      : port_(device_of(p, "device"), p.integer("baud"), p.real("reopen_interval"), p.real("link_timeout")),
        deadline_(p.real("deadline")),
        prefix_(metric_prefix(p)),
        config_(config_of(p)),
        receiver_(config_) {
    if (!baud_constant(p.integer("baud")))
      throw ParamError("baud", "not a standard baud rate (4800, 9600, ..., 115200, ..., 921600)");
    const std::vector<double>& datum = p.vector("datum");
    if (std::abs(datum[0]) > 90.0)
      throw ParamError("datum", "latitude (first element) must lie in [-90, 90] degrees");
    if (std::abs(datum[1]) > 180.0)
      throw ParamError("datum", "longitude (second element) must lie in [-180, 180] degrees");
    if (datum[0] == 0.0 && datum[1] == 0.0)
      d.warn(
          "drivers.nmea_gnss: the datum is (0, 0): set it to the orchard's origin (lat, lon, ellipsoidal height); "
          "fixes farther than max_distance from it are rejected");
    position_ = d.output("position", 2,
                         "antenna position [x, y] in the orchard frame (m), of the last accepted fix; "
                         "[0, 0] before the first");
    stamp_ = d.output("stamp", 1,
                      "time of validity of position: graph time when its GGA was read (s); NaN before the first");
    d.may_be_nan(stamp_);
    valid_ = d.output("valid", 1,
                      "1 while position is an accepted fix (held between fixes; its age says how old), 0 before "
                      "the first (estimation.pose_assembly.gnss_valid)");
    new_fix_ = d.output("new_fix", 1, "1 on the hit that read a new accepted fix, else 0");
    quality_ = d.output("quality", 1,
                        "fix quality of the last GGA read (0 none, 1 single, 2 DGPS, 4 RTK fixed, 5 RTK float)");
    age_ = d.output("age", 1, "age of the held fix, t - stamp (s); +inf before the first");
    d.may_be_infinite(age_);
    stale_ = d.output("stale", 1, "1 when the held fix is older than `deadline` (or there is none)");
    link_out_ = d.output("link", 1, "1 while the port is open and bytes arrived within link_timeout");
    height_ = d.output("height", 1, "antenna height above the datum's tangent plane (m), of the held fix");
    course_ = d.output(
        "course", 1,
        "course over ground in the orchard frame (rad, RMC/VTG, while faster than min_course_speed; held)");
    d.may_be_nan(course_);
    speed_ = d.output("speed", 1, "speed over ground (m/s, RMC/VTG)");
    heading_ = d.output("heading", 1, "heading of a dual-antenna receiver (HDT) in the orchard frame (rad; held)");
    d.may_be_nan(heading_);
    heading_valid_ =
        d.output("heading_valid", 1, "1 once an HDT heading is held (as valid, for the pose assembly)");
    new_heading_ = d.output("new_heading", 1, "1 on the hit that read a new HDT heading");
    heading_stamp_ = d.output("heading_stamp", 1, "time of validity of heading (s); NaN before the first");
    d.may_be_nan(heading_stamp_);
    satellites_ = d.output("satellites", 1, "satellites in use (last GGA)");
    hdop_ = d.output("hdop", 1, "horizontal dilution of precision (last GGA; NaN when absent)");
    d.may_be_nan(hdop_);
    rejected_ =
        d.output("rejected", 1,
                 "sentences and lines rejected so far (checksum, malformed, out of range, truncated, overlong)");
    d.sample_time(SampleTime::periodic(Rational::make(1, 100)));
  }

  void check() const override { require_periodic(sample_period(), "drivers.nmea_gnss"); }

  void initialize() override {
    receiver_ = GnssReceiver(config_);
    port_.open_or_throw("drivers.nmea_gnss",
                        "is the receiver plugged in, and may this user open it? docs/deploy.md, Hardware drivers");
    last_fix_seq_ = last_heading_seq_ = 0;
    write_outputs(0.0, false, false);
  }

  void output(const Tick& tick) override {
    const double t = tick.t;
    port_.poll(
        t, [&](std::span<const std::uint8_t> bytes) { receiver_.feed(bytes, t); },
        [&] { receiver_.reset_stream(); });
    const bool new_fix = receiver_.fix_sequence() != last_fix_seq_;
    const bool new_heading = receiver_.heading_sequence() != last_heading_seq_;
    last_fix_seq_ = receiver_.fix_sequence();
    last_heading_seq_ = receiver_.heading_sequence();
    write_outputs(t, new_fix, new_heading);
    stale_time_.record(out(stale_)[0] != 0.0, t);
    link_time_.record(out(link_out_)[0] == 0.0, t);
  }

  void terminate() override { port_.close(); }

  void report(MetricsReport& m) const override {
    const GnssCounts& c = receiver_.counts();
    const auto& s = receiver_.stream_counts();
    auto n = [&](const char* what, std::uint64_t v) { m.set(prefix_ + what, static_cast<std::int64_t>(v)); };
    n("lines", s.lines);
    n("sentences", c.sentences);
    n("gga", c.gga);
    n("rmc", c.rmc);
    n("vtg", c.vtg);
    n("hdt", c.hdt);
    n("other_sentences", c.other);
    n("fixes", c.fixes);
    n("headings", c.headings);
    n("bad_checksum", c.bad_checksum);
    n("no_checksum", c.no_checksum);
    n("malformed", c.malformed);
    n("out_of_range", c.out_of_range);
    n("truncated", s.truncated);
    n("overlong", s.overlong);
    n("garbage_bytes", s.garbage_bytes);
    n("gated_quality", c.gated_quality);
    n("gated_hdop", c.gated_hdop);
    n("rejected", receiver_.rejected());
    stale_time_.report(m, prefix_, "stale");
    link_time_.report(m, prefix_, "link_lost");
    port_.report(m, prefix_);
  }

 private:
  void write_outputs(double t, bool new_fix, bool new_heading) {
    const bool has = receiver_.has_fix();
    const Eigen::Vector3d& p = receiver_.local();
    out<2>(position_) = Eigen::Vector2d(p.x(), p.y());
    out(height_)[0] = p.z();
    out(stamp_)[0] = has ? receiver_.fix_stamp() : kNaN;
    out(valid_)[0] = has ? 1.0 : 0.0;
    out(new_fix_)[0] = new_fix ? 1.0 : 0.0;
    out(quality_)[0] = receiver_.last_quality();
    const double age = has ? t - receiver_.fix_stamp() : kInf;
    out(age_)[0] = age;
    out(stale_)[0] = age <= deadline_ + 1e-9 ? 0.0 : 1.0;
    out(link_out_)[0] = port_.up(t) ? 1.0 : 0.0;
    out(course_)[0] = receiver_.has_course() ? receiver_.course() : kNaN;
    out(speed_)[0] = receiver_.speed();
    out(heading_)[0] = receiver_.has_heading() ? receiver_.heading() : kNaN;
    out(heading_valid_)[0] = receiver_.has_heading() ? 1.0 : 0.0;
    out(new_heading_)[0] = new_heading ? 1.0 : 0.0;
    out(heading_stamp_)[0] = receiver_.has_heading() ? receiver_.heading_stamp() : kNaN;
    out(satellites_)[0] = receiver_.satellites();
    out(hdop_)[0] = receiver_.hdop();
    out(rejected_)[0] = static_cast<double>(receiver_.rejected());
  }

  SerialStream port_;
  double deadline_;
  std::string prefix_;
  GnssConfig config_;
  GnssReceiver receiver_;
  std::uint64_t last_fix_seq_ = 0, last_heading_seq_ = 0;
  ConditionTime stale_time_, link_time_;
  OutputPort position_, stamp_, valid_, new_fix_, quality_, age_, stale_, link_out_, height_, course_, speed_,
      heading_, heading_valid_, new_heading_, heading_stamp_, satellites_, hdop_, rejected_;
};

BlockType nmea_gnss_type() {
  return {
      "drivers.nmea_gnss",
      "NMEA 0183 GNSS receiver on a serial port: GGA position in the orchard frame, fix gating, age, course, HDT.",
      "Reads the port at every hit without blocking (termios raw 8N1 at `baud`; a FIFO or file is read as it is; "
      "fd:N uses an open descriptor) and cuts the bytes into sentences (partial lines wait for the next hit; "
      "bytes outside sentences, a sentence cut by a new '$', lines over 256 characters are counted and dropped). "
      "Each sentence must have a good checksum (require_checksum). GGA gives the position: accepted when its "
      "quality reaches min_quality (RTK fixed > RTK float > DGPS/PPS > single; 0 no fix, 6 estimated, 7 manual "
      "and "
      "8 simulation never), its HDOP is within max_hdop (when > 0), and it lies within max_distance of the datum. "
      "The geodetic position (ellipsoidal height = GGA altitude + geoid separation) becomes ECEF, then ENU on the "
      "WGS-84 tangent plane at `datum`, then the orchard frame: X along the rows (row_bearing, degrees clockwise "
      "from true north), Y to the left, Z up. An accepted fix sets position, height, stamp (graph time of the "
      "hit that read it) and new_fix = 1 for that hit; between fixes they hold, and valid stays 1 (the position "
      "is a fix; a consumer slower than this block, such as the 10 Hz pose assembly, would miss a one-hit flag), "
      "so the outputs wire straight into estimation.pose_assembly (gnss_position, gnss_stamp, gnss_valid), which "
      "takes the held fix again at each of its hits and judges it by its stamp. age = t - stamp; stale when "
      "age > deadline. RMC (status A) and VTG (mode not N) give speed and course over ground, HDT a dual-antenna "
      "heading (bearings become orchard-frame headings). A read error or end of file (an unplugged USB "
      "receiver, a hung-up pty) is a lost link: the port is closed and reopened every reopen_interval from the "
      "tick; a port that stays silent for link_timeout reads link = 0 as well. A port missing at start is an "
      "error of initialize(). Metrics drivers.<metrics_name>.*: sentence and fix counts, every rejection by "
      "reason, gating, stale and link-lost time, disconnects and reopens.",
      {param::text("device", "/dev/ttyACM0",
                   "serial port of the receiver (the simpleRTK2B's USB is a CDC-ACM port), or fd:N"),
       param::integer("baud", 115200, "baud rate (ignored by USB CDC-ACM ports, needed for UART adapters)")
           .in(Interval::closed(1200, 921600)),
       param::vector("datum", {0.0, 0.0, 0.0}, "deg, deg, m",
                     "origin of the orchard frame: [latitude, longitude, ellipsoidal height] (WGS-84)")
           .size(3),
       param::real("row_bearing", 90.0, "deg",
                   "direction of the orchard's +X axis (along the rows) as a bearing, clockwise from true north "
                   "(90: rows run east)")
           .in(Interval::closed(-360, 360)),
       param::choice("min_quality", "rtk_float", {"rtk_fixed", "rtk_float", "dgps", "single"},
                     "lowest GGA fix quality that counts as a fix (rtk_fixed: 2 cm; rtk_float: decimetres; "
                     "dgps/single: metres, unsafe between tree rows)"),
       param::real("max_hdop", 0.0, "", "fixes with a larger HDOP are gated (0: no HDOP gate)")
           .in(Interval::at_least(0)),
       param::real("max_distance", 10000.0, "m", "fixes farther from the datum are rejected as out of range")
           .in(Interval::above(0)),
       param::boolean("require_checksum", true, "reject sentences without a *hh checksum"),
       param::real("deadline", 0.25, "s", "largest fix age that is not stale (2.5 periods at 10 Hz)")
           .in(Interval::above(0)),
       param::real("link_timeout", 1.0, "s", "silence after which the port counts as lost (0: never)")
           .in(Interval::at_least(0)),
       param::real("min_course_speed", 0.2, "m/s", "course over ground is used only above this speed")
           .in(Interval::at_least(0)),
       reopen_param(), metrics_name_param("gnss")},
      factory_of<NmeaGnssBlock>()};
}

TRELLIS_REGISTER_BLOCK(nmea_gnss_type());

}  // namespace
}  // namespace trellis::drivers
