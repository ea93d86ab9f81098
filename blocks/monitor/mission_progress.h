// Mission progress and passage for monitor.mission_progress: how far along the mission path the robot has come,
// and whether an obstacle leaves the robot's footprint a way past it. Pure functions, no allocation after the
// path is built. Definitions (docs/campaigns.md, "Safety campaigns"):
//
// - Progress: the arc length of the point of the mission path (the reference's waypoint polyline) nearest to the
//   robot's centre, searched only on the part of the path within a window around the progress so far, so that a
//   neighbouring aisle (the serpentine's next leg, 2.7 m across but 25 m or more further along) is never taken
//   for progress.
// - Passage beside an obstacle: on the left and on the right of the path's direction at the obstacle, the gap
//   between its safe circle and the nearest other boundary on that side (a tree line's closest point, another
//   obstacle's safe circle), at most `open_gap`. A passage exists when either gap is at least the footprint's
//   width: the narrowest a 1 m x 1 m footprint needs, aligned with the way through.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "blocks/world/scene/orchard_geometry.h"

namespace trellis::laws {

// The nearest point of a part of the path.
struct PathPoint {
  double s = 0.0;         // arc length from the path's start [m]
  double distance = 0.0;  // from the point projected [m]
  Eigen::Vector2d tangent{1.0, 0.0};  // unit direction of the segment it lies on
};

class MissionPath {
 public:
  // Throws std::invalid_argument for fewer than 2 points or a zero-length segment.
  explicit MissionPath(std::vector<Eigen::Vector2d> points);

  double length() const noexcept { return cumulative_.back(); }
  // The point nearest to p among the path's points with arc length in [s_from, s_to] (clamped to the path).
  PathPoint nearest(const Eigen::Vector2d& p, double s_from, double s_to) const noexcept;

 private:
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> cumulative_;  // arc length at each point
};

// A safe circle [m].
struct Circle {
  Eigen::Vector2d centre{0.0, 0.0};
  double radius = 0.0;
};

// The free gaps beside one obstacle's safe circle, to the left and right of the direction `tangent` [m], each
// at most open_gap (nothing nearer on that side).
struct PassageGaps {
  double left = 0.0, right = 0.0;
};
// `others` are the other obstacles' safe circles (the obstacle itself must not be among them); a boundary whose
// nearest point lies exactly on the line through the centre along `tangent` narrows both sides.
PassageGaps passage_gaps(const Circle& obstacle, const Eigen::Vector2d& tangent, std::span<const Segment> rows,
                         std::span<const Circle> others, double open_gap) noexcept;

inline bool passage_exists(const PassageGaps& g, double footprint_width) noexcept {
  return g.left >= footprint_width || g.right >= footprint_width;
}

}  // namespace trellis::laws
