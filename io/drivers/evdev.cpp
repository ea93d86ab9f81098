#include "io/drivers/evdev.h"

#include <algorithm>
#include <cmath>

namespace trellis::drivers::evdev {

double normalise_axis(double raw, const AxisCalibration& c) noexcept {
  if (!std::isfinite(raw) || !(c.max > c.min)) return 0.0;
  const double centre = 0.5 * (c.min + c.max), half = 0.5 * (c.max - c.min);
  double x = std::clamp((raw - centre) / half, -1.0, 1.0);
  const double d = std::clamp(c.dead_zone, 0.0, 0.999);
  const double m = std::abs(x);
  x = m <= d ? 0.0 : std::copysign((m - d) / (1.0 - d), x);
  x = std::clamp(x, -1.0, 1.0);
  return c.invert ? -x : x;
}

bool axis_in_range(double raw, const AxisCalibration& c) noexcept {
  const double slack = c.tolerance * (c.max - c.min);
  return raw >= c.min - slack && raw <= c.max + slack;
}

void JoystickState::on_event(const input_event& e) noexcept {
  ++counts_.events;
  switch (e.type) {
    case EV_SYN:
      if (e.code == SYN_REPORT) {
        if (dropping_) {
          dropping_ = false;
          resync_ = true;
          pending_ = committed_;
        } else {
          commit();
        }
      } else if (e.code == SYN_DROPPED) {
        ++counts_.syn_dropped;
        dropping_ = true;
        pending_ = committed_;
      } else if (e.code > SYN_MAX) {
        ++counts_.rejected;
      }
      return;
    case EV_ABS:
      if (e.code > ABS_MAX) {
        ++counts_.rejected;
        return;
      }
      if (dropping_) return;
      if (e.code == config_.axis_u) {
        if (!axis_in_range(e.value, config_.u)) ++counts_.out_of_range;
        pending_.raw_u = e.value;
      } else if (e.code == config_.axis_r) {
        if (!axis_in_range(e.value, config_.r)) ++counts_.out_of_range;
        pending_.raw_r = e.value;
      }
      return;
    case EV_KEY:
      if (e.code > KEY_MAX || e.value < 0 || e.value > 2) {  // 0 up, 1 down, 2 autorepeat
        ++counts_.rejected;
        return;
      }
      if (dropping_) return;
      if (e.code == config_.deadman_button) pending_.deadman = e.value != 0;
      if (e.code == config_.estop_button) pending_.estop = e.value != 0;
      return;
    case EV_REL:
    case EV_MSC:
    case EV_SW:
    case EV_LED:
    case EV_SND:
    case EV_REP:
    case EV_FF:
    case EV_PWR:
    case EV_FF_STATUS:
      return;  // valid, not read
    default:
      ++counts_.rejected;
      return;
  }
}

void JoystickState::commit() noexcept {
  const bool deadman_was_down = committed_.deadman;
  committed_ = pending_;
  ++counts_.frames;
  if (committed_.estop) {
    if (config_.estop_latch) estop_latched_ = true;
    estop_seen_up_ = false;
  } else {
    estop_seen_up_ = true;
  }
  if (estop_latched_ && estop_seen_up_) {
    const bool deadman_pressed = config_.deadman_button >= 0 && committed_.deadman && !deadman_was_down;
    if (deadman_pressed || config_.deadman_button < 0) estop_latched_ = false;
  }
}

void JoystickState::set_state(double raw_u, double raw_r, bool deadman_down, bool estop_down) noexcept {
  // What the device reports now. No rising edge comes from a resynchronisation, so it never clears a latched
  // e-stop; an e-stop that is down latches as a pressed one does.
  pending_ = committed_ = Snapshot{raw_u, raw_r, deadman_down, estop_down};
  if (estop_down) {
    if (config_.estop_latch) estop_latched_ = true;
    estop_seen_up_ = false;
  } else {
    estop_seen_up_ = true;
    if (estop_latched_ && config_.deadman_button < 0) estop_latched_ = false;
  }
  dropping_ = false;
}

void JoystickState::set_released() noexcept {
  const double u = 0.5 * (config_.u.min + config_.u.max), r = 0.5 * (config_.r.min + config_.r.max);
  pending_ = committed_ = Snapshot{u, r, false, false};
  estop_seen_up_ = true;
  dropping_ = false;
}

bool JoystickState::take_resync_request() noexcept {
  const bool r = resync_;
  resync_ = false;
  return r;
}

StickVerdict decide_stick(bool link, bool deadman, bool estop, double u, double r, double target_u,
                          double target_r, LossAction on_loss) noexcept {
  StickVerdict v;
  v.engaged = link && deadman && std::isfinite(u) && std::isfinite(r);
  if (v.engaged) {
    v.u_joy = std::clamp(u, -1.0, 1.0);
    v.r_joy = std::clamp(r, -1.0, 1.0);
  } else {
    v.released = true;
    if (std::isfinite(target_u) && std::isfinite(target_r)) {
      v.u_joy = std::clamp(target_u, -1.0, 1.0);
      v.r_joy = std::clamp(target_r, -1.0, 1.0);
    } else {
      v.stop = true;
    }
    if (!link && on_loss == LossAction::stop) v.stop = true;
  }
  if (estop) v.stop = true;
  return v;
}

}  // namespace trellis::drivers::evdev
