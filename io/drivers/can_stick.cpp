#include "io/drivers/can_stick.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace trellis::drivers::can {
namespace {
constexpr double kNever = -std::numeric_limits<double>::infinity();
}

StickMonitor::StickMonitor(const MessageMap& map, double tolerance)
    : map_(map), tolerance_(tolerance), last_seen_(map.receive.size(), kNever) {}

void StickMonitor::reset() noexcept {
  std::fill(last_seen_.begin(), last_seen_.end(), kNever);
  has_all_ = false;
  reading_ = StickReading{};
  bus_off_ = error_passive_ = false;
}

void StickMonitor::on_frame(const can_frame& f, double t) noexcept {
  int index = -1;
  switch (decode_frame(f, map_, tolerance_, reading_, index)) {
    case FrameVerdict::accepted:
      ++counts_.frames;
      last_seen_[static_cast<std::size_t>(index)] = t;
      if (!has_all_)
        has_all_ = std::none_of(last_seen_.begin(), last_seen_.end(), [](double s) { return s == kNever; });
      bus_off_ = false;  // a frame got through: the controller is on the bus again
      return;
    case FrameVerdict::unknown_id:
      ++counts_.unknown_id;
      return;
    case FrameVerdict::truncated:
      ++counts_.truncated;
      return;
    case FrameVerdict::out_of_range:
      ++counts_.out_of_range;
      return;
    case FrameVerdict::remote:
      ++counts_.remote;
      return;
    case FrameVerdict::error_frame:
      break;
  }
  ++counts_.error_frames;
  BusErrors e;
  decode_error_frame(f, e);
  if (e.bus_off) {
    if (!bus_off_) ++counts_.bus_off;
    bus_off_ = true;
  }
  if (e.restarted) {
    ++counts_.restarts;
    bus_off_ = false;
  }
  if (e.no_ack) ++counts_.no_ack;
  if (e.tx_timeout) ++counts_.tx_timeouts;
  if (e.error_passive) {
    if (!error_passive_) ++counts_.error_passive;
    error_passive_ = true;
  }
  if (e.back_to_active) error_passive_ = false;
  if (e.overflow) ++counts_.overflows;
  if (e.protocol) ++counts_.protocol_errors;
}

bool StickMonitor::fresh(double t, double deadline) const noexcept {
  for (const double s : last_seen_)
    if (!(t - s <= deadline + 1e-9)) return false;
  return !last_seen_.empty();
}

double StickMonitor::oldest_age(double t) const noexcept {
  double a = 0.0;
  for (const double s : last_seen_) a = std::max(a, t - s);
  return a;
}

}  // namespace trellis::drivers::can
