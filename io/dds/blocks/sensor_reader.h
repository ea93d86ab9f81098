// The common part of the ROS 2 sensor reader blocks (dds.navsatfix_reader, dds.imu_reader, dds.odometry_reader,
// dds.tf_reader): the endpoint, every sample of a tick judged (Reader::take_each) with the newest valid one
// held, the header checks (frame, stamp, delay against ROS time or the /clock time), the status outputs of every
// DDS reader (valid, stale, age, rejected) and a `stamp` output in graph time, which is what
// estimation.pose_assembly judges its sources' ages by (like drivers.nmea_gnss and drivers.imu_heading).
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "io/dds/blocks/endpoints.h"
#include "io/dds/ros2/sensor_checks.h"
#include "io/dds/ros2/sim_clock.h"

namespace trellis::dds::ros2 {

// Batches of Reader::take_each per tick (each the reader's history depth + 1 samples): bounds one tick's work
// under a flood; what is left waits for the next tick or is dropped by the keep-last history.
inline constexpr int kTakeBatches = 4;

template <Message T>
class SensorReaderBlock : public blocks::HeldSampleReaderBlock {
 protected:
  // `sample` names the held value in port docs ("fix", "orientation").
  SensorReaderBlock(const Params& p, Declarations& d, const std::string& sample, const std::string& rejected_doc)
      : settings_(blocks::resolve_domain(p)),
        topic_(blocks::topic_of(p)),
        qos_(blocks::qos_of(p)),
        max_delay_(p.real("max_delay")),
        prefix_(blocks::metric_prefix(topic_)) {
    held_.deadline_s = p.real("deadline");
    declare_status_outputs(d, sample, rejected_doc);
    stamp_ = d.output("stamp", 1,
                      "graph time of the tick that took the held " + sample + " (s); NaN before the first "
                      "(estimation.pose_assembly's gnss_stamp / imu_stamp)");
    d.may_be_nan(stamp_);
  }

  // Judges one sample: calls offer() with its verdict (once per sample that concerns this block) and keeps the
  // values of an accepted one as the candidate.
  virtual void examine(const T& sample) = 0;
  // The candidate of the newest accepted sample becomes the held value.
  virtual void hold_candidate() = 0;
  // Writes the block's own outputs from the held value.
  virtual void write_values() = 0;

  // Counts the verdict; true when accepted (the caller then stores its candidate).
  bool offer(Verdict v) noexcept {
    if (!held_.arrive(v, now_mono_)) return false;
    took_valid_ = true;
    return true;
  }
  // The header: the frame id expected (empty: any; malformed otherwise), the stamp well-formed (and non-zero if
  // asked), and not older than max_delay against ROS time (the /clock time while dds.clock_reader runs).
  Verdict check_header(const msg::Header& h, const std::string& expected_frame, bool require_nonzero_stamp) const
      noexcept {
    if (!frame_matches(h.frame_id, expected_frame)) return Verdict::malformed;
    const Verdict s = check_stamp(h.stamp, require_nonzero_stamp);
    if (s != Verdict::accepted) return s;
    return check_delay(h.stamp);
  }
  Verdict check_delay(const msg::Time& stamp) const noexcept {
    return failsafe::check_delay(from_ros_time(stamp) * 1e-9, delay_reference_s_, max_delay_);
  }
  // Held samples that never age (a static transform): age 0 once one is held.
  void never_ages() noexcept { never_ages_ = true; }
  QosProfile& qos() noexcept { return qos_; }

  void initialize() override {
    reader_.open(settings_, topic_, qos_);
    write_all(failsafe::kInf);
  }

  void output(const Tick& tick) override {
    now_mono_ = blocks::monotonic_s();
    delay_reference_s_ = delay_reference_s(realtime_ns());
    took_valid_ = false;
    TakeAllInfo taken;
    if (reader_.is_open() &&
        !reader_.poll_each([this](const T& m, const dds_sample_info_t&) { examine(m); }, kTakeBatches, taken))
      ++transport_errors_;
    if (took_valid_) {
      hold_candidate();
      stamp_value_ = tick.t;
    }
    const double age = never_ages_ && held_.has ? 0.0 : held_.age(blocks::monotonic_s());
    write_all(age);
    held_.tick(!failsafe::is_fresh(age, held_.deadline_s), tick.t);
  }

  void report(MetricsReport& m) const override { held_.report(m, prefix_, transport_errors_); }

  const std::string& prefix() const noexcept { return prefix_; }

 private:
  void write_all(double age) {
    write_status_outputs(age);
    out(stamp_)[0] = stamp_value_;
    write_values();
  }

  blocks::DomainSettings settings_;
  std::string topic_;
  QosProfile qos_;
  double max_delay_;
  std::string prefix_;
  blocks::BlockReader<T> reader_;
  std::uint64_t transport_errors_ = 0;
  double now_mono_ = 0.0;
  double delay_reference_s_ = 0.0;
  bool took_valid_ = false;
  bool never_ages_ = false;
  double stamp_value_ = std::numeric_limits<double>::quiet_NaN();
  OutputPort stamp_;
};

// The parameters every sensor reader has: the endpoint's, deadline, max_delay.
inline std::vector<ParamSpec> sensor_reader_params(const std::string& topic, const std::string& qos,
                                                   const std::string& topic_doc, double deadline,
                                                   const std::string& deadline_doc) {
  std::vector<ParamSpec> params = blocks::endpoint_params(topic, qos, topic_doc);
  params.push_back(blocks::deadline_param(deadline, deadline_doc));
  params.push_back(blocks::max_delay_param());
  return params;
}

// A pose parameter (add_pose_params' frame_pose and initial_pose: x, y, psi) as a planar pose.
inline failsafe::PlanarPose pose_param(const Params& p, const char* name) {
  const std::vector<double>& v = p.vector(name);
  return {.x = v[0], .y = v[1], .psi = v[2]};
}

// The parameters of a reader whose sample is a pose (dds.odometry_reader, dds.tf_reader): where its frame lies
// in the orchard frame (frame_doc names that frame), the pose before the first sample, and the pose's checks.
inline void add_pose_params(std::vector<ParamSpec>& params, const std::string& frame_doc) {
  params.push_back(param::vector("frame_pose", {0.0, 0.0, 0.0}, "m, m, rad", frame_doc).size(3));
  params.push_back(param::vector("initial_pose", {0.0, 0.0, 0.0}, "m, m, rad", "pose output before the first sample")
                       .size(3));
  params.push_back(param::real("max_abs_xy", 1.0e4, "m", "|x| and |y| beyond this are out of range")
                       .in(Interval::above(0)));
  params.push_back(param::real("quaternion_tolerance", 0.1, "", "largest | |q| - 1 | accepted")
                       .in(Interval::closed(0, 1)));
}

}  // namespace trellis::dds::ros2
