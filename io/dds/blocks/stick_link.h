// The operator's stick link as the robot judges it (dds.remote_stick): which Joy samples of a tick may drive the
// robot. Pure functions and plain state, no clock and no DDS calls: the block reads the clocks and the matched
// writers. docs/deploy.md, "The stick link"; the equation labels (S1..S4) are that section's.
#pragma once

#include <cstddef>
#include <cstdint>

namespace trellis::dds::blocks {

// Why a Joy sample was refused beyond the fail-safe's own verdicts (failsafe::RejectCounts counts non-finite,
// out-of-range, malformed and late samples).
struct LinkRejectCounts {
  std::uint64_t foreign = 0;   // from a writer other than the bound operator (or with another frame_id)
  std::uint64_t oversize = 0;  // more axes or buttons than a joystick has
  std::uint64_t future = 0;    // stamped further ahead of the robot's clock than max_future
  std::uint64_t total() const noexcept { return foreign + oversize + future; }
};

// (S1) A Joy fits when n_axes <= max_axes and n_buttons <= max_buttons.
bool joy_fits(std::size_t n_axes, std::size_t n_buttons, std::size_t max_axes, std::size_t max_buttons) noexcept;

// (S2) The stamp window: a stamp t_s is in time at the receiver's time t_now when
//   t_now - max_delay <= t_s <= t_now + max_future,
// each side off when its limit is <= 0. Both times are ROS time (CLOCK_REALTIME, s since the epoch) of two machines:
// the window includes their clock offset, so it needs clocks synchronised well inside max_future (chrony/PTP).
enum class StampVerdict : std::uint8_t { in_time, late, future, non_finite };
StampVerdict check_stamp_window(double stamp_s, double now_s, double max_delay_s, double max_future_s) noexcept;

// The operator the robot listens to: the writer (DDS publication handle) of the first valid Joy.
struct OperatorBinding {
  bool bound = false;
  std::uint64_t writer = 0;   // dds_instance_handle_t of the bound writer
  double last_valid_s = 0.0;  // monotonic time of its last valid sample
  std::uint64_t binds = 0;    // how often a writer was bound (1 + re-binds)
};

// (S3) A sample from `writer` speaks for the operator when no writer is bound yet, or it is the bound one.
bool from_operator(const OperatorBinding& b, std::uint64_t writer) noexcept;

// (S4) The binding is released (the next valid sample binds its writer) when re-binding is on (rebind_after > 0),
// DDS no longer matches the bound writer (it was deleted, or its lease expired), and it has sent no valid sample
// for rebind_after seconds: a station that restarted gets a new writer and must be able to take over, while a
// foreign writer can never displace an operator whose station is still there (even paused, SIGSTOP).
bool may_rebind(const OperatorBinding& b, bool bound_writer_matched, double now_s, double rebind_after_s) noexcept;

// A log line at most every `interval_s` of monotonic time, summing what was rejected since the previous line.
class RejectionLog {
 public:
  explicit RejectionLog(double interval_s) noexcept : interval_s_(interval_s) {}
  // Called once per tick with the totals so far; writes one line to stderr (no allocation) when the interval has
  // passed since the last line and something new was rejected.
  void maybe_write(const char* what, std::uint64_t rejected_total, std::uint64_t foreign, double now_s) noexcept;
  std::uint64_t lines() const noexcept { return lines_; }

 private:
  double interval_s_;
  double last_line_s_ = -1e300;
  std::uint64_t reported_total_ = 0, reported_foreign_ = 0, lines_ = 0;
};

}  // namespace trellis::dds::blocks
