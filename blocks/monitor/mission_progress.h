// Mission progress and passage for monitor.mission_progress: how far along the mission path the robot has come,
// and whether an obstacle leaves the robot's footprint a way past it. Pure functions, no allocation after the
// path is built. Definitions (docs/campaigns.md, "Safety campaigns"):
//
// - Progress: the arc length of the point of the mission path (the reference's waypoint polyline) nearest to the
//   robot's centre, searched only on the part of the path within a window around the progress so far, so that a
//   neighbouring aisle (the serpentine's next leg, 2.7 m across but 25 m or more further along) is never taken
//   for progress.
// - Passage beside an obstacle: on the left and on the right of the path's direction at the obstacle, the corridor
//   left for the robot's centre between the obstacle's safe circle and the nearest other boundary on that side, at
//   most `open_gap`. A safe circle already bounds the centre (its radius holds the robot's half-width), so another
//   safe circle narrows the corridor by its own radius only; a tree line must stay clear of the footprint, so it
//   narrows the corridor by the footprint's half-width too (the least the footprint needs, aligned with the way
//   through). A passage exists when either corridor is at least `min_corridor` wide.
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

// The corridors for the robot's centre beside one obstacle's safe circle, to the left and right of the direction
// `tangent` [m] (negative: none), each at most open_gap (nothing nearer on that side).
struct PassageGaps {
  double left = 0.0, right = 0.0;
};
// `others` are the other obstacles' safe circles (the obstacle itself must not be among them); `half_width` is
// the footprint's half-width, kept from the tree lines. A boundary whose nearest point lies exactly on the line
// through the centre along `tangent` narrows both sides.
PassageGaps passage_gaps(const Circle& obstacle, const Eigen::Vector2d& tangent, std::span<const Segment> rows,
                         std::span<const Circle> others, double half_width, double open_gap) noexcept;

inline bool passage_exists(const PassageGaps& g, double min_corridor) noexcept {
  return g.left >= min_corridor || g.right >= min_corridor;
}

}  // namespace trellis::laws
