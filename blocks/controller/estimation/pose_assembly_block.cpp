// estimation.pose_assembly: GNSS antenna position + IMU heading -> the pose the controller reads, with a stale
// flag (the paper's "simple custom ROS node", Sec. IV-F). Pure: the same block runs on the robot with the
// drivers' messages wired to its inputs.

#include <cmath>

#include "blocks/controller/estimation/pose_assembly.h"
#include "blocks/library/param_readers.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

class PoseAssemblyBlock final : public Block {
 public:
  PoseAssemblyBlock(const Params& p, Declarations& d)
      : lever_(param_readers::vector2(p, "lever_arm")),
        heading_offset_(p.real("heading_offset")),
        gnss_deadline_(p.real("gnss_deadline")),
        imu_deadline_(p.real("imu_deadline")),
        initial_pose_(p.vector("initial_pose")) {
    gnss_position_ = d.input("gnss_position", 2, "GNSS antenna position [x, y] (m)");
    gnss_stamp_ = d.input("gnss_stamp", 1, "time of validity of gnss_position (s)");
    gnss_valid_ = d.optional_input("gnss_valid", 1, "non-zero when gnss_position is a fix; unconnected: always valid");
    heading_ = d.input("heading", 1, "IMU heading (rad)");
    imu_stamp_ = d.input("imu_stamp", 1, "time of validity of heading (s)");
    imu_valid_ = d.optional_input("imu_valid", 1, "non-zero when heading is a measurement; unconnected: always valid");
    pose_ = d.output("pose", 3, "[x (m), y (m), psi (rad, wrapped)] of the robot's reference point, from the held samples");
    stale_ = d.output("stale", 1, "1 when the GNSS or the IMU sample is older than its deadline (or missing), else 0");
    gnss_age_ = d.output("gnss_age", 1, "age of the held GNSS sample (s), +inf before the first");
    d.may_be_infinite(gnss_age_);
    imu_age_ = d.output("imu_age", 1, "age of the held IMU sample (s), +inf before the first");
    d.may_be_infinite(imu_age_);
    d.sample_time(SampleTime::periodic(Rational::make(1, 10)));
  }

  void initialize() override {
    gnss_ = imu_ = pending_gnss_ = pending_imu_ = {};
    antenna_ = pending_antenna_ = Eigen::Vector2d::Zero();
    heading_value_ = pending_heading_ = 0.0;
    out<3>(pose_) = Eigen::Map<const Eigen::Vector3d>(initial_pose_.data());
    out(stale_)[0] = 1.0;
    out(gnss_age_)[0] = out(imu_age_)[0] = laws::sample_age({}, 0.0);
  }

  void output(const Tick& tick) override {
    // 1. Take the new samples that are valid and not older than the held ones.
    const auto g = in<2>(gnss_position_);
    const bool g_valid = !connected(gnss_valid_) || in_scalar(gnss_valid_) != 0.0;
    const bool g_finite = std::isfinite(g[0]) && std::isfinite(g[1]);
    pending_gnss_ = gnss_;
    pending_antenna_ = antenna_;
    if (laws::accepts_sample(gnss_, g_valid, g_finite, in_scalar(gnss_stamp_))) {
      pending_gnss_ = {true, in_scalar(gnss_stamp_)};
      pending_antenna_ = g;
    }
    const double h = in_scalar(heading_);
    const bool h_valid = !connected(imu_valid_) || in_scalar(imu_valid_) != 0.0;
    pending_imu_ = imu_;
    pending_heading_ = heading_value_;
    if (laws::accepts_sample(imu_, h_valid, std::isfinite(h), in_scalar(imu_stamp_))) {
      pending_imu_ = {true, in_scalar(imu_stamp_)};
      pending_heading_ = h;
    }
    // 2. Ages and the staleness verdict.
    const double gnss_age = laws::sample_age(pending_gnss_, tick.t);
    const double imu_age = laws::sample_age(pending_imu_, tick.t);
    out(gnss_age_)[0] = gnss_age;
    out(imu_age_)[0] = imu_age;
    out(stale_)[0] = laws::pose_is_stale(gnss_age, gnss_deadline_, imu_age, imu_deadline_) ? 1.0 : 0.0;
    // 3. The pose from what is held (the initial pose until both sources have delivered once).
    if (pending_gnss_.has && pending_imu_.has) {
      const laws::Pose2 p = laws::assemble_pose(pending_antenna_, pending_heading_, heading_offset_, lever_);
      out<3>(pose_) = Eigen::Vector3d(p.x, p.y, p.psi);
    } else {
      out<3>(pose_) = Eigen::Map<const Eigen::Vector3d>(initial_pose_.data());
    }
  }

  void update(const Tick&) override {
    gnss_ = pending_gnss_;
    imu_ = pending_imu_;
    antenna_ = pending_antenna_;
    heading_value_ = pending_heading_;
  }

 private:
  Eigen::Vector2d lever_;
  double heading_offset_, gnss_deadline_, imu_deadline_;
  std::vector<double> initial_pose_;
  laws::HeldSource gnss_, imu_, pending_gnss_, pending_imu_;
  Eigen::Vector2d antenna_{0.0, 0.0}, pending_antenna_{0.0, 0.0};
  double heading_value_ = 0.0, pending_heading_ = 0.0;
  InputPort gnss_position_, gnss_stamp_, gnss_valid_, heading_, imu_stamp_, imu_valid_;
  OutputPort pose_, stale_, gnss_age_, imu_age_;
};

BlockType pose_assembly_type() {
  return {"estimation.pose_assembly",
          "GNSS position + IMU heading -> pose, with the antenna lever arm and a stale flag (Sec. IV-F).",
          "The paper's localisation node: it combines the two streams without filtering. At each sample hit "
          "(default 0.1 s, the node's 10 Hz) it keeps, per source, the last sample that is flagged valid, finite and "
          "not older than the held one (stamps may repeat: a source held between its own hits is fine). Then "
          "psi = wrap(heading + heading_offset) and (x, y) = antenna - R(psi) lever_arm. Staleness, explicitly: "
          "age = t - stamp of the held sample (+inf if none); a source is fresh when age <= its deadline; "
          "stale = 1 unless both are fresh. The pose always shows the last held samples (initial_pose until both "
          "sources have delivered once); what to do when stale (stop, hold, continue) is the graph's decision.",
          {param::vector("lever_arm", {0.0, 0.0}, "m",
                         "antenna position in the body frame [ahead, left] from the robot's reference point")
               .size(2),
           param::real("heading_offset", 0.0, "rad", "added to the IMU heading (mounting yaw of the IMU)")
               .in(Interval::closed(-3.14159, 3.14159)),
           param::real("gnss_deadline", 0.25, "s", "largest GNSS sample age that is not stale (2.5 periods at 10 Hz)")
               .in(Interval::above(0)),
           param::real("imu_deadline", 0.05, "s", "largest IMU sample age that is not stale (10 periods at 200 Hz)")
               .in(Interval::above(0)),
           param::vector("initial_pose", {0.0, 0.0, 0.0}, "m, m, rad", "pose output before both sources delivered")
               .size(3)},
          factory_of<PoseAssemblyBlock>()};
}

TRELLIS_REGISTER_BLOCK(pose_assembly_type());

}  // namespace
}  // namespace trellis
