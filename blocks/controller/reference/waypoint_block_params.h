#pragma once
// The waypoint parameters shared by the blocks that sample the reference trajectory (reference.waypoints and
// reference.waypoints_horizon): their declarations, and the reference they build. Configure-time only.

#include <string>
#include <vector>

#include "blocks/library/waypoint_csv.h"
#include "blocks/controller/reference/waypoint_reference.h"
#include "runtime/param_table.h"
#include "runtime/param.h"

namespace trellis::wrappers {

// 'waypoints' (inline rows) or 'file' (CSV), 'offset', and the path parameters of laws::ReferencePathParams.
inline std::vector<ParamSpec> waypoint_reference_params() {
  std::vector<ParamSpec> params{
      param::matrix("waypoints", Eigen::MatrixXd(0, 2), "m",
                    "waypoints as rows [x, y] (or {x: .., y: ..}), world frame; at least 2. Give this or 'file'")
          .columns_named({"x", "y"}),
      param::path("file", "", "CSV file of waypoints, one 'x,y' per line ('#' comments, optional header); "
                              "give this or 'waypoints'"),
      param::vector("offset", {0.0, 0.0}, "m", "[dx, dy] added to every waypoint (Exp 1 starts the reference at (0, 10))")
          .size(2)};
  append_param_specs<laws::ReferencePathParams>(params);
  return params;
}

// The waypoints from the inline matrix or the CSV file (exactly one of them), shifted by `offset`.
inline std::vector<laws::Waypoint> waypoints_of(const Params& p) {
  const Eigen::MatrixXd& inline_points = p.matrix("waypoints");
  const std::string& file = p.text("file");
  if (inline_points.rows() > 0 && !file.empty())
    throw ParamError("file", "give the waypoints either inline ('waypoints') or as a CSV file ('file'), not both");
  std::vector<laws::Waypoint> points;
  if (!file.empty()) {
    try {
      points = laws::read_waypoints_csv(file);
    } catch (const laws::WaypointFileError& e) {
      throw ParamError("file", e.what());  // "file:line: what was found; what was expected"
    }
  } else {
    if (inline_points.rows() == 0)
      throw ParamError("waypoints", "no waypoints: give 'waypoints' as rows [x, y] (at least 2) or 'file' as a CSV path");
    for (Eigen::Index i = 0; i < inline_points.rows(); ++i)
      points.push_back(laws::Waypoint{inline_points(i, 0), inline_points(i, 1)});
  }
  const std::vector<double>& offset = p.vector("offset");
  for (auto& w : points) {
    w.x += offset[0];
    w.y += offset[1];
  }
  return points;
}

inline laws::WaypointReference reference_of(const Params& p) {
  laws::ReferencePathParams path;
  read_fields(p, path);
  const std::vector<laws::Waypoint> points = waypoints_of(p);
  try {
    return laws::WaypointReference(points, path);
  } catch (const std::invalid_argument& e) {
    // Fewer than 2 points or two consecutive equal points (the CSV reader already names the line of the latter).
    throw ParamError(p.text("file").empty() ? "waypoints" : "file", e.what());
  }
}

}  // namespace trellis::wrappers
