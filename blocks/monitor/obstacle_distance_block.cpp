// monitor.obstacle_distance: dis2obs of Eq. (48) as printed, and the plain clearance to the nearest safe circle.

#include <vector>

#include "blocks/monitor/monitors.h"
#include "blocks/library/signal_layouts.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

class ObstacleDistanceBlock final : public Block {
 public:
  ObstacleDistanceBlock(const Params&, Declarations& d) {
    position_ = d.input("position", 2, "robot position [x, y] (m), e.g. robot.pose[0:2]");
    obstacles_ = d.input("obstacles", layouts::obstacles(), "[x, y, vx, vy, r_safe] per slot; r_safe <= 0: absent");
    active_ = d.optional_input("active", 1,
                               "the CBF's active flag (I > J, non-zero); unconnected: always active (dis2obs = q)");
    dis2obs_ = d.output("dis2obs", 1, "Eq. (48): 0 while the CBF is inactive, else q of the nearest obstacle (m^2)");
    clearance_ = d.output("clearance", 1,
                          "distance to the nearest obstacle minus its r_safe (m), < 0 inside; +inf with none present");
    d.may_be_infinite(clearance_);
    q_ = d.output("q", 1, "q = d^2 - r_safe^2 of the nearest obstacle (m^2), whatever the CBF does; +inf with none");
    d.may_be_infinite(q_);
    nearest_ = d.output("nearest", 1, "slot of the nearest obstacle (smallest clearance), -1 with none present");
  }
  void output(const Tick&) override {
    const auto o = in(obstacles_);
    const auto n = laws::nearest_obstacle(in<2>(position_), {o.data(), static_cast<std::size_t>(o.size())});
    const bool active = !connected(active_) || in_scalar(active_) != 0.0;
    out(dis2obs_)[0] = laws::dis2obs(active, n);
    out(clearance_)[0] = n.clearance;
    out(q_)[0] = n.q;
    out(nearest_)[0] = n.index;
  }

 private:
  InputPort position_, obstacles_, active_;
  OutputPort dis2obs_, clearance_, q_, nearest_;
};

BlockType obstacle_distance_type() {
  return {"monitor.obstacle_distance",
          "dis2obs of Eq. (48) and the clearance to the nearest obstacle's safe circle.",
          "Over the present slots of the obstacle vector (r_safe > 0; 5 numbers per slot, a remainder of the width "
          "is ignored), the nearest obstacle is the one with the smallest clearance c = ||p - p_o|| - r_safe (as "
          "for the CBF). Outputs: clearance c in metres (negative inside the safe circle; what Fig. 16's caption "
          "plots and what the metric min_obstacle_clearance reduces with min); q = d^2 - r_safe^2 = c (c + 2 r_safe) "
          "(m^2, the q_i of (26), same sign as c, q ~ 2 r_safe c near the circle); and dis2obs = q while the CBF "
          "is active, 0 otherwise, which is Eq. (48) as printed (a squared-distance margin, not a distance).",
          {},
          factory_of<ObstacleDistanceBlock>()};
}

TRELLIS_REGISTER_BLOCK(obstacle_distance_type());

}  // namespace
}  // namespace trellis
