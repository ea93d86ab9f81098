#include "blocks/monitor/monitors.h"

#include <cmath>

namespace trellis::laws {

double position_error_norm(double x, double y, double x_d, double y_d) noexcept { return std::hypot(x - x_d, y - y_d); }

NearestObstacle nearest_obstacle(const Eigen::Vector2d& p, std::span<const double> obstacles) noexcept {
  NearestObstacle best;
  const std::size_t n = obstacles.size() / 5;
  for (std::size_t i = 0; i < n; ++i) {
    const double* o = obstacles.data() + 5 * i;
    const double r = o[4];
    if (!(r > 0.0) || !std::isfinite(r) || !std::isfinite(o[0]) || !std::isfinite(o[1])) continue;
    const double dx = p.x() - o[0], dy = p.y() - o[1];
    const double d = std::hypot(dx, dy);
    const double c = d - r;
    if (best.index < 0 || c < best.clearance) {
      best.index = static_cast<int>(i);
      best.distance = d;
      best.clearance = c;
      best.q = dx * dx + dy * dy - r * r;
    }
  }
  return best;
}

double dis2obs(bool cbf_active, const NearestObstacle& nearest) noexcept {
  return cbf_active && nearest.index >= 0 ? nearest.q : 0.0;
}

bool exceeds(double value, double limit) noexcept { return std::abs(value) > limit; }

}  // namespace trellis::laws
