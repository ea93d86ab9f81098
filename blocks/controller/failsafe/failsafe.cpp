#include "blocks/controller/failsafe/failsafe.h"

#include <algorithm>
#include <cmath>

namespace trellis::failsafe {

double sample_age(bool has_sample, double now_s, double received_s) noexcept {
  if (!has_sample) return kInf;
  return now_s - received_s;
}

const char* to_string(Verdict v) noexcept {
  switch (v) {
    case Verdict::accepted:
      return "accepted";
    case Verdict::non_finite:
      return "non_finite";
    case Verdict::out_of_range:
      return "out_of_range";
    case Verdict::malformed:
      return "malformed";
    case Verdict::late:
      return "late";
  }
  return "?";
}

void RejectCounts::add(Verdict v) noexcept {
  switch (v) {
    case Verdict::accepted:
      break;
    case Verdict::non_finite:
      ++non_finite;
      break;
    case Verdict::out_of_range:
      ++out_of_range;
      break;
    case Verdict::malformed:
      ++malformed;
      break;
    case Verdict::late:
      ++late;
      break;
  }
}

bool all_finite(std::span<const double> values) noexcept {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}
bool all_finite(std::span<const float> values) noexcept {
  return std::all_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); });
}

double yaw_of_quaternion(double qx, double qy, double qz, double qw) noexcept {
  return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

Verdict check_pose(double x, double y, double z, double qx, double qy, double qz, double qw,
                   const PoseLimits& limits, PlanarPose& out) noexcept {
  const double v[7] = {x, y, z, qx, qy, qz, qw};
  if (!all_finite(v)) return Verdict::non_finite;
  if (std::abs(x) > limits.max_abs_xy || std::abs(y) > limits.max_abs_xy || std::abs(z) > limits.max_abs_z)
    return Verdict::out_of_range;
  const double norm = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
  if (norm == 0.0) return Verdict::malformed;  // the all-zero quaternion of an unset field
  if (std::abs(norm - 1.0) > limits.quaternion_norm_tolerance) return Verdict::out_of_range;
  out.x = x;
  out.y = y;
  out.psi = yaw_of_quaternion(qx / norm, qy / norm, qz / norm, qw / norm);
  return Verdict::accepted;
}

Verdict check_twist(std::span<const double, 6> linear_angular, const TwistLimits& limits) noexcept {
  if (!all_finite(linear_angular)) return Verdict::non_finite;
  if (std::abs(linear_angular[0]) > limits.max_abs_u || std::abs(linear_angular[5]) > limits.max_abs_r)
    return Verdict::out_of_range;
  return Verdict::accepted;
}

Verdict check_stick(std::span<const float> axes, const StickAxes& config, double& u_joy, double& r_joy) noexcept {
  if (config.axis_u < 0 || config.axis_r < 0 || static_cast<std::size_t>(config.axis_u) >= axes.size() ||
      static_cast<std::size_t>(config.axis_r) >= axes.size())
    return Verdict::malformed;
  if (!all_finite(axes)) return Verdict::non_finite;
  const double u = axes[static_cast<std::size_t>(config.axis_u)];
  const double r = axes[static_cast<std::size_t>(config.axis_r)];
  const double bound = 1.0 + config.tolerance;
  if (std::abs(u) > bound || std::abs(r) > bound) return Verdict::out_of_range;
  u_joy = config.sign_u * std::clamp(u, -1.0, 1.0);
  r_joy = config.sign_r * std::clamp(r, -1.0, 1.0);
  return Verdict::accepted;
}

Verdict check_obstacle(double x, double y, double vx, double vy, double radius,
                       const ObstacleLimits& limits) noexcept {
  const double v[5] = {x, y, vx, vy, radius};
  if (!all_finite(v)) return Verdict::non_finite;
  if (std::abs(x) > limits.max_abs_xy || std::abs(y) > limits.max_abs_xy) return Verdict::out_of_range;
  if (std::abs(vx) > limits.max_speed || std::abs(vy) > limits.max_speed) return Verdict::out_of_range;
  if (radius < 0.0 || radius > limits.max_radius) return Verdict::out_of_range;
  return Verdict::accepted;
}

Verdict check_force_feedback(double pitch, double roll, double pitch_stiffness, double roll_stiffness,
                             double tolerance) noexcept {
  const double v[4] = {pitch, roll, pitch_stiffness, roll_stiffness};
  if (!all_finite(v)) return Verdict::non_finite;
  const double bound = 1.0 + tolerance;
  if (std::abs(pitch) > bound || std::abs(roll) > bound) return Verdict::out_of_range;
  if (pitch_stiffness < 0.0 || roll_stiffness < 0.0) return Verdict::out_of_range;
  return Verdict::accepted;
}

Verdict check_delay(double stamp_s, double now_s, double max_delay_s) noexcept {
  if (!(max_delay_s > 0.0)) return Verdict::accepted;
  if (!std::isfinite(stamp_s)) return Verdict::non_finite;
  return now_s - stamp_s > max_delay_s ? Verdict::late : Verdict::accepted;
}

StickDecision stick_failsafe(bool link_ok, double u_joy, double r_joy, double target_u, double target_r,
                             LinkLossAction action) noexcept {
  StickDecision d;
  if (link_ok) {
    d.u_joy = u_joy;
    d.r_joy = r_joy;
    return d;
  }
  d.released = true;
  if (!std::isfinite(target_u) || !std::isfinite(target_r)) {
    d.stop = true;  // nothing sensible to follow
    return d;
  }
  // Released: the stick reads exactly as its force-feedback target, so V_h = 0 and the blend gives u = u_a.
  d.u_joy = target_u;
  d.r_joy = target_r;
  d.stop = action == LinkLossAction::stop;
  return d;
}

std::uint32_t stop_mask(std::span<const double> stop) noexcept {
  std::uint32_t mask = 0;
  const std::size_t n = std::min<std::size_t>(stop.size(), 32);
  for (std::size_t i = 0; i < n; ++i)
    if (stop[i] != 0.0) mask |= (1u << i);  // NaN != 0: a NaN stop signal stops
  return mask;
}

GateResult gate_command(double u, double r, std::uint32_t stop_reasons, const CommandLimits& limits) noexcept {
  GateResult g;
  g.stop_reasons = stop_reasons;
  g.non_finite = !std::isfinite(u) || !std::isfinite(r);
  if (stop_reasons != 0 || g.non_finite) {
    g.stopped = true;
    return g;  // u = r = 0
  }
  g.u = std::clamp(u, -limits.max_abs_u, limits.max_abs_u);
  g.r = std::clamp(r, -limits.max_abs_r, limits.max_abs_r);
  g.saturated = g.u != u || g.r != r;
  return g;
}

void ConditionLog::record(bool now_active, double t_s, double dt_s) noexcept {
  if (now_active) {
    if (!active) {
      ++events;
      if (first_at_s < 0.0) first_at_s = t_s;
    }
    active_time_s += dt_s;
  }
  active = now_active;
}

}  // namespace trellis::failsafe
