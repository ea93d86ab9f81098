// Topics, readers and writers over Cyclone DDS, typed by the idlc-generated message structs (io/dds/messages.h).
//
// Readers and writers are for polling from a control tick: no listeners, no waiting on the hot path.
// Reader::take_latest never blocks; Writer::write blocks at most QosProfile::max_blocking_time. Use one Reader or
// Writer from one thread at a time.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/dds/error.h"
#include "io/dds/messages.h"
#include "io/dds/participant.h"
#include "io/dds/qos.h"

namespace trellis::dds {

using MonotonicClock =
    std::chrono::steady_clock;  // CLOCK_MONOTONIC on Linux, shared by all processes of a machine

namespace detail {
std::shared_ptr<const Entity> create_topic(const Participant& participant, const dds_topic_descriptor_t& desc,
                                           const std::string& dds_name);
std::shared_ptr<const Entity> create_reader(const std::shared_ptr<const Entity>& topic, dds_entity_t participant,
                                            const QosProfile& qos, const std::string& topic_name);
std::shared_ptr<const Entity> create_writer(const std::shared_ptr<const Entity>& topic, dds_entity_t participant,
                                            const QosProfile& qos, const std::string& topic_name);
uint32_t matched_writers(dds_entity_t reader);
uint32_t matched_readers(dds_entity_t writer);
// Polls count() every millisecond until it reaches n or the timeout passes. For start-up and tests only.
template <class F>
bool wait_until_count(F count, uint32_t n, std::chrono::milliseconds timeout);
std::string entity_name(dds_entity_t topic);
std::string entity_type_name(dds_entity_t topic);
void sleep_briefly();
}  // namespace detail

// A topic of message type T. Topic names follow ROS 2: Topic<msg::Twist>(p, "cmd_vel") is the DDS topic
// "rt/cmd_vel" with type "geometry_msgs::msg::dds_::Twist_".
template <Message T>
class Topic {
 public:
  // ros_name is a ROS 2 topic name ("cmd_vel", "/a200_0000/cmd_vel"); see ros_topic_to_dds().
  Topic(const Participant& participant, std::string_view ros_name)
      : Topic(participant, ros_topic_to_dds(ros_name), Raw{}) {}
  // A DDS topic name taken as is (no "rt/" prefix): for non-ROS topics.
  static Topic raw(const Participant& participant, std::string dds_name) {
    return Topic(participant, std::move(dds_name), Raw{});
  }

  const std::string& name() const noexcept { return name_; }  // the DDS name, "rt/cmd_vel"
  std::string type_name() const { return detail::entity_type_name(entity_->handle()); }  // as DDS reports it
  dds_entity_t handle() const noexcept { return entity_->handle(); }
  dds_entity_t participant() const noexcept { return participant_; }
  const std::shared_ptr<const detail::Entity>& entity() const noexcept { return entity_; }

 private:
  struct Raw {};
  Topic(const Participant& participant, std::string dds_name, Raw)
      : name_(std::move(dds_name)),
        participant_(participant.handle()),
        entity_(detail::create_topic(participant, MessageTraits<T>::descriptor(), name_)) {}
  std::string name_;
  dds_entity_t participant_;
  std::shared_ptr<const detail::Entity> entity_;
};

// What one take_latest() call found.
struct TakeInfo {
  MonotonicClock::time_point received{};  // when this call found the sample (see Reader::take_latest)
  int64_t source_timestamp = 0;           // the writer's clock at write(), ns since the epoch (dds_time_t)
  uint32_t taken = 0;                     // samples removed from the reader: valid and invalid
  uint32_t superseded = 0;                // valid samples dropped because a newer one came in the same call
  uint32_t invalid = 0;                   // samples without data (writer disposed, unregistered or lost)
};

// What one take_each() call found.
struct TakeAllInfo {
  MonotonicClock::time_point received{};  // when this call took the samples (after the last batch)
  uint32_t taken = 0;                     // samples removed from the reader: with data and without
  uint32_t invalid = 0;                   // samples without data (writer disposed, unregistered or lost)
  bool drained = false;                   // false: max_batches were full, more may be waiting for the next call
};

struct ReaderStats {
  uint64_t samples = 0;     // valid samples taken
  uint64_t delivered = 0;   // take_latest calls that returned a sample
  uint64_t superseded = 0;  // valid samples never delivered because a newer one was taken in the same call
  uint64_t invalid = 0;     // samples without data (lifecycle notifications)
};

template <Message T>
class Reader {
 public:
  // reserve: elements pre-allocated per sequence in every receive buffer (non-flat types), so that Cyclone's
  // deserialiser reuses them and the take path allocates nothing while messages fit.
  explicit Reader(const Topic<T>& topic, const QosProfile& qos = QosProfile::ros_default(),
                  uint32_t reserve = MessageTraits<T>::default_reserve)
      : topic_name_(topic.name()),
        entity_(detail::create_reader(topic.entity(), topic.participant(), qos, topic_name_)),
        capacity_(qos.history == History::KeepLast ? static_cast<uint32_t>(qos.depth) + 1 : 16),
        max_batches_(qos.history == History::KeepLast ? 2 : 64),
        slots_(capacity_),
        ptrs_(capacity_),
        infos_(capacity_) {
    for (uint32_t i = 0; i < capacity_; ++i) {
      ptrs_[i] = &slots_[i].get();
      if (reserve) MessageTraits<T>::reserve(slots_[i].get(), reserve);
    }
  }
  Reader(const Participant& participant, std::string_view ros_topic,
         const QosProfile& qos = QosProfile::ros_default(), uint32_t reserve = MessageTraits<T>::default_reserve)
      : Reader(Topic<T>(participant, ros_topic), qos, reserve) {}

  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  Reader(Reader&&) noexcept = default;
  Reader& operator=(Reader&&) noexcept = default;

  // Never blocks. Takes every sample available, copies the newest valid one into out and returns true; returns
  // false (out untouched) when no valid sample arrived since the last call. Samples without data (lifecycle
  // notifications: the writer disposed or left) are skipped and counted. The reception time is the monotonic time
  // of this call: a sample is at most one polling period older than that. Flat types only; use Sample<T> for
  // types with sequences.
  bool take_latest(T& out) requires MessageTraits<T>::flat { return take_impl(out, nullptr); }
  bool take_latest(T& out, TakeInfo& info) requires MessageTraits<T>::flat { return take_impl(out, &info); }
  // Any type. out's buffers grow to the largest message seen and are then reused.
  bool take_latest(Sample<T>& out) { return take_impl(out.get(), nullptr); }
  bool take_latest(Sample<T>& out, TakeInfo& info) { return take_impl(out.get(), &info); }

  // Never blocks. Takes every sample available, in batches of the reader's receive buffers (no allocation while
  // messages fit them), at most max_batches batches, and calls visit(const T&, const dds_sample_info_t&) for each
  // sample with data, oldest first within a batch. For readers that must judge every sample (the operator's stick:
  // an invalid newest sample must not hide a valid older one). The samples are only valid during the call.
  template <class F>
  TakeAllInfo take_each(F&& visit, int max_batches) {
    TakeAllInfo local;
    for (int batch = 0; batch < max_batches; ++batch) {
      const dds_return_t n = dds_take(handle(), ptrs_.data(), infos_.data(), capacity_, capacity_);
      if (n < 0) throw Error("take from " + topic_name_, n);
      local.taken += static_cast<uint32_t>(n);
      for (int i = 0; i < n; ++i) {
        if (!infos_[static_cast<size_t>(i)].valid_data) {
          ++local.invalid;
          continue;
        }
        ++stats_.samples;
        visit(static_cast<const T&>(slots_[static_cast<size_t>(i)].get()), infos_[static_cast<size_t>(i)]);
      }
      if (static_cast<uint32_t>(n) < capacity_) {
        local.drained = true;
        break;
      }
    }
    stats_.invalid += local.invalid;
    local.received = MonotonicClock::now();
    return local;
  }
  // Receive buffers per batch of take_each (the history depth + 1 for keep-last readers).
  uint32_t batch_capacity() const noexcept { return capacity_; }

  // Monotonic time of the last take_latest() that returned a sample; empty before the first.
  std::optional<MonotonicClock::time_point> last_received() const noexcept { return last_received_; }
  const ReaderStats& stats() const noexcept { return stats_; }
  uint32_t matched_writers() const { return detail::matched_writers(handle()); }
  // Start-up and tests only (polls, sleeps): waits until at least n writers match.
  bool wait_for_writers(uint32_t n, std::chrono::milliseconds timeout) const {
    return detail::wait_until_count([this] { return matched_writers(); }, n, timeout);
  }
  dds_entity_t handle() const noexcept { return entity_->handle(); }
  const std::string& topic_name() const noexcept { return topic_name_; }

 private:
  bool take_impl(T& out, TakeInfo* info) {
    TakeInfo local;
    bool got = false;
    for (int batch = 0; batch < max_batches_; ++batch) {
      const dds_return_t n = dds_take(handle(), ptrs_.data(), infos_.data(), capacity_, capacity_);
      if (n < 0) throw Error("take from " + topic_name_, n);
      int newest = -1;
      for (int i = 0; i < n; ++i) {
        if (infos_[i].valid_data) {
          if (newest >= 0 || got) ++local.superseded;
          newest = i;
          ++stats_.samples;
        } else {
          ++local.invalid;
        }
      }
      local.taken += static_cast<uint32_t>(n);
      if (newest >= 0) {
        MessageTraits<T>::copy(slots_[static_cast<size_t>(newest)].get(), out);
        local.source_timestamp = infos_[static_cast<size_t>(newest)].source_timestamp;
        got = true;
      }
      if (static_cast<uint32_t>(n) < capacity_) break;
    }
    stats_.superseded += local.superseded;
    stats_.invalid += local.invalid;
    if (got) {
      local.received = MonotonicClock::now();
      last_received_ = local.received;
      ++stats_.delivered;
    }
    if (info) *info = local;
    return got;
  }

  std::string topic_name_;
  std::shared_ptr<const detail::Entity> entity_;
  uint32_t capacity_;
  int max_batches_;
  std::vector<Sample<T>> slots_;
  std::vector<void*> ptrs_;
  std::vector<dds_sample_info_t> infos_;
  std::optional<MonotonicClock::time_point> last_received_;
  ReaderStats stats_;
};

struct WriterStats {
  uint64_t written = 0;                      // successful write() calls
  uint64_t failed = 0;                       // failed write() calls (timeouts included)
  uint64_t timeouts = 0;                     // failed because a reliable history stayed full for max_blocking_time
  dds_return_t last_error = DDS_RETCODE_OK;  // the return code of the last failure
};

template <Message T>
class Writer {
 public:
  explicit Writer(const Topic<T>& topic, const QosProfile& qos = QosProfile::ros_default())
      : topic_name_(topic.name()),
        entity_(detail::create_writer(topic.entity(), topic.participant(), qos, topic_name_)) {}
  Writer(const Participant& participant, std::string_view ros_topic,
         const QosProfile& qos = QosProfile::ros_default())
      : Writer(Topic<T>(participant, ros_topic), qos) {}

  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  Writer(Writer&&) noexcept = default;
  Writer& operator=(Writer&&) noexcept = default;

  // Publishes one sample. Returns false, and counts the failure, instead of blocking longer than the profile's
  // max_blocking_time (reliable writer with a full history) or on any other error (e.g. a sequence longer than
  // its bound). With no matched reader it returns immediately.
  bool write(const T& sample) noexcept { return account(dds_write(handle(), &sample)); }
  bool write(const Sample<T>& sample) noexcept { return write(sample.get()); }
  // The same with an explicit DDS source timestamp (ns since the epoch) instead of the wall clock at the call.
  bool write(const T& sample, int64_t source_timestamp) noexcept {
    return account(dds_write_ts(handle(), &sample, static_cast<dds_time_t>(source_timestamp)));
  }

  const WriterStats& stats() const noexcept { return stats_; }
  uint32_t matched_readers() const { return detail::matched_readers(handle()); }
  // Start-up and tests only (polls, sleeps): waits until at least n readers match.
  bool wait_for_readers(uint32_t n, std::chrono::milliseconds timeout) const {
    return detail::wait_until_count([this] { return matched_readers(); }, n, timeout);
  }
  dds_entity_t handle() const noexcept { return entity_->handle(); }
  const std::string& topic_name() const noexcept { return topic_name_; }

 private:
  bool account(dds_return_t rc) noexcept {
    if (rc == DDS_RETCODE_OK) {
      ++stats_.written;
      return true;
    }
    ++stats_.failed;
    if (rc == DDS_RETCODE_TIMEOUT) ++stats_.timeouts;
    stats_.last_error = rc;
    return false;
  }

  std::string topic_name_;
  std::shared_ptr<const detail::Entity> entity_;
  WriterStats stats_;
};

template <class F>
bool detail::wait_until_count(F count, uint32_t n, std::chrono::milliseconds timeout) {
  const auto deadline = MonotonicClock::now() + timeout;
  for (;;) {
    if (count() >= n) return true;
    if (MonotonicClock::now() >= deadline) return false;
    sleep_briefly();
  }
}

}  // namespace trellis::dds
