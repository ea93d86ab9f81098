// dds.joy_writer: the operator station's stick as sensor_msgs/Joy (rt/joy): axes[axis_u] = sign_u u_joy,
// axes[axis_r] = sign_r r_joy, buttons from an optional input. The defaults are ROS joy's with teleop_twist_joy
// (axes[1] forward, axes[0] yaw, +1 = forward and left), which dds.remote_stick reads by default.

#include <algorithm>
#include <cmath>

#include "io/dds/blocks/endpoints.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

class JoyWriterBlock final : public Block {
 public:
  JoyWriterBlock(const Params& p, Declarations& d)
      : settings_(resolve_domain(p)),
        topic_(topic_of(p)),
        qos_(qos_of(p)),
        n_axes_(static_cast<int>(p.integer("axes"))),
        axis_u_(static_cast<int>(p.integer("axis_u"))),
        axis_r_(static_cast<int>(p.integer("axis_r"))),
        sign_u_(p.real("sign_u")),
        sign_r_(p.real("sign_r")),
        frame_id_(p.text("frame_id")),
        prefix_(metric_prefix(topic_)) {
    if (axis_u_ >= n_axes_ || axis_r_ >= n_axes_) throw ParamError("axes", "axis_u and axis_r must be < axes");
    if (axis_u_ == axis_r_) throw ParamError("axis_r", "axis_u and axis_r must be different axes");
    for (const char* s : {"sign_u", "sign_r"})
      if (std::abs(p.real(s)) != 1.0) throw ParamError(s, "a sign is +1 or -1");
    stick_ = d.input("stick", 2, "stick position [u_joy, r_joy] in [-1, 1]");
    buttons_ = d.optional_input("buttons", static_cast<int>(p.integer("buttons")),
                                "buttons (non-zero: pressed); unconnected: all released");
    sent_ = d.output("sent", 1, "1 when this hit published, 0 when the stick was not finite (nothing sent)");
  }

  void initialize() override {
    writer_.open(settings_, topic_, qos_);
    const uint32_t nb = static_cast<uint32_t>(width(buttons_));
    seq_resize(joy_->axes, static_cast<uint32_t>(n_axes_));
    seq_resize(joy_->buttons, nb);
    out(sent_)[0] = 0.0;
  }

  void output(const Tick&) override {
    const auto s = in<2>(stick_);
    if (!std::isfinite(s[0]) || !std::isfinite(s[1])) {  // never put NaN on the wire: the robot's deadline fires
      ++skipped_;
      out(sent_)[0] = 0.0;
      return;
    }
    stamp_header(joy_->header, frame_id_);
    joy_->axes._buffer[axis_u_] = static_cast<float>(sign_u_ * std::clamp(s[0], -1.0, 1.0));
    joy_->axes._buffer[axis_r_] = static_cast<float>(sign_r_ * std::clamp(s[1], -1.0, 1.0));
    const auto b = in(buttons_);  // zeros when unconnected
    for (int i = 0; i < b.size(); ++i) joy_->buttons._buffer[i] = b[i] != 0.0 ? 1 : 0;
    out(sent_)[0] = writer_.write(joy_) ? 1.0 : 0.0;
  }

  void report(MetricsReport& m) const override {
    m.set(prefix_ + "written", static_cast<std::int64_t>(writer_.stats().written));
    m.set(prefix_ + "skipped_non_finite", static_cast<std::int64_t>(skipped_));
  }

 private:
  DomainSettings settings_;
  std::string topic_;
  QosProfile qos_;
  int n_axes_, axis_u_, axis_r_;
  double sign_u_, sign_r_;
  std::string frame_id_;
  std::string prefix_;
  BlockWriter<msg::Joy> writer_;
  Sample<msg::Joy> joy_;
  std::uint64_t skipped_ = 0;
  InputPort stick_, buttons_;
  OutputPort sent_;
};

BlockType joy_writer_type() {
  std::vector<ParamSpec> params = endpoint_params("joy", "default", "the operator's stick (sensor_msgs/Joy)");
  params.push_back(param::integer("axes", 2, "length of Joy.axes").in(Interval::closed(1, 64)));
  params.push_back(param::integer("axis_u", 1, "index of the pitch (surge) axis (ROS teleop_twist_joy: 1)")
                       .in(Interval::closed(0, 63)));
  params.push_back(param::integer("axis_r", 0, "index of the roll (yaw rate) axis (ROS teleop_twist_joy: 0)")
                       .in(Interval::closed(0, 63)));
  params.push_back(param::real("sign_u", 1.0, "", "+1 or -1"));
  params.push_back(param::real("sign_r", 1.0, "", "+1 or -1"));
  params.push_back(param::integer("buttons", 1, "length of Joy.buttons (the width of the buttons input)")
                       .in(Interval::closed(1, 64)));
  params.push_back(param::text("frame_id", "operator_stick", "header.frame_id"));
  return {"dds.joy_writer",
          "The operator's stick as sensor_msgs/Joy on rt/joy.",
          "Each hit publishes axes (zeros but the two stick axes, clamped to [-1, 1] and signed; by default ROS's "
          "layout, axes[1] = u_joy forward, axes[0] = r_joy, +1 turning left) and buttons (1 where "
          "the input is non-zero), stamped with the ROS time. A non-finite stick is not sent (counted): the robot's "
          "link deadline then decides.",
          std::move(params), factory_of<JoyWriterBlock>()};
}

TRELLIS_REGISTER_BLOCK(joy_writer_type());

}  // namespace
}  // namespace trellis::dds::blocks
