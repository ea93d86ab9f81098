// monitor.tree_rows: clearance from the robot's footprint to the nearest tree line of the orchard, and the
// number of tree-line crossings of the robot's centre (the row_crossings metric). Geometry in
// blocks/world/scene/orchard_geometry.h.

#include <cmath>
#include <limits>
#include <vector>

#include "blocks/world/scene/orchard_geometry.h"
#include "blocks/world/scene/orchard_scene.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

using laws::Segment;

class TreeRowsBlock final : public Block {
 public:
  TreeRowsBlock(const Params& p, Declarations& d)
      : circle_(p.text("footprint") == "circle"),
        length_(p.real("length")),
        width_(p.real("width")),
        radius_(p.real("radius")) {
    bool open_field = false;  // a scene that lists no tree rows on purpose: clearance +inf, no crossings
    if (const std::string& path = p.text("scene"); !path.empty()) {
      try {
        const laws::Scene scene = laws::load_scene(path);
        lines_ = scene.tree_rows;
        open_field = scene.lists_tree_rows && lines_.empty();
      } catch (const laws::SceneError& e) {
        throw ParamError("scene", e.what());
      }
    }
    const Eigen::MatrixXd& rows = p.matrix("tree_rows");
    for (Eigen::Index r = 0; r < rows.rows(); ++r) lines_.push_back({{rows(r, 0), rows(r, 1)}, {rows(r, 2), rows(r, 3)}});
    if (lines_.empty() && !open_field)
      throw ParamError("scene", "no tree lines: give a scene file with tree_rows (`tree_rows: []` for an open "
                                "field), or tree_rows");
    sides_.assign(lines_.size(), 0.0);
    pose_ = d.input("pose", 3, "robot pose [x (m), y (m), psi (rad)]");
    clearance_ = d.output("clearance", 1,
                          "smallest distance from the footprint to a tree line (m); < 0: the footprint overlaps it; "
                          "+inf without tree lines");
    d.may_be_infinite(clearance_);
    nearest_ = d.output("nearest_row", 1, "index of the nearest tree line");
    crossings_ = d.output("crossings", 1, "tree-line crossings of the robot's centre so far");
    d.discrete_states(kSides + static_cast<int>(lines_.size()));
  }

  void initialize() override {
    discrete_state().setZero();
    out(clearance_)[0] = std::numeric_limits<double>::quiet_NaN();
    out(nearest_)[0] = -1.0;
    out(crossings_)[0] = 0.0;
  }

  void output(const Tick&) override {
    const auto q = in<3>(pose_);
    const laws::Pose2 pose{q[0], q[1], q[2]};
    const Eigen::Vector2d centre(q[0], q[1]);
    // Clearance to the nearest line.
    double best = std::numeric_limits<double>::infinity();
    int nearest = -1;
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      const double c = circle_ ? laws::circle_clearance(centre, radius_, lines_[i])
                               : laws::rectangle_clearance(pose, length_, width_, lines_[i]);
      if (nearest < 0 || c < best) {
        best = c;
        nearest = static_cast<int>(i);
      }
    }
    out(clearance_)[0] = best;
    out(nearest_)[0] = nearest;
    // Crossings of the move since the previous tick.
    const auto x = discrete_state();
    for (std::size_t i = 0; i < lines_.size(); ++i) sides_[i] = x[kSides + static_cast<Eigen::Index>(i)];
    int crossed = 0;
    if (x[kHavePrevious] != 0.0) {
      crossed = laws::count_crossings(lines_, {x[kPreviousX], x[kPreviousY]}, centre, sides_);
    } else if (centre.allFinite()) {
      for (std::size_t i = 0; i < lines_.size(); ++i) sides_[i] = laws::side_of(lines_[i], centre);
    }
    count_ = x[kCount] + crossed;
    out(crossings_)[0] = count_;
  }

  void update(const Tick&) override {
    const auto q = in<3>(pose_);
    auto x = discrete_state();
    for (std::size_t i = 0; i < lines_.size(); ++i) x[kSides + static_cast<Eigen::Index>(i)] = sides_[i];
    x[kCount] = count_;
    if (std::isfinite(q[0]) && std::isfinite(q[1])) {
      x[kHavePrevious] = 1.0;
      x[kPreviousX] = q[0];
      x[kPreviousY] = q[1];
    }
  }

 private:
  // Discrete state layout: [have previous, previous x, previous y, count, last side per line...].
  static constexpr Eigen::Index kHavePrevious = 0, kPreviousX = 1, kPreviousY = 2, kCount = 3, kSides = 4;

  bool circle_;
  double length_, width_, radius_;
  std::vector<Segment> lines_;
  std::vector<double> sides_;  // scratch: the sides after this tick's move
  double count_ = 0.0;
  InputPort pose_;
  OutputPort clearance_, nearest_, crossings_;
};

BlockType tree_rows_type() {
  return {"monitor.tree_rows",
          "Footprint clearance to the nearest tree line, and tree-line crossings (row_crossings).",
          "Tree lines are segments from a scene file (tree_rows; an empty list is an open field, with clearance "
          "+inf and no crossings) and/or the tree_rows parameter. clearance: the "
          "smallest signed distance between the robot's footprint and a tree line, exact: a rectangle of "
          "length x width centred on the pose and aligned with the heading (default, the 1 m x 1 m Husky of "
          "Sec. V-A), or a circle of `radius` around the centre; < 0 when the footprint overlaps a line. crossings: "
          "the robot's centre crossing a tree-line segment between consecutive ticks, counted once per crossing "
          "(the side of each line is remembered; a move that changes the side and touches the segment counts, so "
          "stopping on a line and going on counts 1, coming back 0, driving round the end of a row 0). Reduce "
          "crossings with last (or max) for the row_crossings metric.",
          {param::path("scene", "", "scene file with tree_rows"),
           param::matrix("tree_rows", Eigen::MatrixXd(0, 4), "m", "extra tree lines, rows {x0, y0, x1, y1}")
               .columns_named({"x0", "y0", "x1", "y1"}),
           param::choice("footprint", "rectangle", {"rectangle", "circle"}, "shape of the robot's footprint"),
           param::real("length", 1.0, "m", "rectangle footprint length along the heading (Husky A200: 1 m)")
               .in(Interval::above(0)),
           param::real("width", 1.0, "m", "rectangle footprint width (the paper's 1 m)").in(Interval::above(0)),
           param::real("radius", 0.5, "m", "circle footprint radius").in(Interval::above(0))},
          factory_of<TreeRowsBlock>()};
}

TRELLIS_REGISTER_BLOCK(tree_rows_type());

}  // namespace
}  // namespace trellis
