// Scene files: the orchard description that graphs, plots and the world blocks share (docs/yaml-reference.md,
// "Scene files"; the LIDO site is graphs/orchards/lido*.yaml, docs/paper.md "The orchard").
//
//   tree_rows:          [[x0, y0, x1, y1], ...]         tree lines as segments [m]
//   obstacles:          [{name, x, y, radius, safe_radius}, ...]     static obstacles [m]
//   moving_obstacles:   [{name, x, y, vx, vy, radius, safe_radius, t_start}, ...]
//                       constant velocity [m/s] from (x, y) once t >= t_start [s]
//   aisle_centres:      [y, ...]  (informative)
//   reference:          a waypoint CSV next to the scene file (informative)
// radius defaults to 0.1 m (the 0.2 m cones), safe_radius to 0.6 m (Table III), t_start to 0. Other keys
// (name, description, notes) are allowed and ignored. Load-time code: allocates and throws.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/world/scene/orchard_geometry.h"

namespace trellis::laws {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SceneObstacle {
  std::string name;
  double x = 0.0, y = 0.0;
  double vx = 0.0, vy = 0.0;  // moving obstacles only
  double radius = 0.1;
  double safe_radius = 0.6;
  double t_start = 0.0;       // moving obstacles only
};

struct Scene {
  std::vector<Segment> tree_rows;
  bool lists_tree_rows = false;  // the file has a tree_rows key (`tree_rows: []` is an open field)
  std::vector<SceneObstacle> obstacles;         // static
  std::vector<SceneObstacle> moving_obstacles;  // constant velocity
  std::vector<double> aisle_centres;
  std::string reference;  // as written in the file ("" if none)
};

// Parses scene YAML; `source` names it in messages ("file:line:column: what was found; what was expected").
Scene parse_scene(const std::string& yaml_text, const std::string& source);
// Reads a scene file. Throws SceneError (also when the file cannot be read).
Scene load_scene(const std::string& path);

}  // namespace trellis::laws
