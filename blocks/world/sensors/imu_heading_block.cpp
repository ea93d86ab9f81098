// sensors.imu_heading: the IMU's filtered heading at 200 Hz (Sec. IV-F, Xsens MTi-630), with white noise, a
// constant bias, outages, a valid flag and the time of validity.

#include <cmath>
#include <limits>
#include <vector>

#include "blocks/world/sensors/sensor_models.h"
#include "blocks/library/param_readers.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

class ImuHeadingBlock final : public Block {
 public:
  ImuHeadingBlock(const Params& p, Declarations& d)
      : noise_std_(p.real("noise_std")), bias_(p.real("bias")), outages_(param_readers::time_windows(p, "outages")) {
    pose_ = d.input("pose", 3, "true pose [x (m), y (m), psi (rad)]; only psi is read");
    heading_ = d.output("heading", 1, "measured heading (rad, wrapped to (-pi, pi]); the last one while invalid");
    valid_ = d.output("valid", 1, "1 when this output is a new measurement, else 0");
    stamp_ = d.output("stamp", 1, "time of validity of the heading (s); NaN before the first measurement");
    d.may_be_nan(stamp_);
    d.sample_time(SampleTime::periodic(Rational::make(1, 200)));
  }

  void initialize() override {
    held_ = pending_ = {};
    held_heading_ = pending_heading_ = 0.0;
    write(false);
  }

  void output(const Tick& tick) override {
    const double period = sample_period();
    const auto sample = static_cast<std::uint64_t>(period > 0.0 ? std::llround(tick.t / period) : tick.k);
    const double heading = laws::in_any_window(outages_, tick.t)
                               ? std::numeric_limits<double>::quiet_NaN()
                               : laws::imu_heading_measure(in<3>(pose_)[2], bias_, noise_std_, seed(), sample);
    const bool fresh = std::isfinite(heading);
    pending_ = held_;
    pending_heading_ = held_heading_;
    if (fresh) {
      pending_ = {true, tick.t};
      pending_heading_ = heading;
    }
    write(fresh);
  }

  void update(const Tick&) override {
    held_ = pending_;
    held_heading_ = pending_heading_;
  }

 private:
  void write(bool fresh) {
    out(heading_)[0] = pending_heading_;
    out(valid_)[0] = fresh ? 1.0 : 0.0;
    out(stamp_)[0] = pending_.has ? pending_.stamp : std::numeric_limits<double>::quiet_NaN();
  }

  double noise_std_, bias_;
  std::vector<laws::TimeWindow> outages_;
  laws::HeldSource held_, pending_;
  double held_heading_ = 0.0, pending_heading_ = 0.0;
  InputPort pose_;
  OutputPort heading_, valid_, stamp_;
};

BlockType imu_heading_type() {
  return {"sensors.imu_heading",
          "IMU heading at 200 Hz with white noise and a constant bias, wrapped to (-pi, pi].",
          "At each sample hit (default every 0.005 s, Sec. IV-F: 200 Hz from the IMU's internal filter) the output "
          "is wrap(psi + bias + n), n ~ N(0, noise_std^2) white, drawn from the block's seed with a counter-based "
          "generator (sample index round(t / period)). The default noise (0.002 rad, about 0.1 deg) is the "
          "sample-to-sample jitter of an industrial AHRS; the Xsens MTi-630's 1 deg RMS heading accuracy is mostly "
          "a slowly varying error, which `bias` models as a constant. Inside outages, or for a non-finite pose, "
          "valid is 0 and heading and stamp hold the last measurement. Windows are [t_start, t_end) in seconds.",
          {param::real("noise_std", 0.002, "rad", "white heading noise, standard deviation").in(Interval::at_least(0)),
           param::real("bias", 0.0, "rad", "constant heading error (e.g. magnetic or mounting)")
               .in(Interval::closed(-3.14159, 3.14159)),
           param::matrix("outages", Eigen::MatrixXd(0, 2), "s", "time windows without output, rows [t_start, t_end)")
               .columns_named({"t_start", "t_end"})},
          factory_of<ImuHeadingBlock>()};
}

TRELLIS_REGISTER_BLOCK(imu_heading_type());

}  // namespace
}  // namespace trellis
