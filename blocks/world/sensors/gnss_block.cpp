// sensors.gnss: the RTK GNSS receiver (Sec. IV-F, V-A): antenna position at 10 Hz with 20 mm noise, optional
// latency, outages and RTK-float periods, a fix quality, a valid flag, the time of validity and its age.

#include <cmath>
#include <limits>
#include <vector>

#include "blocks/world/sensors/sensor_models.h"
#include "blocks/library/param_readers.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

using laws::FixQuality;

struct Epoch {
  Eigen::Vector2d position{0.0, 0.0};
  FixQuality quality = FixQuality::none;
  double stamp = 0.0;
};

class GnssBlock final : public Block {
 public:
  GnssBlock(const Params& p, Declarations& d)
      : noise_{p.real("noise_std"), p.real("float_noise_std")},
        latency_(p.real("latency")),
        lever_(param_readers::vector2(p, "lever_arm")),
        outages_(param_readers::time_windows(p, "outages")),
        float_windows_(param_readers::time_windows(p, "float_windows")) {
    pose_ = d.input("pose", 3, "true pose of the robot's reference point [x (m), y (m), psi (rad)]",
                    latency_ > 0.0 ? Feedthrough::None : Feedthrough::Direct);
    position_ = d.output("position", 2, "measured antenna position [x, y] (m); the last fix while there is none");
    quality_ = d.output("quality", 1, "fix quality of this output (NMEA GGA: 4 RTK fixed, 5 RTK float, 0 no fix)");
    valid_ = d.output("valid", 1, "1 when this output is a new fix (quality 4 or 5), else 0");
    stamp_ = d.output("stamp", 1, "time of validity of the position (s); NaN before the first fix");
    d.may_be_nan(stamp_);
    age_ = d.output("age", 1, "time since the position's time of validity (s); +inf before the first fix");
    d.may_be_infinite(age_);
    d.sample_time(SampleTime::periodic(Rational::make(1, 10)));
  }

  void initialize() override {
    const double period = sample_period();
    delay_ = 0;
    if (latency_ > 0.0) {
      delay_ = period > 0.0 ? std::max<long long>(1, std::llround(latency_ / period)) : 1;
    }
    ring_.assign(static_cast<std::size_t>(delay_), Epoch{});
    head_ = count_ = 0;
    held_ = pending_ = {};
    held_position_ = pending_position_ = Eigen::Vector2d::Zero();
    write(Epoch{}, 0.0, /*fresh=*/false);
  }

  void output(const Tick& tick) override {
    Epoch e;
    if (delay_ == 0) {
      e = measure(tick);
    } else if (count_ == delay_) {
      e = ring_[head_];
    }
    const bool fresh = e.quality != FixQuality::none;
    pending_ = held_;
    pending_position_ = held_position_;
    if (fresh) {
      pending_ = {true, e.stamp};
      pending_position_ = e.position;
    }
    write(e, tick.t, fresh);
  }

  void update(const Tick& tick) override {
    held_ = pending_;
    held_position_ = pending_position_;
    if (delay_ > 0) {
      const Epoch e = measure(tick);
      if (count_ < delay_) {
        ring_[static_cast<std::size_t>((head_ + count_) % delay_)] = e;
        ++count_;
      } else {
        ring_[static_cast<std::size_t>(head_)] = e;
        head_ = (head_ + 1) % delay_;
      }
    }
  }

 private:
  // The receiver's epoch at this tick (time of validity = tick time).
  Epoch measure(const Tick& tick) const {
    const double period = sample_period();
    const auto epoch = static_cast<std::uint64_t>(period > 0.0 ? std::llround(tick.t / period) : tick.k);
    FixQuality q = FixQuality::rtk_fixed;
    if (laws::in_any_window(outages_, tick.t)) {
      q = FixQuality::none;
    } else if (laws::in_any_window(float_windows_, tick.t)) {
      q = FixQuality::rtk_float;
    }
    const auto p = in<3>(pose_);
    const laws::GnssFix fix = laws::gnss_measure({p[0], p[1], p[2]}, lever_, q, noise_, seed(), epoch, held_position_);
    return {fix.position, fix.quality, tick.t};
  }

  void write(const Epoch& e, double t, bool fresh) {
    out(position_) = pending_position_;
    out(quality_)[0] = fresh ? static_cast<double>(static_cast<int>(e.quality)) : 0.0;
    out(valid_)[0] = fresh ? 1.0 : 0.0;
    out(stamp_)[0] = pending_.has ? pending_.stamp : std::numeric_limits<double>::quiet_NaN();
    out(age_)[0] = laws::sample_age(pending_, t);
  }

  laws::GnssNoise noise_;
  double latency_;
  Eigen::Vector2d lever_;
  std::vector<laws::TimeWindow> outages_, float_windows_;
  long long delay_ = 0;
  std::vector<Epoch> ring_;
  long long head_ = 0, count_ = 0;
  laws::HeldSource held_, pending_;
  Eigen::Vector2d held_position_{0.0, 0.0}, pending_position_{0.0, 0.0};
  InputPort pose_;
  OutputPort position_, quality_, valid_, stamp_, age_;
};

BlockType gnss_type() {
  return {"sensors.gnss",
          "RTK GNSS receiver: antenna position at 10 Hz with 20 mm noise, latency, outages, fix quality and age.",
          "At each sample hit (default every 0.1 s, Sec. IV-F: 10 Hz) the receiver takes an epoch of the true pose: "
          "the antenna position p + R(psi) lever_arm plus independent Gaussian noise on x and y (std noise_std, "
          "0.02 m for the 20 mm RTK accuracy of Sec. IV-F; float_noise_std inside float_windows, quality 5). "
          "The noise is white, drawn from the block's seed with a counter-based generator (noise sample = epoch "
          "index round(t / period)), so runs are bit-identical for one seed. With latency > 0 the output at a hit is "
          "the epoch taken round(latency / period) hits earlier (at least one; the input is then not direct "
          "feedthrough), and stamp says when it was valid. Inside outages (and before the first delayed epoch "
          "arrives, and when the pose is not finite) there is no fix: quality 0, valid 0, the position and stamp "
          "hold the last fix and age grows. age = t - stamp. Windows are [t_start, t_end) in seconds.",
          {param::real("noise_std", 0.02, "m", "noise standard deviation per horizontal axis with RTK fixed")
               .in(Interval::at_least(0)),
           param::real("float_noise_std", 0.1, "m", "noise standard deviation per axis inside float_windows")
               .in(Interval::at_least(0)),
           param::real("latency", 0.0, "s", "time from an epoch to its output; rounded to whole sample periods")
               .in(Interval::closed(0, 10)),
           param::vector("lever_arm", {0.0, 0.0}, "m",
                         "antenna position in the body frame [ahead, left] from the robot's reference point")
               .size(2),
           param::matrix("outages", Eigen::MatrixXd(0, 2), "s", "time windows without a fix, rows [t_start, t_end)")
               .columns_named({"t_start", "t_end"}),
           param::matrix("float_windows", Eigen::MatrixXd(0, 2), "s",
                         "time windows with an RTK float fix (noise float_noise_std), rows [t_start, t_end)")
               .columns_named({"t_start", "t_end"})},
          factory_of<GnssBlock>()};
}

TRELLIS_REGISTER_BLOCK(gnss_type());

}  // namespace
}  // namespace trellis
