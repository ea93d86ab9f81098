// The reader and writer halves the DDS blocks are made of: an endpoint opened in initialize() on the process's
// shared participant, polled from output() without blocking and without throwing, and the bookkeeping of a
// reader's held sample (age, deadline, rejections) that every reader block reports the same way.
#pragma once

#include <exception>
#include <memory>
#include <optional>
#include <string>

#include "blocks/controller/failsafe/failsafe.h"
#include "io/dds/blocks/support.h"
#include "runtime/metrics.h"

namespace trellis::dds::blocks {

template <Message T>
class BlockReader {
 public:
  BlockReader() = default;
  BlockReader(const BlockReader&) = delete;
  BlockReader& operator=(const BlockReader&) = delete;
  ~BlockReader() {
    if (reader_) unregister_block_reader(reader_->handle());
  }

  void open(const DomainSettings& settings, const std::string& ros_topic, const QosProfile& qos) {
    participant_ = shared_participant(settings);
    reader_.emplace(*participant_, ros_topic, qos);
    register_block_reader(reader_->topic_name(), reader_->handle());
  }
  bool is_open() const noexcept { return reader_.has_value(); }

  // The newest sample since the last call, if any. Never blocks; a transport error is counted, not thrown.
  bool poll(Sample<T>& out, TakeInfo& info) noexcept {
    if (!reader_) return false;
    try {
      return reader_->take_latest(out, info);
    } catch (const std::exception&) {
      ++errors_;
      return false;
    }
  }
  bool poll(T& out, TakeInfo& info) noexcept requires MessageTraits<T>::flat {
    if (!reader_) return false;
    try {
      return reader_->take_latest(out, info);
    } catch (const std::exception&) {
      ++errors_;
      return false;
    }
  }
  // Every sample since the last call (Reader::take_each), each handed to visit(const T&, const dds_sample_info_t&),
  // which must not throw. Never blocks; a transport error is counted, not thrown.
  template <class F>
  bool poll_each(F&& visit, int max_batches, TakeAllInfo& info) noexcept {
    if (!reader_) return false;
    try {
      info = reader_->take_each(visit, max_batches);
      return true;
    } catch (const std::exception&) {
      ++errors_;
      return false;
    }
  }
  // Whether DDS still matches the writer with this publication handle (dds_sample_info_t::publication_handle).
  // No allocation: the matched handles go into a fixed array (a reader with more than kMaxMatched writers is
  // itself a sign of trouble; the handle is then looked for among the first kMaxMatched).
  bool writer_matched(dds_instance_handle_t writer) const noexcept {
    static constexpr std::size_t kMaxMatched = 64;
    if (!reader_) return false;
    dds_instance_handle_t handles[kMaxMatched];
    const dds_return_t n = dds_get_matched_publications(reader_->handle(), handles, kMaxMatched);
    for (dds_return_t i = 0; i < n && static_cast<std::size_t>(i) < kMaxMatched; ++i)
      if (handles[i] == writer) return true;
    return false;
  }
  std::uint64_t errors() const noexcept { return errors_; }
  ReaderStats stats() const noexcept { return reader_ ? reader_->stats() : ReaderStats{}; }
  Reader<T>* get() noexcept { return reader_ ? &*reader_ : nullptr; }

 private:
  std::shared_ptr<const Participant> participant_;
  std::optional<Reader<T>> reader_;
  std::uint64_t errors_ = 0;
};

template <Message T>
class BlockWriter {
 public:
  BlockWriter() = default;
  BlockWriter(const BlockWriter&) = delete;
  BlockWriter& operator=(const BlockWriter&) = delete;

  void open(const DomainSettings& settings, const std::string& ros_topic, const QosProfile& qos) {
    participant_ = shared_participant(settings);
    writer_.emplace(*participant_, ros_topic, qos);
  }
  bool is_open() const noexcept { return writer_.has_value(); }
  bool write(const T& sample) noexcept { return writer_ && writer_->write(sample); }
  bool write(const Sample<T>& sample) noexcept { return writer_ && writer_->write(sample); }
  // Blocks until every matched reliable reader acknowledged what was written, or the timeout passes.
  bool wait_for_acks(double timeout_s) noexcept {
    if (!writer_) return false;
    return dds_wait_for_acks(writer_->handle(), static_cast<dds_duration_t>(timeout_s * 1e9)) == DDS_RETCODE_OK;
  }
  WriterStats stats() const noexcept { return writer_ ? writer_->stats() : WriterStats{}; }
  std::uint32_t matched() const noexcept {
    try {
      return writer_ ? writer_->matched_readers() : 0;
    } catch (const std::exception&) {
      return 0;
    }
  }

 private:
  std::shared_ptr<const Participant> participant_;
  std::optional<Writer<T>> writer_;
};

// A reader block's held sample: when the last valid one arrived, what was rejected, how long it was stale.
struct HeldSample {
  double deadline_s = 0.25;
  bool has = false;
  double received_s = 0.0;  // monotonic time of the last valid sample
  std::uint64_t accepted = 0;
  failsafe::RejectCounts rejected;
  failsafe::ConditionLog stale_log;  // staleness after the first valid sample, over the graph's ticks
  double waiting_s = 0.0;            // graph time before the first valid sample
  bool started = false;
  double last_t = 0.0;

  // A sample arrived at monotonic time `received_s` and was judged `v`. Returns true when it is accepted.
  bool arrive(failsafe::Verdict v, double received) noexcept {
    if (v != failsafe::Verdict::accepted) {
      rejected.add(v);
      return false;
    }
    has = true;
    received_s = received;
    ++accepted;
    return true;
  }
  double age(double now_s) const noexcept { return failsafe::sample_age(has, now_s, received_s); }
  bool fresh(double now_s) const noexcept { return failsafe::is_fresh(age(now_s), deadline_s); }
  // Once per tick: logs staleness against graph time t.
  void tick(bool stale, double t) noexcept {
    const double dt = started && t > last_t ? t - last_t : 0.0;
    if (has)
      stale_log.record(stale, t, dt);
    else
      waiting_s += dt;
    started = true;
    last_t = t;
  }
  // metrics.json: <prefix>accepted, rejected, rejected_non_finite, ..., stale_events (fresh -> stale after the first
  // valid sample), stale_s, first_stale_at_s (graph time, -1: never), waiting_s (before the first sample).
  void report(MetricsReport& m, const std::string& prefix, std::uint64_t transport_errors) const {
    m.set(prefix + "accepted", static_cast<std::int64_t>(accepted));
    m.set(prefix + "rejected", static_cast<std::int64_t>(rejected.total()));
    m.set(prefix + "rejected_non_finite", static_cast<std::int64_t>(rejected.non_finite));
    m.set(prefix + "rejected_out_of_range", static_cast<std::int64_t>(rejected.out_of_range));
    m.set(prefix + "rejected_malformed", static_cast<std::int64_t>(rejected.malformed));
    m.set(prefix + "rejected_late", static_cast<std::int64_t>(rejected.late));
    m.set(prefix + "stale_events", static_cast<std::int64_t>(stale_log.events));
    m.set(prefix + "stale_s", stale_log.active_time_s);
    m.set(prefix + "first_stale_at_s", stale_log.first_at_s);
    m.set(prefix + "waiting_s", waiting_s);
    m.set(prefix + "transport_errors", static_cast<std::int64_t>(transport_errors));
  }
};

// A reader block with a held sample: its status outputs, declared and written alike by every reader.
//   valid     1 while a valid sample younger than the deadline is held
//   stale     1 - valid
//   age       of the held sample (s, monotonic clock), +inf before the first
//   rejected  messages rejected so far
class HeldSampleReaderBlock : public Block {
 protected:
  // `sample` names what is held in the port docs ("command", "pose"); `rejected_doc` documents `rejected`.
  void declare_status_outputs(Declarations& d, const std::string& sample, const std::string& rejected_doc) {
    valid_ = d.output("valid", 1, "1 while a valid " + sample + " younger than the deadline is held");
    stale_ = d.output("stale", 1, "1 - valid");
    age_ = d.output("age", 1, "age of the held " + sample + " (s, monotonic clock), +inf before the first");
    d.may_be_infinite(age_);
    rejected_ = d.output("rejected", 1, rejected_doc);
  }
  // Writes them for the held sample's `age`; returns whether it is fresh.
  bool write_status_outputs(double age) {
    const bool fresh = failsafe::is_fresh(age, held_.deadline_s);
    out(valid_)[0] = fresh ? 1.0 : 0.0;
    out(stale_)[0] = fresh ? 0.0 : 1.0;
    out(age_)[0] = age;
    out(rejected_)[0] = static_cast<double>(held_.rejected.total());
    return fresh;
  }

  HeldSample held_;

 private:
  OutputPort valid_, stale_, age_, rejected_;
};

}  // namespace trellis::dds::blocks
