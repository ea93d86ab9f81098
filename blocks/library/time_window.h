// Half-open time windows [start, end): when a simulated fault is on (GNSS outage, RTK float, IMU dropout) or an
// obstacle is present. Shared by world blocks and their parameter readers.
#pragma once

#include <span>

namespace trellis::laws {

// A half-open time interval [start, end) [s].
struct TimeWindow {
  double start = 0.0;
  double end = 0.0;
};

// Whether t lies in any of the windows.
inline bool in_any_window(std::span<const TimeWindow> windows, double t) noexcept {
  for (const TimeWindow& w : windows) {
    if (t >= w.start && t < w.end) {
      return true;
    }
  }
  return false;
}

}  // namespace trellis::laws
