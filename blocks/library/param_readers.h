// Load-time helpers for block constructors: reading vector and matrix parameters with named columns into plain
// structs, with cross-field checks reported as ParamError. Used by world blocks (world.obstacles, sensors.*,
// monitor.*) and the pose assembly. Header-only; may allocate and throw (never call it from a hook).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "blocks/library/time_window.h"
#include "runtime/param.h"

namespace trellis::param_readers {

// Rows {t_start, t_end} of a window matrix; each needs t_start < t_end.
inline std::vector<laws::TimeWindow> time_windows(const Params& p, const std::string& name) {
  const Eigen::MatrixXd& m = p.matrix(name);
  std::vector<laws::TimeWindow> windows;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    if (!(m(r, 0) < m(r, 1))) {
      throw ParamError(name, "row " + std::to_string(r) + ": t_start = " + std::to_string(m(r, 0)) +
                                 " must be before t_end = " + std::to_string(m(r, 1)));
    }
    windows.push_back({m(r, 0), m(r, 1)});
  }
  return windows;
}

inline Eigen::Vector2d vector2(const Params& p, const std::string& name) {
  const std::vector<double>& v = p.vector(name);
  return {v[0], v[1]};
}

}  // namespace trellis::param_readers
