// dds.odometry_reader: a ROS 2 localisation's nav_msgs/Odometry (e.g. robot_localization's
// rt/odometry/filtered) as the robot's planar pose in the orchard frame. Its outputs feed the controller directly
// (pose, like dds.pose_reader) or estimation.pose_assembly (position, heading, stamp, valid, like the GNSS and
// IMU drivers). Every sample is judged (frames, finite pose and twist, unit quaternion, covariance shapes, stamp);
// rejected ones are counted and the last valid pose is held.

#include <cmath>

#include "io/dds/blocks/sensor_reader.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

using ros2::pose_param;
using ros2::Verdict;

class OdometryReaderBlock final : public ros2::SensorReaderBlock<msg::Odometry> {
 public:
  OdometryReaderBlock(const Params& p, Declarations& d)
      : SensorReaderBlock(p, d, "pose",
                          "messages rejected so far (non-finite, out of range, bad quaternion, bad covariance, "
                          "wrong frame, late)"),
        frame_id_(p.text("frame_id")),
        child_frame_id_(p.text("child_frame_id")),
        frame_pose_(pose_param(p, "frame_pose")),
        held_pose_(pose_param(p, "initial_pose")) {
    limits_.max_abs_xy = p.real("max_abs_xy");
    limits_.quaternion_norm_tolerance = p.real("quaternion_tolerance");
    pose_ = d.output("pose", 3, "[x (m), y (m), psi (rad, wrapped)] in the orchard frame of the held sample; "
                                "initial_pose before the first");
    position_ = d.output("position", 2, "[x, y] of pose (m): estimation.pose_assembly's gnss_position");
    heading_ = d.output("heading", 1, "psi of pose (rad): estimation.pose_assembly's heading");
    twist_ = d.output("twist", 2, "[u (m/s), r (rad/s)]: twist.linear.x and twist.angular.z of the held sample "
                                  "(child frame)");
  }

 private:
  void examine(const msg::Odometry& m) override {
    Verdict v = check_header(m.header, frame_id_, /*require_nonzero_stamp=*/false);
    if (v == Verdict::accepted && !ros2::frame_matches(m.child_frame_id, child_frame_id_)) v = Verdict::malformed;
    failsafe::PlanarPose in_frame;
    if (v == Verdict::accepted) v = ros2::check_odometry(m, limits_, in_frame);
    if (!offer(v)) return;
    candidate_ = ros2::compose_planar(frame_pose_, in_frame);
    candidate_twist_ = {m.twist.twist.linear.x, m.twist.twist.angular.z};
  }
  void hold_candidate() override {
    held_pose_ = candidate_;
    held_twist_ = candidate_twist_;
  }
  void write_values() override {
    out<3>(pose_) = Eigen::Vector3d(held_pose_.x, held_pose_.y, held_pose_.psi);
    out<2>(position_) = Eigen::Vector2d(held_pose_.x, held_pose_.y);
    out(heading_)[0] = held_pose_.psi;
    out<2>(twist_) = held_twist_;
  }

  std::string frame_id_, child_frame_id_;
  failsafe::PlanarPose frame_pose_;
  failsafe::PoseLimits limits_;
  failsafe::PlanarPose candidate_, held_pose_;
  Eigen::Vector2d candidate_twist_ = Eigen::Vector2d::Zero(), held_twist_ = Eigen::Vector2d::Zero();
  OutputPort pose_, position_, heading_, twist_;
};

BlockType odometry_reader_type() {
  std::vector<ParamSpec> params = ros2::sensor_reader_params(
      "odometry/filtered", "default", "the localisation's estimate (nav_msgs/Odometry)", 0.3,
      "largest age of a valid pose before it is stale (the robot stops)");
  params.push_back(param::text("frame_id", "", "expected header.frame_id (e.g. map, odom); empty: any"));
  params.push_back(param::text("child_frame_id", "", "expected child_frame_id (e.g. base_link); empty: any"));
  ros2::add_pose_params(params, "the pose of header.frame_id in the orchard frame (0: the same frame)");
  return {"dds.odometry_reader",
          "A ROS 2 nav_msgs/Odometry (rt/odometry/filtered) as the planar pose in the orchard frame, with stamp, "
          "age, stale flag and rejections.",
          "Takes every sample of the tick without blocking and holds the newest valid one. A sample is rejected "
          "(counted by kind as dds.<topic>.rejected_*) when header.frame_id or child_frame_id differs from the "
          "expected one (malformed); position or orientation is not finite, |x| or |y| exceeds max_abs_xy, |z| "
          "exceeds 1000 m, the quaternion is zero or its norm is off 1 by more than quaternion_tolerance; a twist "
          "component is not finite; either 6 x 6 covariance has a non-finite element (non_finite), a negative "
          "variance, is not symmetric or not positive semi-definite by its 2 x 2 minors (malformed); nanosec >= "
          "1e9; or (max_delay > 0) the stamp is older than max_delay against ROS time. psi = atan2(2(wz + xy), 1 - "
          "2(y^2 + z^2)) of the normalised quaternion; the pose is then carried into the orchard frame by "
          "frame_pose (x = x0 + R(psi0) [x_F, y_F], psi = wrap(psi0 + psi_F)).",
          std::move(params), factory_of<OdometryReaderBlock>()};
}

TRELLIS_REGISTER_BLOCK(odometry_reader_type());

}  // namespace
}  // namespace trellis::dds::blocks
