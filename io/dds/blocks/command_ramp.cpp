#include "io/dds/blocks/command_ramp.h"

#include <algorithm>

namespace trellis::dds::blocks {

double ramp_axis(double v, double v_base, double max_accel, double dt) noexcept {
  if (!(max_accel > 0.0)) return v;
  const double step = max_accel * std::max(dt, 0.0);
  return std::clamp(v, std::min(0.0, v_base) - step, std::max(0.0, v_base) + step);  // (R1)
}

double base_holds(double last_sent, double since_last_send_s, double base_timeout_s) noexcept {
  return since_last_send_s <= base_timeout_s ? last_sent : 0.0;  // (R2)
}

}  // namespace trellis::dds::blocks
