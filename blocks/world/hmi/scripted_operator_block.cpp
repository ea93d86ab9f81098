// hmi.scripted_operator: a scripted operator's hand on the side stick, from a YAML timeline (the stops of
// Exp 1A/1B/8, the manual avoidances of Exp 2/2A/8). Output: the hand signal hmi.stick takes.

#include <algorithm>
#include <string>
#include <vector>

#include "runtime/registry.h"

namespace trellis {
namespace {

struct Hold {
  double t_start, t_end, position, grip;
  bool ramp_in = true, ramp_out = true;  // false where the row abuts another of its table
};

// Rows of one timeline; `position_column` picks the axis of a both-axes table.
std::vector<Hold> holds_of(const Params& p, const char* name, int position_column, int grip_column) {
  const Eigen::MatrixXd& m = p.matrix(name);
  std::vector<Hold> rows;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    const Hold h{m(i, 0), m(i, 1), m(i, position_column), m(i, grip_column)};
    const std::string row = std::string("row ") + std::to_string(i) + ": ";
    if (!(h.t_end > h.t_start)) throw ParamError(name, row + "t_end must be later than t_start");
    if (h.position < -1.0 || h.position > 1.0)
      throw ParamError(name, row + "the stick position must be in [-1, 1], found " + std::to_string(h.position));
    if (h.grip < 0.0 || h.grip > 1.0)
      throw ParamError(name, row + "grip must be in [0, 1] (0 released, 1 firm), found " + std::to_string(h.grip));
    rows.push_back(h);
  }
  std::vector<Hold> sorted = rows;
  std::sort(sorted.begin(), sorted.end(), [](const Hold& a, const Hold& b) { return a.t_start < b.t_start; });
  for (std::size_t i = 1; i < sorted.size(); ++i) {
    if (sorted[i].t_start < sorted[i - 1].t_end)
      throw ParamError(name, "two rows overlap in time (one starting at " + std::to_string(sorted[i].t_start) +
                                 " s, before the one from " + std::to_string(sorted[i - 1].t_start) + " s ends at " +
                                 std::to_string(sorted[i - 1].t_end) + " s)");
  }
  for (std::size_t i = 1; i < sorted.size(); ++i) {
    if (sorted[i].t_start == sorted[i - 1].t_end) sorted[i].ramp_in = sorted[i - 1].ramp_out = false;
  }
  return sorted;
}

class ScriptedOperatorBlock final : public Block {
 public:
  ScriptedOperatorBlock(const Params& p, Declarations& d)
      : both_pitch_(holds_of(p, "timeline", 2, 4)),
        both_roll_(holds_of(p, "timeline", 3, 4)),
        pitch_(holds_of(p, "pitch_timeline", 2, 3)),
        roll_(holds_of(p, "roll_timeline", 2, 3)),
        ramp_(p.real("ramp")) {
    hand_ = d.output("hand", 4, "[grip_pitch, pitch, grip_roll, roll] for hmi.stick: grip 0 released .. 1 firm, and "
                                "where the hand holds the stick (normalised)");
    d.sample_time(SampleTime::continuous());
  }

  void output(const Tick& tick) override {
    auto y = out<4>(hand_);
    axis(tick.t, pitch_, both_pitch_, y[0], y[1]);
    axis(tick.t, roll_, both_roll_, y[2], y[3]);
  }

 private:
  // The row that holds the axis at t (axis rows before both-axes rows), with its grip ramped in and out.
  void axis(double t, const std::vector<Hold>& own, const std::vector<Hold>& both, double& grip, double& pos) const {
    grip = 0.0;
    pos = 0.0;
    for (const auto* table : {&own, &both}) {
      for (const Hold& h : *table) {
        if (t < h.t_start || t >= h.t_end) continue;
        double g = h.grip;
        if (ramp_ > 0.0) {
          const double in = h.ramp_in ? (t - h.t_start) / ramp_ : 1.0;
          const double out = h.ramp_out ? (h.t_end - t) / ramp_ : 1.0;
          g *= std::clamp(std::min(in, out), 0.0, 1.0);
        }
        grip = g;
        pos = h.position;
        return;
      }
    }
  }

  std::vector<Hold> both_pitch_, both_roll_, pitch_, roll_;
  double ramp_;
  OutputPort hand_;
};

BlockType scripted_operator_type() {
  return {"hmi.scripted_operator",
          "A scripted operator's hand on the side stick, from a timeline.",
          "'timeline' rows {t_start, t_end, pitch, roll, grip}: from t_start to t_end (s) the hand holds the stick at "
          "(pitch, roll) with this grip (0 released .. 1 firm) on both axes; {pitch: 0, roll: 0, grip: 1} is the "
          "operator holding the stick at rest (the stops of Exp 1A/1B/8). 'pitch_timeline' and 'roll_timeline' rows "
          "{t_start, t_end, position, grip} hold one axis only while the other follows the force feedback (a roll to "
          "one side is the manual avoidance of Exp 2/2A/8); where they apply they override 'timeline'. Outside all "
          "rows the hand is released. Rows of one table must not overlap. The grip ramps linearly in and out over "
          "'ramp' seconds inside each row, except where a row starts exactly when the previous one of its table "
          "ends (the hand keeps its grip and moves the stick to the next position). Continuous (a function of time only).",
          {param::matrix("timeline", Eigen::MatrixXd(0, 5), "s, s, -, -, -", "both-axes holds")
               .columns_named({"t_start", "t_end", "pitch", "roll", "grip"}),
           param::matrix("pitch_timeline", Eigen::MatrixXd(0, 4), "s, s, -, -", "pitch-only holds")
               .columns_named({"t_start", "t_end", "position", "grip"}),
           param::matrix("roll_timeline", Eigen::MatrixXd(0, 4), "s, s, -, -", "roll-only holds")
               .columns_named({"t_start", "t_end", "position", "grip"}),
           param::real("ramp", 0.2, "s", "time over which the grip rises at t_start and falls before t_end")
               .in(Interval::at_least(0))},
          factory_of<ScriptedOperatorBlock>()};
}

TRELLIS_REGISTER_BLOCK(scripted_operator_type());

}  // namespace
}  // namespace trellis
