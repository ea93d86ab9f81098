// dds.tf_reader: one transform from ROS 2's tf2_msgs/TFMessage (rt/tf, or rt/tf_static), parent_frame ->
// child_frame (e.g. map -> base_link), as the robot's planar pose in the orchard frame; the same outputs as
// dds.odometry_reader. Every message of the tick is examined (several nodes publish on /tf, each its own
// transforms); transforms of other frame pairs are ignored, those of the pair judged, rejected and counted.

#include <cmath>

#include "io/dds/blocks/sensor_reader.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

using ros2::pose_param;
using ros2::Verdict;

std::string frame_param(const Params& p, const char* name) {
  const std::string& f = p.text(name);
  if (f.empty() || f == "/") throw ParamError(name, "must name a frame (e.g. map, base_link)");
  return f;
}

class TfReaderBlock final : public ros2::SensorReaderBlock<msg::TFMessage> {
 public:
  TfReaderBlock(const Params& p, Declarations& d)
      : SensorReaderBlock(p, d, "transform",
                          "transforms of the frame pair rejected so far (non-finite, out of range, bad quaternion, "
                          "late), and messages with more than max_transforms transforms"),
        parent_(frame_param(p, "parent_frame")),
        child_(frame_param(p, "child_frame")),
        max_transforms_(static_cast<std::uint32_t>(p.integer("max_transforms"))),
        static_(p.boolean("static")),
        frame_pose_(pose_param(p, "frame_pose")),
        held_pose_(pose_param(p, "initial_pose")) {
    if (ros2::frame_matches(parent_, child_)) throw ParamError("child_frame", "must differ from parent_frame");
    limits_.max_abs_xy = p.real("max_abs_xy");
    limits_.quaternion_norm_tolerance = p.real("quaternion_tolerance");
    if (static_) {
      // tf2_ros's static broadcaster: reliable, transient local, keep last 1; a late reader still gets it.
      qos().with_reliability(Reliability::Reliable).with_durability(Durability::TransientLocal);
      never_ages();
    }
    pose_ = d.output("pose", 3, "[x (m), y (m), psi (rad, wrapped)] of child_frame in the orchard frame; "
                                "initial_pose before the first");
    position_ = d.output("position", 2, "[x, y] of pose (m): estimation.pose_assembly's gnss_position");
    heading_ = d.output("heading", 1, "psi of pose (rad): estimation.pose_assembly's heading");
  }

 private:
  void examine(const msg::TFMessage& m) override {
    if (m.transforms._length > max_transforms_) {
      offer(Verdict::malformed);
      return;
    }
    for (const msg::TransformStamped& t : seq_view(m.transforms)) {
      if (!ros2::frame_matches(t.header.frame_id, parent_) || !ros2::frame_matches(t.child_frame_id, child_))
        continue;
      Verdict v = ros2::check_stamp(t.header.stamp, false);
      // A static transform is valid whatever its age: its stamp is when it was published, not judged.
      if (v == Verdict::accepted && !static_) v = check_delay(t.header.stamp);
      failsafe::PlanarPose in_frame;
      if (v == Verdict::accepted) v = ros2::check_transform(t.transform, limits_, in_frame);
      if (offer(v)) candidate_ = ros2::compose_planar(frame_pose_, in_frame);
    }
  }
  void hold_candidate() override { held_pose_ = candidate_; }
  void write_values() override {
    out<3>(pose_) = Eigen::Vector3d(held_pose_.x, held_pose_.y, held_pose_.psi);
    out<2>(position_) = Eigen::Vector2d(held_pose_.x, held_pose_.y);
    out(heading_)[0] = held_pose_.psi;
  }

  std::string parent_, child_;
  std::uint32_t max_transforms_;
  bool static_;
  failsafe::PlanarPose frame_pose_;
  failsafe::PoseLimits limits_;
  failsafe::PlanarPose candidate_, held_pose_;
  OutputPort pose_, position_, heading_;
};

BlockType tf_reader_type() {
  std::vector<ParamSpec> params = ros2::sensor_reader_params(
      "tf", "default", "the transform tree (tf2_msgs/TFMessage; tf_static with static: true)", 0.3,
      "largest age of a valid transform before it is stale (ignored with static: true)");
  params.push_back(param::text("parent_frame", "map", "the transform's header.frame_id (e.g. map, odom)"));
  params.push_back(param::text("child_frame", "base_link", "the transform's child_frame_id (the robot)"));
  params.push_back(param::boolean("static", false,
                                  "a static transform (topic tf_static: reliable, transient local; never ages, "
                                  "its stamp is not judged)"));
  params.push_back(param::integer("max_transforms", 64, "messages with more transforms are rejected as malformed")
                       .in(Interval::closed(1, 4096)));
  ros2::add_pose_params(params, "the pose of parent_frame in the orchard frame (0: the same frame)");
  return {"dds.tf_reader",
          "One transform (parent_frame -> child_frame) of ROS 2's /tf as the planar pose in the orchard frame, "
          "with stamp, age, stale flag and rejections.",
          "Takes every message of the tick without blocking; in each, the transforms whose header.frame_id is "
          "parent_frame and child_frame_id is child_frame (a leading '/' ignored) are judged, the others ignored; "
          "the newest valid one is held. A transform of the pair is rejected (counted by kind as "
          "dds.<topic>.rejected_*) when its translation or rotation is not finite, |x| or |y| exceeds max_abs_xy, "
          "|z| exceeds 1000 m, the quaternion is zero or its norm is off 1 by more than quaternion_tolerance, "
          "nanosec >= 1e9, or (max_delay > 0, not static) its stamp is older than max_delay against ROS time; a "
          "message with more than max_transforms transforms is rejected whole (malformed). The pose is the child "
          "frame's origin and yaw in parent_frame (atan2(2(wz + xy), 1 - 2(y^2 + z^2)) of the normalised "
          "rotation), carried into the orchard frame by frame_pose. Only a direct transform is read: no chaining "
          "of map -> odom -> base_link (publish the composed transform, or read odometry).",
          std::move(params), factory_of<TfReaderBlock>()};
}

TRELLIS_REGISTER_BLOCK(tf_reader_type());

}  // namespace
}  // namespace trellis::dds::blocks
