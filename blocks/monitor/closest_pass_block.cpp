// monitor.closest_pass: the robot's closest approach to one named obstacle so far, its clearance to the safe circle
// and the side the robot passed on, so that a campaign can state "Obs3 passed on its right, outside its safe
// circle" as metrics (reduce: last) instead of reading the log.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "blocks/library/signal_layouts.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

// Discrete state: [clearance at the closest approach so far, side there (+1, -1; 0: not yet seen)].
constexpr int kClearance = 0, kSide = 1;

class ClosestPassBlock final : public Block {
 public:
  ClosestPassBlock(const Params& p, Declarations& d) : name_(p.text("obstacle")) {
    if (name_.empty()) throw ParamError("obstacle", "expected the record name of an obstacle (Obs2, Moving1, ...)");
    pose_ = d.input("pose", layouts::pose(), "the robot's pose [x, y, psi]");
    obstacles_ = d.input("obstacles", layouts::obstacles(), "world.obstacles' records [x, y, vx, vy, r_safe]");
    clearance_ = d.output("clearance", 1,
                          "smallest distance between the robot's centre and the obstacle minus its r_safe so far (m); "
                          "< 0: it entered the safe circle; +inf before the obstacle was present");
    d.may_be_infinite(clearance_);
    side_ = d.output("side", 1,
                     "at that closest approach: +1 the robot passed on the obstacle's right (the obstacle on the "
                     "robot's left, in its direction of travel), -1 on its left, 0 before the obstacle was present");
    d.discrete_states(2);
  }

  void check() const override { slot_of(); }

  void initialize() override {
    slot_ = slot_of();
    auto x = discrete_state();
    x[kClearance] = std::numeric_limits<double>::infinity();
    x[kSide] = 0.0;
  }

  // The closest approach including this tick's pose (update() keeps it), so the metric's last value is the run's.
  void output(const Tick&) override {
    const auto x = discrete_state();
    double clearance = x[kClearance], side = x[kSide];
    approach(clearance, side);
    out(clearance_)[0] = clearance;
    out(side_)[0] = side;
  }

  void update(const Tick&) override {
    auto x = discrete_state();
    approach(x[kClearance], x[kSide]);
  }

 private:
  int slot_of() const {
    const auto& records = layout(obstacles_).records;
    const auto it = std::find(records.begin(), records.end(), name_);
    if (it == records.end()) {
      std::string names;
      for (const auto& r : records) names += (names.empty() ? "" : ", ") + r;
      throw ParamError("obstacle", "'" + name_ + "' is not an obstacle of the obstacles input (its records: " +
                                       (names.empty() ? "none named" : names) + ")");
    }
    return static_cast<int>(it - records.begin());
  }

  // Replaces (clearance, side) by this tick's when the robot is closer now.
  void approach(double& clearance, double& side) const {
    if (5 * slot_ + 4 >= width(obstacles_)) return;
    const auto o = in(obstacles_).segment<5>(5 * slot_);
    const auto q = in<3>(pose_);
    if (!(o[4] > 0.0) || !o.allFinite() || !q.allFinite()) return;
    const double c = std::hypot(o[0] - q[0], o[1] - q[1]) - o[4];
    if (c >= clearance) return;
    clearance = c;
    const double cross = std::cos(q[2]) * (o[1] - q[1]) - std::sin(q[2]) * (o[0] - q[0]);
    side = cross > 0.0 ? 1.0 : -1.0;
  }

  std::string name_;
  int slot_ = 0;
  InputPort pose_, obstacles_;
  OutputPort clearance_, side_;
};

BlockType closest_pass_type() {
  return {"monitor.closest_pass",
          "The closest approach to one named obstacle so far: its clearance and the side passed on.",
          "The obstacle is named by its record (world.obstacles' Obs1, Moving2), found through the wired layout when "
          "the graph is compiled. At every tick, while the obstacle is present (r_safe > 0), the clearance "
          "||p - p_o|| - r_safe of the robot's centre is compared with the smallest so far; when smaller, it is kept "
          "with the side: the sign of the cross product of the heading and the direction to the obstacle (+1: the "
          "obstacle on the robot's left, i.e. the robot passed on the obstacle's right). Reduce both with `last` "
          "for the run's closest approach.",
          {param::text("obstacle", "", "the obstacle's record name")},
          factory_of<ClosestPassBlock>()};
}

TRELLIS_REGISTER_BLOCK(closest_pass_type());

}  // namespace
}  // namespace trellis
