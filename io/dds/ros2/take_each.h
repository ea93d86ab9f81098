// Every sample a reader received since the last tick, oldest first, instead of only the newest
// (Reader::take_latest): a sensor reader judges each one and keeps the newest valid, so that an invalid sample
// (a flood of them included) never displaces a valid one that arrived in the same tick, and a /tf reader sees the
// transforms of every publisher, not only of the last. Pre-allocated buffers: no allocation while messages fit.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <vector>

#include "io/dds/messages.h"

namespace trellis::dds::ros2 {

template <Message T>
class TakeEach {
 public:
  // capacity: samples taken per dds_take call; max_batches: calls per tick at most, which bounds the work of one
  // tick under a flood (what is left waits for the next tick, or is dropped by the reader's keep-last history).
  // reserve: elements pre-allocated per sequence of each buffer (types with sequences).
  explicit TakeEach(std::uint32_t capacity = 16, int max_batches = 4,
                    std::uint32_t reserve = MessageTraits<T>::default_reserve)
      : capacity_(capacity), max_batches_(max_batches), slots_(capacity), ptrs_(capacity), infos_(capacity) {
    for (std::uint32_t i = 0; i < capacity_; ++i) {
      ptrs_[i] = &slots_[i].get();
      if (reserve) MessageTraits<T>::reserve(slots_[i].get(), reserve);
    }
  }

  // Calls on_sample(const T&) for each valid sample taken from `reader`, oldest first; samples without data
  // (lifecycle notifications) are skipped. Returns the number of valid samples, or a negative DDS return code.
  template <class F>
  int take(dds_entity_t reader, F&& on_sample) {
    int valid = 0;
    for (int batch = 0; batch < max_batches_; ++batch) {
      const dds_return_t n = dds_take(reader, ptrs_.data(), infos_.data(), capacity_, capacity_);
      if (n < 0) return n;
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos_[static_cast<std::size_t>(i)].valid_data) continue;
        ++valid;
        on_sample(static_cast<const T&>(slots_[static_cast<std::size_t>(i)].get()));
      }
      if (static_cast<std::uint32_t>(n) < capacity_) break;
    }
    return valid;
  }

 private:
  std::uint32_t capacity_;
  int max_batches_;
  std::vector<Sample<T>> slots_;
  std::vector<void*> ptrs_;
  std::vector<dds_sample_info_t> infos_;
};

}  // namespace trellis::dds::ros2
