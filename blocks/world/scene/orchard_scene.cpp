#include "blocks/world/scene/orchard_scene.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <optional>
#include <sstream>

#include "runtime/input_file.h"

namespace trellis::laws {
namespace {

std::string where(const std::string& source, const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return source;
  return source + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

[[noreturn]] void fail(const std::string& source, const YAML::Node& n, const std::string& what) {
  throw SceneError(where(source, n) + ": " + what);
}

double number(const std::string& source, const YAML::Node& n, const std::string& what) {
  double v = 0.0;
  bool ok = n.IsScalar();
  if (ok) {
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok || !std::isfinite(v)) {
    fail(source, n, what + " is " + (n.IsScalar() ? "'" + n.Scalar() + "'" : std::string("not a number")) +
                        "; expected a finite number");
  }
  return v;
}

SceneObstacle obstacle(const std::string& source, const YAML::Node& o, bool moving) {
  if (!o.IsMap()) fail(source, o, "an obstacle is not a map; expected {name, x, y, radius, safe_radius}");
  SceneObstacle ob;
  for (const auto& kv : o) {
    const std::string key = kv.first.as<std::string>();
    const bool known = key == "name" || key == "x" || key == "y" || key == "radius" || key == "safe_radius" ||
                       (moving && (key == "vx" || key == "vy" || key == "t_start"));
    if (!known) {
      fail(source, kv.first,
           "unknown obstacle key '" + key + "'; expected " +
               (moving ? "name, x, y, vx, vy, radius, safe_radius, t_start" : "name, x, y, radius, safe_radius"));
    }
  }
  if (o["name"]) ob.name = o["name"].as<std::string>();
  if (!o["x"] || !o["y"]) fail(source, o, "obstacle '" + ob.name + "' needs x and y");
  ob.x = number(source, o["x"], "x");
  ob.y = number(source, o["y"], "y");
  if (o["radius"]) ob.radius = number(source, o["radius"], "radius");
  if (o["safe_radius"]) ob.safe_radius = number(source, o["safe_radius"], "safe_radius");
  if (!(ob.radius >= 0.0)) fail(source, o["radius"], "radius must be >= 0");
  if (!(ob.safe_radius > 0.0)) fail(source, o["safe_radius"], "safe_radius must be > 0");
  if (moving) {
    if (o["vx"]) ob.vx = number(source, o["vx"], "vx");
    if (o["vy"]) ob.vy = number(source, o["vy"], "vy");
    if (o["t_start"]) ob.t_start = number(source, o["t_start"], "t_start");
  }
  return ob;
}

}  // namespace

Scene parse_scene(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw SceneError(source + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": " + e.msg);
  }
  if (!root.IsMap()) throw SceneError(source + ": a scene file is a map with tree_rows and obstacles");
  Scene scene;
  if (const YAML::Node rows = root["tree_rows"]) {
    if (!rows.IsSequence()) fail(source, rows, "tree_rows is not a list; expected [[x0, y0, x1, y1], ...]");
    scene.lists_tree_rows = true;
    for (const YAML::Node& row : rows) {
      if (!row.IsSequence() || row.size() != 4) fail(source, row, "a tree row is not [x0, y0, x1, y1]");
      scene.tree_rows.push_back({{number(source, row[0], "x0"), number(source, row[1], "y0")},
                                 {number(source, row[2], "x1"), number(source, row[3], "y1")}});
    }
  }
  for (const char* key : {"obstacles", "moving_obstacles"}) {
    const YAML::Node list = root[key];
    if (!list) continue;
    if (!list.IsSequence()) fail(source, list, std::string(key) + " is not a list of maps");
    const bool moving = std::string(key) == "moving_obstacles";
    for (const YAML::Node& o : list) (moving ? scene.moving_obstacles : scene.obstacles).push_back(obstacle(source, o, moving));
  }
  if (const YAML::Node a = root["aisle_centres"]) {
    if (!a.IsSequence()) fail(source, a, "aisle_centres is not a list of numbers");
    for (const YAML::Node& y : a) scene.aisle_centres.push_back(number(source, y, "an aisle centre"));
  }
  if (const YAML::Node r = root["reference"]) scene.reference = r.as<std::string>();
  return scene;
}

Scene load_scene(const std::string& path) {
  std::string why;
  const std::optional<std::string> text = read_input_file(path, why);
  if (!text) throw SceneError("cannot read the scene file: " + why);
  return parse_scene(*text, path);
}

}  // namespace trellis::laws
