// dds.pose_writer: a pose [x, y, psi] as geometry_msgs/PoseStamped (rt/pose) or nav_msgs/Odometry: the simulated
// robot's localisation output (graphs/deploy/sim_robot.yaml), or any pose estimate a graph computes.

#include <algorithm>
#include <cmath>
#include <cstring>

#include "io/dds/blocks/endpoints.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

class PoseWriterBlock final : public Block {
 public:
  PoseWriterBlock(const Params& p, Declarations& d)
      : settings_(resolve_domain(p)),
        topic_(topic_of(p)),
        qos_(qos_of(p)),
        odometry_(p.text("message") == "odometry"),
        frame_id_(p.text("frame_id")),
        child_frame_id_(p.text("child_frame_id")),
        prefix_(metric_prefix(topic_)) {
    pose_ = d.input("pose", 3, "[x (m), y (m), psi (rad)]");
    stale_ = d.optional_input("stale", 1, "publish only while zero (e.g. pose.stale of estimation.pose_assembly); "
                                             "unconnected: always");
    sent_ = d.output("sent", 1, "1 when this hit published");
  }

  void initialize() override {
    if (odometry_)
      odom_writer_.open(settings_, topic_, qos_);
    else
      writer_.open(settings_, topic_, qos_);
    out(sent_)[0] = 0.0;
  }

  void output(const Tick&) override {
    const auto p = in<3>(pose_);
    const bool valid = !connected(stale_) || in_scalar(stale_) == 0.0;
    if (!valid || !std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      if (valid) ++skipped_;
      out(sent_)[0] = 0.0;
      return;
    }
    msg::Pose pose{};
    pose.position.x = p[0];
    pose.position.y = p[1];
    pose.orientation.z = std::sin(0.5 * p[2]);
    pose.orientation.w = std::cos(0.5 * p[2]);
    bool ok;
    if (odometry_) {
      msg::Odometry& o = odom_;
      stamp_header(o.header, frame_id_);
      set_frame_id_into(o.child_frame_id, sizeof o.child_frame_id, child_frame_id_);
      o.pose.pose = pose;
      ok = odom_writer_.write(o);
    } else {
      msg::PoseStamped s{};
      stamp_header(s.header, frame_id_);
      s.pose = pose;
      ok = writer_.write(s);
    }
    out(sent_)[0] = ok ? 1.0 : 0.0;
  }

  void report(MetricsReport& m) const override {
    m.set(prefix_ + "written",
          static_cast<std::int64_t>(odometry_ ? odom_writer_.stats().written : writer_.stats().written));
    m.set(prefix_ + "skipped_non_finite", static_cast<std::int64_t>(skipped_));
  }

 private:
  static void set_frame_id_into(char* dst, std::size_t cap, const std::string& s) {
    const std::size_t n = std::min(s.size(), cap - 1);
    std::memcpy(dst, s.data(), n);
    dst[n] = '\0';
  }

  DomainSettings settings_;
  std::string topic_;
  QosProfile qos_;
  bool odometry_;
  std::string frame_id_, child_frame_id_;
  std::string prefix_;
  BlockWriter<msg::PoseStamped> writer_;
  BlockWriter<msg::Odometry> odom_writer_;
  msg::Odometry odom_{};
  std::uint64_t skipped_ = 0;
  InputPort pose_, stale_;
  OutputPort sent_;
};

BlockType pose_writer_type() {
  std::vector<ParamSpec> params = endpoint_params("pose", "default", "the robot's pose");
  params.push_back(param::choice("message", "pose_stamped", {"pose_stamped", "odometry"}, "PoseStamped or Odometry"));
  params.push_back(param::text("frame_id", "map", "header.frame_id"));
  params.push_back(param::text("child_frame_id", "base_link", "Odometry.child_frame_id"));
  return {"dds.pose_writer",
          "A pose [x, y, psi] as PoseStamped (rt/pose) or Odometry over DDS.",
          "Each hit (while `stale` is zero) publishes position (x, y, 0) and the yaw quaternion (0, 0, "
          "sin(psi/2), cos(psi/2)), stamped with the ROS time. A non-finite pose is not sent (counted).",
          std::move(params), factory_of<PoseWriterBlock>()};
}

TRELLIS_REGISTER_BLOCK(pose_writer_type());

}  // namespace
}  // namespace trellis::dds::blocks
