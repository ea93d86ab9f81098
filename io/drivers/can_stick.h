// The state of a CAN side stick as the driver sees it from the frames it receives: the latest position and
// buttons, the age of every receive frame of the message map, the bus state from error frames (bus-off, error
// passive, missing acknowledgements, transmit timeouts) and counts of everything rejected. Pure (no I/O, no
// clock, no allocation after construction): drivers.can_side_stick feeds it the frames it reads.
#pragma once

#include <cstdint>
#include <vector>

#include "io/drivers/can_map.h"

namespace trellis::drivers::can {

struct StickCounts {
  std::uint64_t frames = 0;        // data frames accepted
  std::uint64_t unknown_id = 0;    // frames of other ids (other nodes on the bus)
  std::uint64_t truncated = 0;     // shorter than the map says (or a length beyond 8)
  std::uint64_t out_of_range = 0;  // a position beyond 1 + tolerance
  std::uint64_t remote = 0;        // remote-transmission requests
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off = 0;  // bus-off events
  std::uint64_t restarts = 0;
  std::uint64_t no_ack = 0;
  std::uint64_t tx_timeouts = 0;
  std::uint64_t error_passive = 0;
  std::uint64_t overflows = 0;
  std::uint64_t protocol_errors = 0;
  std::uint64_t short_records = 0;  // reads that did not return a whole struct can_frame
};

class StickMonitor {
 public:
  StickMonitor(const MessageMap& map, double tolerance);

  void on_frame(const can_frame& f, double t) noexcept;
  void on_short_record() noexcept { ++counts_.short_records; }
  // After a reconnect: every frame must arrive again.
  void reset() noexcept;

  // Every receive frame arrived within `deadline` of t.
  bool fresh(double t, double deadline) const noexcept;
  // The largest age among the receive frames (+inf when one never arrived).
  double oldest_age(double t) const noexcept;
  bool bus_off() const noexcept { return bus_off_; }
  bool error_passive() const noexcept { return error_passive_; }
  const StickReading& reading() const noexcept { return reading_; }
  bool has_reading() const noexcept { return has_all_; }
  const StickCounts& counts() const noexcept { return counts_; }
  std::uint64_t rejected() const noexcept {
    return counts_.truncated + counts_.out_of_range + counts_.remote + counts_.short_records;
  }

 private:
  const MessageMap& map_;
  double tolerance_;
  std::vector<double> last_seen_;  // per receive frame, -inf before the first
  bool has_all_ = false;
  StickReading reading_;
  bool bus_off_ = false, error_passive_ = false;
  StickCounts counts_;
};

}  // namespace trellis::drivers::can
