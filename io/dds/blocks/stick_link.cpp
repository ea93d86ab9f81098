#include "io/dds/blocks/stick_link.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace trellis::dds::blocks {

bool joy_fits(std::size_t n_axes, std::size_t n_buttons, std::size_t max_axes, std::size_t max_buttons) noexcept {
  return n_axes <= max_axes && n_buttons <= max_buttons;  // (S1)
}

StampVerdict check_stamp_window(double stamp_s, double now_s, double max_delay_s, double max_future_s) noexcept {
  const bool past_on = max_delay_s > 0.0, future_on = max_future_s > 0.0;
  if (!past_on && !future_on) return StampVerdict::in_time;
  if (!std::isfinite(stamp_s)) return StampVerdict::non_finite;
  if (past_on && now_s - stamp_s > max_delay_s) return StampVerdict::late;       // (S2), left side
  if (future_on && stamp_s - now_s > max_future_s) return StampVerdict::future;  // (S2), right side
  return StampVerdict::in_time;
}

bool from_operator(const OperatorBinding& b, std::uint64_t writer) noexcept {
  return !b.bound || b.writer == writer;  // (S3)
}

bool may_rebind(const OperatorBinding& b, bool bound_writer_matched, double now_s, double rebind_after_s) noexcept {
  // (S4)
  return b.bound && rebind_after_s > 0.0 && !bound_writer_matched && now_s - b.last_valid_s >= rebind_after_s;
}

void RejectionLog::maybe_write(const char* what, std::uint64_t rejected_total, std::uint64_t foreign,
                               double now_s) noexcept {
  if (rejected_total == reported_total_ || now_s - last_line_s_ < interval_s_) return;
  char line[256];
  const int n = std::snprintf(line, sizeof line,
                              "trellis: %s: %llu Joy samples rejected since the last report (%llu from a writer "
                              "other than the bound operator); totals: %llu rejected, %llu foreign\n",
                              what, static_cast<unsigned long long>(rejected_total - reported_total_),
                              static_cast<unsigned long long>(foreign - reported_foreign_),
                              static_cast<unsigned long long>(rejected_total), static_cast<unsigned long long>(foreign));
  if (n > 0) {
    // One write(2) of a stack buffer: no allocation, no lock shared with the tick. A failed write loses a
    // diagnostic line only; the counters in the outputs and metrics.json stay exact.
    const ssize_t written = ::write(STDERR_FILENO, line, static_cast<std::size_t>(n) < sizeof line
                                                             ? static_cast<std::size_t>(n)
                                                             : sizeof line - 1);
    if (written > 0) ++lines_;
  }
  last_line_s_ = now_s;
  reported_total_ = rejected_total;
  reported_foreign_ = foreign;
}

}  // namespace trellis::dds::blocks
