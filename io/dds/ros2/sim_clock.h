// Simulated ROS time for this process: the time that rosgraph_msgs/Clock samples on /clock carry (a simulator, or
// `ros2 bag play --clock`), as ROS 2 nodes use it with use_sim_time. dds.clock_reader turns it on while it runs
// and sets it from each valid sample; while it is on, every "ROS now" of the DDS blocks is the bag's time: the
// stamps writers put in headers (blocks::ros_now_ns) and the reference against which readers judge a header
// stamp's delay (max_delay). docs/dds.md, "Simulated time (/clock)".
//
// Before the first clock sample, ROS time is 0 (ROS 2's convention, for stamps), and the delay reference is +inf,
// so that with max_delay > 0 every stamped sample is judged late until the clock is known: fail safe.
#pragma once

#include <cstdint>

namespace trellis::dds::ros2 {

// Sim time is on while at least one holder (a clock reader) is registered.
void acquire_sim_time() noexcept;
void release_sim_time() noexcept;
bool sim_time_active() noexcept;
// The newest clock sample (ns since the epoch of the clock's source). Clears "unknown".
void set_sim_time_ns(std::int64_t ns) noexcept;

// ROS time now: the sim time when active (0 before the first clock sample), else `wall_ns` (CLOCK_REALTIME).
std::int64_t ros_time_ns(std::int64_t wall_ns) noexcept;
// The reference for judging a header stamp's delay, in seconds: the sim time when active (+inf before the first
// clock sample), else wall_ns.
double delay_reference_s(std::int64_t wall_ns) noexcept;

}  // namespace trellis::dds::ros2

namespace trellis::dds::ros2 {
// CLOCK_REALTIME in ns since the epoch (never the sim time).
std::int64_t realtime_ns() noexcept;
}  // namespace trellis::dds::ros2
