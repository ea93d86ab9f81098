// safety.filter: the safety filter after the blend (blocks/controller/safety/filter.h, docs/safety.md). It filters
// whatever command reaches it (the operator's included): the command closest to it that keeps the robot out of
// every obstacle's safe circle and its footprint off every tree row under the actuator limits.

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/controller/safety/filter.h"
#include "blocks/library/signal_layouts.h"
#include "runtime/param_table.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

constexpr int kObstacleFields = 5;  // [x, y, vx, vy, r_safe]

class FilterBlock final : public Block {
 public:
  FilterBlock(const Params& p, Declarations& d) {
    read_fields(p, params_);
    throw_first(check_params(params_));
    const Eigen::MatrixXd& rows = p.matrix("tree_rows");
    if (rows.rows() > static_cast<Eigen::Index>(laws::kMaxRows))
      throw ParamError("tree_rows", std::to_string(rows.rows()) + " rows; at most " +
                                        std::to_string(laws::kMaxRows));
    for (Eigen::Index r = 0; r < rows.rows(); ++r) rows_.push_back({rows(r, 0), rows(r, 1), rows(r, 2), rows(r, 3)});
    u_d_ = d.input("u_d", 2, "the command to filter [u (m/s), r (rad/s)]: the blend's output");
    pose_ = d.input("pose", 3, "robot pose [x (m), y (m), psi (rad)]");
    obstacles_ = d.input("obstacles", layouts::obstacles(),
                         "5 per obstacle: [x (m), y (m), vx (m/s), vy (m/s), r_safe (m)]; r_safe <= 0 marks an empty "
                         "slot; a non-zero velocity makes it a moving obstacle; at most 16 obstacles");
    goal_ = d.optional_input("goal", 2,
                             "the point the mission heads for [x (m), y (m)] (the tracker's reference position): the "
                             "side on which the filter slides past what binds it (docs/safety.md, Liveness); "
                             "unconnected or non-finite: the side of the nominal command");
    u_ = d.output("u", 2, "the filtered command [u (m/s), r (rad/s)]");
    active_ = d.output("active", 1, "barrier half-planes tight at the command (0: the command passes unchanged "
                                    "unless a limit clipped it)");
    backup_ = d.output("backup", 1, "1 when no command met every barrier: the backup acted (docs/safety.md)");
    slack_ = d.output("slack", 1,
                      "on backup, how far the moving obstacles' constraints were relaxed (+inf: the brake); 0 "
                      "otherwise");
    d.may_be_infinite(slack_);
    min_barrier_ = d.output("min_barrier", 1,
                            "smallest barrier margin H = h - M [m] over the obstacles and rows; >= 0 is the "
                            "invariant; +inf with neither");
    d.may_be_infinite(min_barrier_);
    liveness_ = d.output("liveness", 1,
                         "0: the nominal command projected; 1: slid along the binding barrier; 2: backing away from it; "
                         "3: no way past, braking to rest");
    d.discrete_states(2);  // the previous filtered command [u, r]
  }

  void check() const override {
    if (!(sample_period() > 0.0))
      throw std::invalid_argument(
          "safety.filter needs a periodic sample time (its rate limits are per control period); give it a "
          "'sample_time' or drive it from a periodic block such as the controller's blend");
    const int w = width(obstacles_);
    if (w % kObstacleFields != 0 || w / kObstacleFields > static_cast<int>(laws::kMaxObstacles))
      throw std::invalid_argument("safety.filter: input 'obstacles' is " + std::to_string(w) +
                                  " wide; expected 5 per obstacle ([x, y, vx, vy, r_safe]) and at most " +
                                  std::to_string(laws::kMaxObstacles) + " obstacles");
  }

  void initialize() override {
    discrete_state().setZero();
    out<2>(u_).setZero();
  }

  void output(const Tick&) override {
    const auto o = in(obstacles_);
    laws::ObstacleSet set;
    const int n = static_cast<int>(o.size()) / kObstacleFields;
    for (int i = 0; i < n; ++i) {
      if (const auto ob = laws::obstacle_in_slot(o.data() + kObstacleFields * i)) set.push(*ob);
    }
    const auto q = in<3>(pose_);
    const auto u = in<2>(u_d_);
    const auto x = discrete_state();
    const laws::VelocityCommand previous{x[0], x[1]};
    laws::FilterOutput f;
    if (q.allFinite() && u.allFinite()) {
      laws::FilterGoal goal;
      if (connected(goal_)) {
        const auto g = in<2>(goal_);
        goal = {g[0], g[1], g.allFinite()};
      }
      f = laws::safety_filter({q[0], q[1], q[2]}, {u[0], u[1]}, previous, set, rows_, params_, sample_period(),
                              goal);
    } else {  // no pose or no command to judge: the backup's brake
      f.backup = true;
      f.slack = std::numeric_limits<double>::infinity();
      f.min_barrier = std::numeric_limits<double>::quiet_NaN();
      f.command = laws::brake(previous, params_, sample_period());
    }
    out<2>(u_) = Eigen::Vector2d(f.command.u, f.command.r);
    out(active_)[0] = static_cast<double>(f.active);
    out(backup_)[0] = f.backup ? 1.0 : 0.0;
    out(slack_)[0] = f.slack;
    out(min_barrier_)[0] = f.min_barrier;
    out(liveness_)[0] = static_cast<double>(f.liveness);
  }

  void update(const Tick&) override { discrete_state() = out(u_); }

 private:
  laws::FilterParams params_;
  std::vector<laws::RowSegment> rows_;  // filled once, at construction
  InputPort u_d_, pose_, obstacles_, goal_;
  OutputPort u_, active_, backup_, slack_, min_barrier_, liveness_;
};

BlockType filter_type() {
  std::vector<ParamSpec> params;
  append_param_specs<laws::FilterParams>(params);
  params.push_back(param::matrix("tree_rows", Eigen::MatrixXd(0, 4), "m",
                                 "tree rows (or walls) the footprint must not touch, rows {x0, y0, x1, y1}; at most 32")
                       .columns_named({"x0", "y0", "x1", "y1"}));
  return {"safety.filter",
          "Safety filter after the blend: the closest command that keeps obstacles' safe circles and tree rows clear "
          "under the actuator limits (docs/safety.md).",
          "Minimises weight_u (u - u_d)^2 + weight_r (r - r_d)^2 over the commands reachable in one period (|u| <= "
          "max_u, |r| <= max_r, |du| <= max_du T, |dr| <= max_dr T) subject to one linear barrier constraint per "
          "obstacle (the point `lookahead` ahead of the centre against the safe circle grown by lookahead) and six "
          "per tree row (the length x width footprint's corners against the segment, its ends against the "
          "footprint), each with a braking margin u^2/(2 max_du) + lever r^2/(2 max_dr); a moving obstacle by its "
          "velocity, with the stopping distance of the closing speed as its margin instead; each constraint covers "
          "the command's hold over the period (run it at the base's). Solved exactly (incremental 2-variable QP, "
          "no allocation). When the filtered surge speed falls below slide_fraction of the nominal, the same "
          "problem with a target sliding along the binding barrier towards `goal`, or backing away from it. When "
          "no command meets every constraint: the constraints no command meets relaxed by their own shortfall "
          "(the moving obstacles' only, or all of them with a disturbance bound), then a common relaxation, or the "
          "brake at the largest rates. Needs a periodic sample time (T); obstacles: 5 numbers per slot, slots "
          "with r_safe <= 0 or a non-finite field ignored; a non-finite pose or command brakes.",
          std::move(params), factory_of<FilterBlock>()};
}

TRELLIS_REGISTER_BLOCK(filter_type());

}  // namespace
}  // namespace trellis
