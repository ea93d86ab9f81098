// The pose assembly of the Husky's localisation (Sec. IV-F): the paper's "simple custom ROS node" that combines
// the RTK GNSS position with the IMU heading through a fixed transform, without filtering, and the freshness
// rules that decide when the pose is stale. It runs on the robot: the sensors are the world's in simulation
// (blocks/world/sensors) and drivers or DDS readers when deployed.
//
// Pure functions, no allocation, no state: pose_assembly_block.cpp keeps the held values and the timing. Frames
// as in Fig. 2; the lever arm is in the body frame (blocks/library/lever_arm.h).
#pragma once

#include <Eigen/Core>

#include "blocks/library/held_sample.h"
#include "blocks/library/types.h"

namespace trellis::laws {

// The staleness verdict of the pose: stale when either source is not fresh (is_fresh, held_sample.h).
bool pose_is_stale(double gnss_age, double gnss_deadline, double imu_age, double imu_deadline) noexcept;

// The pose from the antenna position and the IMU heading: psi = wrap(heading + heading_offset),
// (x, y) = antenna - R(psi) a (the fixed transform of Sec. IV-F).
Pose2 assemble_pose(const Eigen::Vector2d& antenna, double heading, double heading_offset,
                    const Eigen::Vector2d& lever_arm) noexcept;

}  // namespace trellis::laws
