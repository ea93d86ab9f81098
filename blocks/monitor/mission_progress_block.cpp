// monitor.mission_progress: progress along the mission, stalls (no progress for stall_time while a passage for
// the footprint exists), and the run's verdicts for the safety campaigns: a feasible mission left unfinished, or
// a scenario without a passage (counted apart) that must end stopped. Laws in mission_progress.h.

#include <cmath>
#include <limits>
#include <vector>

#include "blocks/library/waypoint_csv.h"
#include "blocks/library/signal_layouts.h"
#include "blocks/monitor/mission_progress.h"
#include "blocks/world/scene/orchard_scene.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

using laws::Circle;
using laws::Segment;

std::vector<Eigen::Vector2d> mission_points(const Params& p) {
  std::vector<Eigen::Vector2d> points;
  const Eigen::MatrixXd& inline_points = p.matrix("waypoints");
  const std::string& file = p.text("reference");
  if ((inline_points.rows() > 0) == !file.empty())
    throw ParamError("reference", "give the mission path either as a waypoint CSV file ('reference', the tracker's "
                                  "reference file) or inline ('waypoints'), exactly one");
  if (!file.empty()) {
    try {
      for (const laws::Waypoint& w : laws::read_waypoints_csv(file)) points.emplace_back(w.x, w.y);
    } catch (const laws::WaypointFileError& e) {
      throw ParamError("reference", e.what());
    }
  }
  for (Eigen::Index r = 0; r < inline_points.rows(); ++r) points.emplace_back(inline_points(r, 0), inline_points(r, 1));
  return points;
}

laws::MissionPath mission_path(const Params& p) {
  try {
    return laws::MissionPath(mission_points(p));
  } catch (const std::invalid_argument& e) {
    throw ParamError(p.matrix("waypoints").rows() > 0 ? "waypoints" : "reference", e.what());
  }
}

class MissionProgressBlock final : public Block {
 public:
  MissionProgressBlock(const Params& p, Declarations& d)
      : path_(mission_path(p)),
        width_(p.real("width")),
        min_corridor_(p.real("min_corridor")),
        stall_time_(p.real("stall_time")),
        min_advance_(p.real("min_advance")),
        search_ahead_(p.real("search_ahead")),
        reach_(p.real("reach")),
        open_gap_(p.real("open_gap")),
        stop_speed_(p.real("stop_speed")),
        stop_yaw_rate_(p.real("stop_yaw_rate")) {
    if (const std::string& scene = p.text("scene"); !scene.empty()) {
      try {
        rows_ = laws::load_scene(scene).tree_rows;
      } catch (const laws::SceneError& e) {
        throw ParamError("scene", e.what());
      }
    }
    const Eigen::MatrixXd& rows = p.matrix("tree_rows");
    for (Eigen::Index r = 0; r < rows.rows(); ++r) rows_.push_back({{rows(r, 0), rows(r, 1)}, {rows(r, 2), rows(r, 3)}});
    pose_ = d.input("pose", 3, "robot pose [x (m), y (m), psi (rad)] (the true pose)");
    obstacles_ = d.input("obstacles", layouts::obstacles(), "[x, y, vx, vy, r_safe] per slot; r_safe <= 0: absent");
    finished_ = d.input("finished", 1, "the mission's end reached (the tracker's finished), non-zero: yes");
    u_ = d.input("u", 2, "the executed command [u (m/s), r (rad/s)], for 'stopped'");
    progress_ = d.output("progress", 1, "arc length along the mission path reached so far (m)");
    blocked_ = d.output("blocked", 1, "1 while an obstacle near the robot, on its way, leaves no passage for the footprint");
    stalled_ = d.output("stalled", 1, "1 while there has been no progress for stall_time with a passage, unfinished");
    unfinished_feasible_ = d.output("unfinished_feasible", 1,
                                    "the verdict if the run ended now: 1 unfinished with a passage, 0 finished, NaN "
                                    "without a passage (a no-passage scenario: not a feasible mission)");
    d.may_be_nan(unfinished_feasible_);
    no_passage_ = d.output("no_passage", 1,
                           "1 when the scenario has no passage: an obstacle standing still on the path leaves none "
                           "(static_block), or unfinished and blocked now");
    no_passage_moving_ = d.output("no_passage_moving", 1,
                                  "while no_passage: 1 if the executed command is above stop_speed or stop_yaw_rate, "
                                  "0 stopped; NaN otherwise");
    static_block_ = d.output("static_block", 1, "1 while an obstacle standing still on the path leaves no passage");
    d.may_be_nan(no_passage_moving_);
    d.discrete_states(kStates);
    d.sample_time(SampleTime::periodic(Rational::make(1, 20)));
  }

  void initialize() override {
    discrete_state().setZero();
    circles_.reserve(static_cast<std::size_t>(width(obstacles_) / 5));
    circle_slots_.reserve(circles_.capacity());
    out(progress_)[0] = 0.0;
    out(blocked_)[0] = 0.0;
    out(stalled_)[0] = 0.0;
    out(unfinished_feasible_)[0] = 1.0;
    out(no_passage_)[0] = 0.0;
    out(no_passage_moving_)[0] = std::numeric_limits<double>::quiet_NaN();
    out(static_block_)[0] = 0.0;
  }

  void output(const Tick& tick) override {
    const auto q = in<3>(pose_);
    const Eigen::Vector2d at(q[0], q[1]);
    const auto x = discrete_state();
    const bool started = x[kStarted] != 0.0;
    // The first sample searches the path's first search_ahead metres: a start pose near the mission's start.
    const double before = started ? x[kProgress] : 0.0;
    const laws::PathPoint here = path_.nearest(at, started ? before - min_advance_ : 0.0, before + search_ahead_);
    progress_now_ = at.allFinite() ? std::fmax(before, here.s) : before;
    finished_now_ = x[kFinished] != 0.0 || in_scalar(finished_) != 0.0;
    blocked_now_ = !finished_now_ && blocked_at(at);
    static_block_now_ = static_obstacle_blocks_the_path();
    const bool no_passage = static_block_now_ || blocked_now_;
    const bool advanced = !started || progress_now_ >= x[kMarkProgress] + min_advance_;
    // The stall clock runs only while there is a passage and the mission is not done.
    restart_clock_ = advanced || blocked_now_ || finished_now_;
    const bool stalled = !restart_clock_ && tick.t - x[kMarkTime] >= stall_time_;

    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto u = in<2>(u_);
    const bool stopped = std::abs(u[0]) <= stop_speed_ && std::abs(u[1]) <= stop_yaw_rate_;
    out(progress_)[0] = progress_now_;
    out(blocked_)[0] = blocked_now_ ? 1.0 : 0.0;
    out(stalled_)[0] = stalled ? 1.0 : 0.0;
    out(unfinished_feasible_)[0] = no_passage ? nan : finished_now_ ? 0.0 : 1.0;
    out(no_passage_)[0] = no_passage ? 1.0 : 0.0;
    out(no_passage_moving_)[0] = no_passage ? (stopped ? 0.0 : 1.0) : nan;
    out(static_block_)[0] = static_block_now_ ? 1.0 : 0.0;
  }

  void update(const Tick& tick) override {
    auto x = discrete_state();
    x[kStarted] = 1.0;
    x[kProgress] = progress_now_;
    x[kFinished] = finished_now_ ? 1.0 : 0.0;
    if (restart_clock_) {
      x[kMarkProgress] = progress_now_;
      x[kMarkTime] = tick.t;
    }
  }

 private:
  // Discrete state layout.
  static constexpr Eigen::Index kStarted = 0, kProgress = 1, kMarkProgress = 2, kMarkTime = 3, kFinished = 4,
                                 kStates = 5;

  // Whether an obstacle within reach of the robot and on its way (on the path ahead: progress .. progress + reach)
  // leaves no passage beside it.
  bool blocked_at(const Eigen::Vector2d& at) {
    read_circles();
    for (std::size_t k = 0; k < circles_.size(); ++k) {
      const Circle& c = circles_[k];
      if ((c.centre - at).norm() - c.radius > reach_) continue;
      if (leaves_no_passage(k, path_.nearest(c.centre, progress_now_, progress_now_ + reach_ + c.radius))) return true;
    }
    return false;
  }

  // Whether an obstacle standing still (zero velocity) anywhere on the path leaves no passage: at the run's end,
  // once every moving obstacle has started (they wait with zero velocity before), a scenario without a passage
  // whatever the controller does; moving obstacles block only where and when they are (blocked_at()).
  bool static_obstacle_blocks_the_path() {
    read_circles();
    const auto o = in(obstacles_);
    for (std::size_t k = 0; k < circles_.size(); ++k) {
      const Eigen::Index slot = circle_slots_[k];
      if (o[5 * slot + 2] != 0.0 || o[5 * slot + 3] != 0.0) continue;
      if (leaves_no_passage(k, path_.nearest(circles_[k].centre, 0.0, path_.length()))) return true;
    }
    return false;
  }

  // The present obstacles' safe circles, and their slots.
  void read_circles() {
    const auto o = in(obstacles_);
    circles_.clear();
    circle_slots_.clear();
    for (Eigen::Index i = 0; i + 4 < o.size(); i += 5) {
      if (o[i + 4] > 0.0 && std::isfinite(o[i]) && std::isfinite(o[i + 1]) && std::isfinite(o[i + 4])) {
        circles_.push_back({{o[i], o[i + 1]}, o[i + 4]});
        circle_slots_.push_back(i / 5);
      }
    }
  }

  // Whether circle k, on the way of the path at `on_path` (within the footprint's half-width of it: a robot on the
  // path would touch it), leaves no passage.
  bool leaves_no_passage(std::size_t k, const laws::PathPoint& on_path) {
    if (on_path.distance - circles_[k].radius >= 0.5 * width_) return false;  // not on the way
    // The others, without the obstacle itself (swapped to the end of the list for the call).
    std::swap(circles_[k], circles_.back());
    const Circle self = circles_.back();
    const auto others = std::span<const Circle>(circles_.data(), circles_.size() - 1);
    const bool passage = laws::passage_exists(
        laws::passage_gaps(self, on_path.tangent, rows_, others, 0.5 * width_, open_gap_), min_corridor_);
    std::swap(circles_[k], circles_.back());
    return !passage;
  }

  laws::MissionPath path_;
  std::vector<Segment> rows_;
  double width_, min_corridor_, stall_time_, min_advance_, search_ahead_, reach_, open_gap_, stop_speed_, stop_yaw_rate_;
  std::vector<Circle> circles_;  // scratch, reserved in initialize()
  std::vector<Eigen::Index> circle_slots_;
  // What output() found, for update() to keep.
  double progress_now_ = 0.0;
  bool finished_now_ = false, blocked_now_ = false, static_block_now_ = false, restart_clock_ = true;
  InputPort pose_, obstacles_, finished_, u_;
  OutputPort progress_, blocked_, stalled_, unfinished_feasible_, no_passage_, no_passage_moving_, static_block_;
};

BlockType mission_progress_type() {
  return {"monitor.mission_progress",
          "Progress along the mission, stalls with a passage, and the no-passage classification (safety campaigns).",
          "progress: the largest arc length along the mission path (the reference's waypoint polyline) of the path "
          "point nearest to the robot's centre, searched from the progress so far to search_ahead beyond it (so a "
          "neighbouring aisle, further along the path, is never taken for progress). blocked: an obstacle whose safe "
          "circle is within reach of the robot and within the footprint's half-width of the path ahead (up to reach "
          "further) leaves no passage: on neither side of the path's direction at the obstacle is the corridor for the "
          "robot's centre between its safe circle and the nearest other boundary on that side at least min_corridor "
          "(a tree line's closest point less the footprint's half-width, another safe circle less its radius: a safe "
          "circle bounds the centre and holds the robot's half-width already; open_gap if none is nearer). stalled: no advance of min_advance along the "
          "path for stall_time while not blocked and unfinished (the clock restarts while blocked). Verdicts, for "
          "metrics that reduce with last (the state at the run's end): unfinished_feasible (1 unfinished with a "
          "passage, 0 finished, NaN without a passage: a campaign predicate on it is evaluated on feasible runs "
          "only), no_passage (1: the scenario counted apart; an obstacle standing still anywhere on the path leaves no "
          "passage (static_block; at the run's end, once the moving obstacles have started, the same for every "
          "controller), or the mission is unfinished and blocked, by a moving obstacle), no_passage_moving (NaN with a passage; 1 if the executed command is "
          "not stopped). Stalls: count_rising of stalled; their time: time_nonzero. "
          "Sample time: 20 Hz by default. docs/campaigns.md, \"Safety campaigns\".",
          {param::path("reference", "", "waypoint CSV of the mission (the tracker's reference file); or waypoints"),
           param::matrix("waypoints", Eigen::MatrixXd(0, 2), "m", "the mission path inline, rows [x, y]")
               .columns_named({"x", "y"}),
           param::path("scene", "", "scene file whose tree_rows bound the passages"),
           param::matrix("tree_rows", Eigen::MatrixXd(0, 4), "m", "extra tree lines, rows {x0, y0, x1, y1}")
               .columns_named({"x0", "y0", "x1", "y1"}),
           param::real("width", 1.0, "m", "the footprint's width, half of which it keeps from tree lines (Husky A200: 1 m)")
               .in(Interval::above(0)),
           param::real("min_corridor", 0.1, "m", "the narrowest corridor for the robot's centre that is a passage")
               .in(Interval::at_least(0)),
           param::real("stall_time", 10.0, "s", "no progress for this long (with a passage) is a stall")
               .in(Interval::above(0)),
           param::real("min_advance", 0.1, "m", "progress smaller than this does not restart the stall clock")
               .in(Interval::above(0)),
           param::real("search_ahead", 5.0, "m", "how far beyond the progress so far the nearest path point is sought")
               .in(Interval::above(0)),
           param::real("reach", 3.0, "m", "obstacles whose safe circle is this near the robot are checked for a passage")
               .in(Interval::above(0)),
           param::real("open_gap", 5.0, "m", "the gap on a side with no nearer boundary").in(Interval::above(0)),
           param::real("stop_speed", 0.01, "m/s", "|u| at or below this is stopped").in(Interval::at_least(0)),
           param::real("stop_yaw_rate", 0.01, "rad/s", "|r| at or below this is stopped").in(Interval::at_least(0))},
          factory_of<MissionProgressBlock>()};
}

TRELLIS_REGISTER_BLOCK(mission_progress_type());

}  // namespace
}  // namespace trellis
