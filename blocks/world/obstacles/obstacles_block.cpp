// world.obstacles: n obstacles as one list of records [x, y, vx, vy, r_safe] (blocks/library/signal_layouts.h),
// one name per record: static, constant velocity from a start position, or along waypoints at a constant speed;
// from parameters and/or a scene file. The motion laws are in blocks/world/obstacles/obstacle_motion.h.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "blocks/world/scene/orchard_scene.h"
#include "blocks/library/signal_layouts.h"
#include "blocks/library/time_window.h"
#include "blocks/world/obstacles/obstacle_motion.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

using laws::LinearMotion;
using laws::ObstacleSample;
using laws::PathMotion;

std::string row_text(Eigen::Index r) { return "row " + std::to_string(r); }

// "Moving1, Moving2" -> {"Moving1", "Moving2"}; blanks around the names are dropped.
std::vector<std::string> comma_separated(const std::string& text) {
  std::vector<std::string> names;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    names.push_back(b == std::string::npos ? std::string() : item.substr(b, e - b + 1));
  }
  return names;
}

void require_positive_radius(const std::string& param, Eigen::Index r, double v) {
  if (!(v > 0.0)) throw ParamError(param, row_text(r) + ": r_safe = " + std::to_string(v) + " must be > 0");
}

class ObstaclesBlock final : public Block {
 public:
  ObstaclesBlock(const Params& p, Declarations& d) {
    // 1. The scene file's obstacles first (the shared orchard), then the graph's own.
    if (const std::string& path = p.text("scene"); !path.empty()) {
      laws::Scene scene;
      try {
        scene = laws::load_scene(path);
      } catch (const laws::SceneError& e) {
        throw ParamError("scene", e.what());
      }
      for (const auto& o : scene.obstacles) {
        linear_.push_back({o.x, o.y, 0.0, 0.0, o.safe_radius, 0.0});
        name_next(o.name, "scene", "static", statics_);
      }
      if (p.boolean("scene_moving")) {
        for (const auto& o : scene.moving_obstacles) {
          linear_.push_back({o.x, o.y, o.vx, o.vy, o.safe_radius, o.t_start});
          name_next(o.name, "scene", "moving", movings_);
        }
      }
    }
    const Eigen::MatrixXd& fixed = p.matrix("static");
    const std::vector<std::string> static_names =
        names_given(p, "static_names", fixed.rows(), "static obstacles (one row of static each)");
    for (Eigen::Index r = 0; r < fixed.rows(); ++r) {
      require_positive_radius("static", r, fixed(r, 2));
      linear_.push_back({fixed(r, 0), fixed(r, 1), 0.0, 0.0, fixed(r, 2), 0.0});
      name_next(static_names[static_cast<std::size_t>(r)], "static_names", "static", statics_);
    }
    const Eigen::MatrixXd& moving = p.matrix("moving");
    const std::vector<std::string> moving_names =
        names_given(p, "moving_names", moving.rows(), "moving obstacles (one row of moving each)");
    for (Eigen::Index r = 0; r < moving.rows(); ++r) {
      require_positive_radius("moving", r, moving(r, 4));
      linear_.push_back({moving(r, 0), moving(r, 1), moving(r, 2), moving(r, 3), moving(r, 4), moving(r, 5)});
      name_next(moving_names[static_cast<std::size_t>(r)], "moving_names", "moving", movings_);
    }
    read_paths(p);
    const auto paths = static_cast<Eigen::Index>(paths_.size());
    const std::vector<std::string> path_names =
        names_given(p, "path_names", paths, "path obstacles (one row of path_motion each)");
    int path_index = 0;
    for (Eigen::Index i = 0; i < paths; ++i)
      name_next(path_names[static_cast<std::size_t>(i)], "path_names", "path", path_index);
    const int n = static_cast<int>(linear_.size() + paths_.size());
    const auto capacity = p.integer("capacity");
    if (capacity > 0 && capacity < n) {
      throw ParamError("capacity", "capacity " + std::to_string(capacity) + " is less than the " + std::to_string(n) +
                                       " obstacles given");
    }
    slots_ = capacity > 0 ? static_cast<int>(capacity) : n;
    if (slots_ == 0) {
      throw ParamError("", "no obstacles: give static, moving, paths or a scene with obstacles (or a capacity)");
    }
    read_windows(p);
    // Empty slots are slot<i>, i their slot index (name_next counts i on).
    for (int i = static_cast<int>(names_.size()); i < slots_;) name_next("", "", "slot", i);
    obstacles_ = d.output("obstacles", layouts::obstacles(names_),
                          "one record [x (m), y (m), vx (m/s), vy (m/s), r_safe (m)] per slot, named; r_safe = 0: "
                          "absent");
    count_ = d.output("count", 1, "number of present obstacles");
  }

  void initialize() override { output(Tick{0.0, 0, true}); }

  void output(const Tick& tick) override {
    auto y = out(obstacles_);
    int present = 0;
    for (int i = 0; i < slots_; ++i) {
      ObstacleSample s;
      const auto nl = static_cast<int>(linear_.size());
      if (i < nl) {
        s = linear_[static_cast<std::size_t>(i)].at(tick.t);
      } else if (i < nl + static_cast<int>(paths_.size())) {
        s = paths_[static_cast<std::size_t>(i - nl)].at(tick.t);
      }
      const auto& w = windows_[static_cast<std::size_t>(i)];
      if (!w.empty() && !laws::in_any_window(w, tick.t)) s = {s.x, s.y, 0.0, 0.0, 0.0};
      if (s.r_safe > 0.0) ++present;
      y[5 * i + 0] = s.x;
      y[5 * i + 1] = s.y;
      y[5 * i + 2] = s.vx;
      y[5 * i + 3] = s.vy;
      y[5 * i + 4] = s.r_safe;
    }
    out(count_)[0] = present;
  }

 private:
  // The next slot's name: `given` (from the scene or a *_names parameter, `source`), else the kind and its index
  // among the obstacles of that kind. Record names must differ across the whole port; a clash is blamed on the
  // parameter that gave one of the two names.
  void name_next(const std::string& given, const std::string& source, const char* kind, int& index_of_kind) {
    std::string name = given.empty() ? kind + std::to_string(index_of_kind) : given;
    ++index_of_kind;
    const auto earlier = std::find(names_.begin(), names_.end(), name);
    if (earlier != names_.end()) {
      const std::string& earlier_source = name_sources_[static_cast<std::size_t>(earlier - names_.begin())];
      throw ParamError(given.empty() ? earlier_source : source,
                       "two obstacles are named '" + name + "'; record names must differ");
    }
    names_.push_back(std::move(name));
    name_sources_.push_back(given.empty() ? std::string() : source);
  }

  // The names `param` gives to the `count` obstacles of its kind, "" for each one it leaves unnamed.
  static std::vector<std::string> names_given(const Params& p, const char* param, Eigen::Index count,
                                              const char* what) {
    const std::string& text = p.text(param);
    std::vector<std::string> names = text.empty() ? std::vector<std::string>{} : comma_separated(text);
    if (static_cast<Eigen::Index>(names.size()) > count) {
      throw ParamError(param, std::to_string(names.size()) + " names for " + std::to_string(count) + " " + what);
    }
    for (const std::string& name : names) {
      if (name.empty() || name.find_first_of(" []:.") != std::string::npos ||
          std::isdigit(static_cast<unsigned char>(name[0]))) {
        throw ParamError(param, "'" + name + "' is not a name (letters, digits, '_' and '-', not first a digit)");
      }
    }
    names.resize(static_cast<std::size_t>(count));
    return names;
  }

  void read_paths(const Params& p) {
    const Eigen::MatrixXd& points = p.matrix("paths");
    const Eigen::MatrixXd& motion = p.matrix("path_motion");
    const std::string& end_text = p.text("path_end");
    const laws::PathEnd end = end_text == "loop"      ? laws::PathEnd::loop
                              : end_text == "reverse" ? laws::PathEnd::reverse
                                                      : laws::PathEnd::stop;
    std::vector<std::vector<Eigen::Vector2d>> by_id(static_cast<std::size_t>(motion.rows()));
    for (Eigen::Index r = 0; r < points.rows(); ++r) {
      const double id = points(r, 0);
      if (!(id >= 0.0 && id < static_cast<double>(motion.rows()) && id == std::floor(id))) {
        throw ParamError("paths", row_text(r) + ": path = " + std::to_string(id) +
                                      " is not the index of a row of path_motion (0 .. " +
                                      std::to_string(motion.rows() - 1) + ")");
      }
      by_id[static_cast<std::size_t>(id)].push_back({points(r, 1), points(r, 2)});
    }
    for (Eigen::Index i = 0; i < motion.rows(); ++i) {
      try {
        paths_.emplace_back(by_id[static_cast<std::size_t>(i)], motion(i, 0), motion(i, 1), motion(i, 2), end);
      } catch (const std::invalid_argument& e) {
        throw ParamError("path_motion", "path " + std::to_string(i) + ": " + e.what());
      }
    }
  }

  void read_windows(const Params& p) {
    windows_.assign(static_cast<std::size_t>(slots_), {});
    const Eigen::MatrixXd& w = p.matrix("windows");
    for (Eigen::Index r = 0; r < w.rows(); ++r) {
      const double slot = w(r, 0);
      if (!(slot >= 0.0 && slot < slots_ && slot == std::floor(slot))) {
        throw ParamError("windows", row_text(r) + ": slot = " + std::to_string(slot) + " is not a slot (0 .. " +
                                        std::to_string(slots_ - 1) + ")");
      }
      if (!(w(r, 1) < w(r, 2))) throw ParamError("windows", row_text(r) + ": t_on must be before t_off");
      windows_[static_cast<std::size_t>(slot)].push_back({w(r, 1), w(r, 2)});
    }
  }

  std::vector<LinearMotion> linear_;
  std::vector<PathMotion> paths_;
  std::vector<std::vector<laws::TimeWindow>> windows_;
  int slots_ = 0;
  std::vector<std::string> names_;  // one per slot, the records' names
  std::vector<std::string> name_sources_;  // per slot, the parameter that gave its name ("" for a generated one)
  int statics_ = 0, movings_ = 0;   // obstacles of each kind named so far
  OutputPort obstacles_, count_;
};

BlockType obstacles_type() {
  return {"world.obstacles",
          "Obstacles as one vector [x, y, vx, vy, r_safe] * n: static, constant velocity, or along waypoints.",
          "Positions are exact functions of time (no integration). Slots, in this order: the scene file's static "
          "obstacles, its moving_obstacles (unless scene_moving is false), the rows of `static`, of `moving`, then "
          "one per row of `path_motion`, then empty slots up to `capacity`. Static: fixed. Moving: from (x, y) at "
          "(vx, vy) once t >= t_start, waiting at (x, y) with zero velocity before. Paths: the rows of `paths` with "
          "path = i, in order, are the waypoints of path obstacle i, driven at path_motion[i].speed from its first "
          "waypoint once t >= t_start; at the end it stops, loops (closing segment back to the first point) or "
          "reverses (path_end); its velocity is the speed along the current segment. `windows` rows "
          "{slot, t_on, t_off} make a slot present only in [t_on, t_off) (several rows per slot allowed); an absent "
          "or empty slot reads [x, y, 0, 0, 0] (r_safe = 0 is the convention for 'no obstacle here', as a tracker "
          "with a varying count sends it). count is the number of present slots. Each slot is a record named, in "
          "this order of precedence: by the scene file (its obstacles' `name`), by `static_names`, `moving_names` "
          "and `path_names` (the rows of static, moving and path_motion, in order), "
          "or by its kind and its index among the obstacles of that kind (static0, moving0, path1); empty slots "
          "are slot<i> with i the slot index. The index of static<i> and moving<i> counts the scene's obstacles of "
          "that kind and the named ones too, so naming one row leaves the names of the others as they were. All "
          "record names must differ (a clash is an error at the parameter that gave one of them). Plots, metrics "
          "and logs address them by name: obstacles.obstacles[Moving2].x.",
          {param::matrix("static", Eigen::MatrixXd(0, 3), "m", "static obstacles, rows {x, y, r_safe}")
               .columns_named({"x", "y", "r_safe"}),
           param::matrix("moving", Eigen::MatrixXd(0, 6), "m, m, m/s, m/s, m, s",
                         "constant-velocity obstacles, rows {x, y, vx, vy, r_safe, t_start}")
               .columns_named({"x", "y", "vx", "vy", "r_safe", "t_start"}),
           param::matrix("paths", Eigen::MatrixXd(0, 3), "-, m, m",
                         "waypoints of path obstacles, rows {path, x, y}; path indexes path_motion")
               .columns_named({"path", "x", "y"}),
           param::matrix("path_motion", Eigen::MatrixXd(0, 3), "m/s, m, s",
                         "one row per path obstacle, {speed, r_safe, t_start}")
               .columns_named({"speed", "r_safe", "t_start"}),
           param::choice("path_end", "stop", {"stop", "loop", "reverse"}, "what path obstacles do at their last waypoint"),
           param::path("scene", "", "scene file whose obstacles (and moving_obstacles) come first"),
           param::boolean("scene_moving", true, "also take the scene's moving_obstacles"),
           param::text("static_names", "", "names of the rows of static, comma-separated, in row order "
                                           "(\"Tree1, Tree2\"); unnamed ones (fewer names than rows) are static<i>"),
           param::text("moving_names", "", "names of the rows of moving, comma-separated, in row order; unnamed "
                                           "ones are moving<i>"),
           param::text("path_names", "", "names of the path obstacles, comma-separated, in path order "
                                         "(\"Moving1, Moving2\"); unnamed ones are path<i>"),
           param::matrix("windows", Eigen::MatrixXd(0, 3), "-, s, s",
                         "presence windows, rows {slot, t_on, t_off}: the slot is present only in [t_on, t_off)")
               .columns_named({"slot", "t_on", "t_off"}),
           param::integer("capacity", 0, "number of slots (0: as many as obstacles); extra slots are empty")
               .in(Interval::closed(0, 1000))},
          factory_of<ObstaclesBlock>()};
}

TRELLIS_REGISTER_BLOCK(obstacles_type());

}  // namespace
}  // namespace trellis
