#pragma once
// The structured signals that several folders of blocks exchange (runtime/signal_layout.h): declared once, so
// that a producer and its consumers agree by construction and the compiler checks every wire between them.

#include <string>
#include <vector>

#include "runtime/signal_layout.h"

namespace trellis::layouts {

// A robot pose [x (m), y (m), psi (rad)].
inline SignalLayout pose() { return SignalLayout::named({"x", "y", "psi"}); }

// An obstacle list: one record [x (m), y (m), vx (m/s), vy (m/s), r_safe (m)] per slot, r_safe <= 0 marking an
// empty slot. Producers name their records; consumers pass no names (the count comes from the wire).
inline SignalLayout obstacles(std::vector<std::string> names = {}) {
  return SignalLayout::records_of({"x", "y", "vx", "vy", "r_safe"}, std::move(names));
}

// An obstacle list of n slots that carry no names of their own (a DDS message, empty capacity), named
// slot0..slot<n-1>.
inline SignalLayout obstacle_slots(int n) {
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back("slot" + std::to_string(i));
  return obstacles(std::move(names));
}

// The NMPC's reference window: the stage period T_s (s), then one record per stage k = 0..N of the reference
// [x_d (m), y_d (m), psi_d (rad), u_d (m/s), r_d (rad/s)], named stage0..stageN.
inline SignalLayout reference_window(int stages = 0) {
  std::vector<std::string> names;
  for (int k = 0; k < stages; ++k) names.push_back("stage" + std::to_string(k));
  return SignalLayout::records_of({"x_d", "y_d", "psi_d", "u_d", "r_d"}, std::move(names)).with_header({"T_s"});
}

}  // namespace trellis::layouts
