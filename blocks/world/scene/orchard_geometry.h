// Orchard geometry for the monitors: distances from the robot's footprint to tree lines (segments), and
// tree-row crossings of the robot's centre between ticks. Pure functions, no allocation.
#pragma once

#include <Eigen/Core>
#include <span>

#include "blocks/library/types.h"

namespace trellis::laws {

// A tree line (or any segment) from a to b [m].
struct Segment {
  Eigen::Vector2d a{0.0, 0.0};
  Eigen::Vector2d b{0.0, 0.0};
};

// Euclidean distance from p to the closed segment [m]. A degenerate segment (a == b) is a point.
double point_segment_distance(const Eigen::Vector2d& p, const Segment& s) noexcept;

// Signed distance from a point q to an axis-aligned box |x| <= hx, |y| <= hy centred at the origin:
// the distance outside, minus the depth inside [m].
double box_signed_distance(const Eigen::Vector2d& q, double hx, double hy) noexcept;

// Footprint clearance to a segment [m]: the smallest signed distance of the segment's points from the
// footprint, so > 0 is the gap, 0 touching, < 0 overlap (minus the deepest penetration of the segment).
// Circle: point_segment_distance(centre) - radius.
double circle_clearance(const Eigen::Vector2d& centre, double radius, const Segment& s) noexcept;
// Rectangle of length x width centred at the pose, long side along the heading. Exact (no sampling): for a
// segment outside the box the minimum is attained at a segment end or a box corner; inside, the box's signed
// distance along the segment is convex and piecewise linear, so its minimum lies at a segment end or where
// q_x = 0, q_y = 0 or |q_x| - hx = |q_y| - hy.
double rectangle_clearance(const Pose2& pose, double length, double width, const Segment& s) noexcept;

// Which side of the line through s the point p lies on: +1 left of a->b, -1 right, 0 on the line.
int side_of(const Segment& s, const Eigen::Vector2d& p) noexcept;

// Whether the closed segments [p0, p1] and s share a point.
bool segments_intersect(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Segment& s) noexcept;

// Tree-row crossings of one move of the robot's centre from `from` to `to` (one tick). `sides` holds, per
// line, the last non-zero side the centre was on (0: not known yet) and is updated. A crossing of line i is
// counted when the side changes and the move touches the segment, so a centre that stops exactly on a line
// and goes on counts once, one that comes back counts zero, and going round the end of a line counts zero.
// Returns the number of crossings of this move. Non-finite points count nothing and leave `sides` unchanged.
int count_crossings(std::span<const Segment> lines, const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                    std::span<double> sides) noexcept;

}  // namespace trellis::laws
