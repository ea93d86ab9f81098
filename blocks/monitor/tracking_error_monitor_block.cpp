// monitor.tracking_error: the position error norm ||e_xy|| of Eq. (47), world frame.

#include "blocks/monitor/monitors.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

class TrackingErrorMonitorBlock final : public Block {
 public:
  TrackingErrorMonitorBlock(const Params&, Declarations& d) {
    position_ = d.input("position", 2, "robot position [x, y] (m), e.g. robot.pose[0:2]");
    reference_ = d.input("reference", 2, "reference position [x_d, y_d] (m)");
    e_xy_ = d.output("e_xy", 1, "||e_xy|| = sqrt((x - x_d)^2 + (y - y_d)^2) (m), Eq. (47)");
    error_ = d.output("error", 2, "[x - x_d, y - y_d] (m)");
  }
  void output(const Tick&) override {
    const auto p = in<2>(position_);
    const auto r = in<2>(reference_);
    out(e_xy_)[0] = laws::position_error_norm(p[0], p[1], r[0], r[1]);
    out(error_)[0] = p[0] - r[0];
    out(error_)[1] = p[1] - r[1];
  }

 private:
  InputPort position_, reference_;
  OutputPort e_xy_, error_;
};

BlockType tracking_error_monitor_type() {
  return {"monitor.tracking_error",
          "Position error norm ||e_xy|| of Eq. (47).",
          "e_xy = sqrt((x - x_d)^2 + (y - y_d)^2) in the world frame (Eq. (47)); error = [x - x_d, y - y_d]. "
          "Wire slices of the pose and the reference (robot.pose[0:2] -> position). The metrics e_xy_rms and "
          "e_xy_max reduce e_xy with rms and max.",
          {},
          factory_of<TrackingErrorMonitorBlock>()};
}

TRELLIS_REGISTER_BLOCK(tracking_error_monitor_type());

}  // namespace
}  // namespace trellis
