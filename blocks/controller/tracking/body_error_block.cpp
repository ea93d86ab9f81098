// control.body_error: the body-frame tracking error of Eq. (7) and its planar norm (Eq. (47)).

#include "blocks/controller/tracking/body_error.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

class BodyErrorBlock final : public Block {
 public:
  BodyErrorBlock(const Params&, Declarations& d) {
    pose_ = d.input("pose", 3, "robot pose [x (m), y (m), psi (rad)]");
    pose_d_ = d.input("pose_d", 3, "desired pose [x_d (m), y_d (m), psi_d (rad)]");
    error_ = d.output("error", 3, "[x~_b (m, ahead), y~_b (m, left), psi~_b (rad, psi_d - psi wrapped)], Eq. (7)");
    e_xy_ = d.output("e_xy", 1, "position error norm ||e_xy|| (m), Eq. (47)");
  }

  void output(const Tick&) override {
    const auto p = in<3>(pose_);
    const auto q = in<3>(pose_d_);
    const laws::BodyError e = laws::body_frame_error(laws::Pose2{q[0], q[1], q[2]}, laws::Pose2{p[0], p[1], p[2]});
    out<3>(error_) = Eigen::Vector3d(e.x, e.y, e.psi);
    out(e_xy_)[0] = laws::planar_error_norm(e);
  }

 private:
  InputPort pose_, pose_d_;
  OutputPort error_, e_xy_;
};

BlockType body_error_type() {
  return {"control.body_error",
          "Body-frame tracking error, Eq. (7), and its norm, Eq. (47).",
          "x~ = x_d - x, y~ = y_d - y rotated into the robot's body frame (x ahead, y to the left); psi~ = psi_d - psi "
          "wrapped to (-pi, pi]. e_xy = sqrt(x~_b^2 + y~_b^2), equal to the world-frame error of Eq. (47). "
          "Stateless: non-finite inputs give non-finite outputs.",
          {},
          factory_of<BodyErrorBlock>()};
}

TRELLIS_REGISTER_BLOCK(body_error_type());

}  // namespace
}  // namespace trellis
