// dds.pose_reader: the robot's pose from localisation (geometry_msgs/PoseStamped on rt/pose, or nav_msgs/Odometry),
// standing in for the simulated estimation.pose_assembly block named `pose`: same outputs pose [x, y, psi] and stale.
// Yaw from the quaternion. Non-finite, out-of-range and malformed messages are rejected and counted; the last
// valid pose is held and ages until its deadline makes it stale.

#include <cmath>

#include "io/dds/blocks/endpoints.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

class PoseReaderBlock final : public HeldSampleReaderBlock {
 public:
  PoseReaderBlock(const Params& p, Declarations& d)
      : settings_(resolve_domain(p)),
        topic_(topic_of(p)),
        qos_(qos_of(p)),
        odometry_(p.text("message") == "odometry"),
        max_delay_(p.real("max_delay")),
        initial_(p.vector("initial_pose")),
        prefix_(metric_prefix(topic_)) {
    limits_.max_abs_xy = p.real("max_abs_xy");
    limits_.quaternion_norm_tolerance = p.real("quaternion_tolerance");
    held_.deadline_s = p.real("deadline");
    pose_ = d.output("pose", 3, "[x (m), y (m), psi (rad)] of the last valid sample; initial_pose before the first");
    declare_status_outputs(d, "sample", "messages rejected so far (non-finite, out of range, malformed, late)");
  }

  void initialize() override {
    if (odometry_)
      odom_reader_.open(settings_, topic_, qos_);
    else
      pose_reader_.open(settings_, topic_, qos_);
    value_ = {initial_[0], initial_[1], initial_[2]};
    write_outputs(failsafe::kInf);
  }

  void output(const Tick& tick) override {
    TakeInfo info;
    if (odometry_) {
      if (odom_reader_.poll(odom_, info)) accept(odom_.header, odom_.pose.pose, info);
    } else {
      if (pose_reader_.poll(pose_msg_, info)) accept(pose_msg_.header, pose_msg_.pose, info);
    }
    const double now = monotonic_s();
    const double age = held_.age(now);
    write_outputs(age);
    held_.tick(!held_.fresh(now), tick.t);
  }

  void report(MetricsReport& m) const override {
    held_.report(m, prefix_, odometry_ ? odom_reader_.errors() : pose_reader_.errors());
  }

 private:
  void accept(const msg::Header& header, const msg::Pose& pose, const TakeInfo& info) {
    failsafe::PlanarPose candidate;
    failsafe::Verdict v =
        failsafe::check_pose(pose.position.x, pose.position.y, pose.position.z, pose.orientation.x,
                             pose.orientation.y, pose.orientation.z, pose.orientation.w, limits_, candidate);
    if (v == failsafe::Verdict::accepted)
      v = failsafe::check_delay(stamp_seconds(header), 1e-9 * static_cast<double>(ros_now_ns()), max_delay_);
    if (held_.arrive(v, seconds_of(info.received))) value_ = candidate;
  }

  void write_outputs(double age) {
    write_status_outputs(age);
    out<3>(pose_) = Eigen::Vector3d(value_.x, value_.y, value_.psi);
  }

  DomainSettings settings_;
  std::string topic_;
  QosProfile qos_;
  bool odometry_;
  double max_delay_;
  std::vector<double> initial_;
  std::string prefix_;
  failsafe::PoseLimits limits_;
  failsafe::PlanarPose value_;
  BlockReader<msg::PoseStamped> pose_reader_;
  BlockReader<msg::Odometry> odom_reader_;
  msg::PoseStamped pose_msg_{};
  msg::Odometry odom_{};
  OutputPort pose_;
};

BlockType pose_reader_type() {
  std::vector<ParamSpec> params = endpoint_params("pose", "sensor_data", "the robot's pose in the map frame");
  params.push_back(param::choice("message", "pose_stamped", {"pose_stamped", "odometry"},
                                 "geometry_msgs/PoseStamped, or nav_msgs/Odometry (pose.pose is read)"));
  params.push_back(deadline_param(0.3, "largest age of a valid pose before it is stale (the robot stops)"));
  params.push_back(max_delay_param());
  params.push_back(param::vector("initial_pose", {0.0, 0.0, 0.0}, "m, m, rad", "pose output before the first sample")
                       .size(3));
  params.push_back(param::real("max_abs_xy", 1.0e4, "m", "|x| and |y| beyond this are out of range")
                       .in(Interval::above(0)));
  params.push_back(param::real("quaternion_tolerance", 0.1, "", "largest | |q| - 1 | accepted")
                       .in(Interval::closed(0, 1)));
  return {"dds.pose_reader",
          "The robot's pose from DDS (PoseStamped or Odometry on rt/pose), with age, stale flag and rejections.",
          "Takes the newest sample at each hit without blocking. A sample is rejected (counted, the last valid pose "
          "held) when any of position or orientation is not finite, |x| or |y| exceeds max_abs_xy, |z| exceeds "
          "1000 m, the quaternion is zero (malformed) or its norm is off 1 by more than quaternion_tolerance, or "
          "(max_delay > 0) its header stamp is older than max_delay. psi = atan2(2(wz + xy), 1 - 2(y^2 + z^2)) of "
          "the normalised quaternion. age = monotonic time since the last valid sample was taken (the one place a "
          "block reads the wall clock); stale = age > deadline. Wire stale into dds.cmd_vel_writer's stop input to "
          "stop the robot on a stale pose. Counts go to metrics.json as dds.<topic>.*.",
          std::move(params), factory_of<PoseReaderBlock>()};
}

TRELLIS_REGISTER_BLOCK(pose_reader_type());

}  // namespace
}  // namespace trellis::dds::blocks
