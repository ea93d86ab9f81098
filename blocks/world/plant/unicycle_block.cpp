// plant.unicycle: the robot's kinematics with matched disturbance, paper Eqs. (1), (2), (9).

#include "blocks/library/angles.h"
#include "blocks/library/signal_layouts.h"
#include "blocks/world/plant/unicycle.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

class UnicycleBlock final : public Block {
 public:
  UnicycleBlock(const Params& p, Declarations& d) : initial_pose_(p.vector("initial_pose")) {
    u_ = d.input("u", 2, "command [u surge speed (m/s), r yaw rate (rad/s)]", Feedthrough::None);
    d_ = d.optional_input("d", 2, "matched disturbance [d_x (m/s), d_psi (rad/s)]; zero when unconnected",
                          Feedthrough::None);
    pose_ = d.output("pose", layouts::pose(), "[x (m), y (m), psi (rad, wrapped to (-pi, pi])]");
    d.continuous_states(3);
    d.sample_time(SampleTime::continuous(), /*user_may_override=*/false);
  }
  void initialize() override { state() = Eigen::Map<const Eigen::Vector3d>(initial_pose_.data()); }
  void output(const Tick&) override {
    const auto x = state();
    out<3>(pose_) = Eigen::Vector3d(x[0], x[1], laws::wrap_angle(x[2]));
  }
  void derivatives(const Tick&) override {
    derivative() = unicycle_rate(state().head<3>(), in<2>(u_), in<2>(d_));
  }

 private:
  std::vector<double> initial_pose_;
  InputPort u_, d_;
  OutputPort pose_;
};

BlockType unicycle_type() {
  return {"plant.unicycle",
          "Unicycle (differential-drive) kinematics with a matched disturbance, Eqs. (1), (2), (9).",
          "x' = g(x)(u + d) with g = [cos psi, 0; sin psi, 0; 0, 1]: the disturbance enters through the same "
          "channels as the command. The heading state is integrated unwrapped (smooth for the solver) and wrapped "
          "to (-pi, pi] at the output.",
          {param::vector("initial_pose", {0.0, 0.0, 0.0}, "m, m, rad", "initial [x, y, psi]").size(3)},
          factory_of<UnicycleBlock>()};
}

TRELLIS_REGISTER_BLOCK(unicycle_type());

}  // namespace
}  // namespace trellis
