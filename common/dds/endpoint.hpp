// Typed DDS endpoints of the project: Writer<T, PubSubT> and Reader<T, PubSubT>, with the
// QoS of the topic registry (topics.hpp), missed-deadline counters per topic and a
// lock-free hand-over of the latest sample to the service loop.
//
// T is a generated kite_msgs type with a header() (idl/header.idl), PubSubT its
// generated PubSubType. Every writer gets its own DataWriterListener (Fast DDS 2.9.1
// crashes when a writer with a finite deadline misses it without one).
//
// Example (mpc_guidance shell):
//
//   using StateReader = kite::dds::Reader<kite_msgs::KiteState, kite_msgs::KiteStatePubSubType>;
//   using CmdWriter = kite::dds::Writer<kite_msgs::HeadingCommand, kite_msgs::HeadingCommandPubSubType>;
//   auto state = StateReader::create(participant, kite::dds::kKiteState, kite::dds::ReaderMode::kWait);
//   auto cmd = CmdWriter::create(participant, kite::dds::kHeadingCommand);
//   if (!state || !cmd) { ...error()...; return 1; }
//   kite::dds::DataWaiter waiter;
//   waiter.add(**state);
//   kite_msgs::KiteState s;                       // preallocated
//   kite_msgs::HeadingCommand out;
//   while (running) {
//     if (waiter.wait(std::chrono::milliseconds(20)) != kite::dds::WaitResult::kData) continue;
//     if ((*state)->take_latest(s) == 0) continue;
//     core.step(s, out);                           // pure
//     kite::dds::derive_header(out.header(), s.header());
//     (*cmd)->write(out);                          // stamps publish_stamp_ns
//   }
//   // (*state)->missed_deadlines() goes to system/health.
//
// Listener mode (ReaderMode::kLatestBox, default): the callback takes every sample and
// publishes the newest into a LatestBox; the loop calls latest() whenever it runs.
#pragma once

#include "dds/latest_box.hpp"
#include "dds/participant.hpp"
#include "dds/result.hpp"
#include "dds/stamp.hpp"
#include "dds/topics.hpp"

#include <fastdds/dds/core/status/DeadlineMissedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

namespace kite::dds {

// Counters of one endpoint, written by DDS callback threads, read by the loop.
struct EndpointCounters {
  std::atomic<uint64_t> missed_deadlines{
      0};                            // offered (writer) / requested (reader) deadline misses
  std::atomic<uint64_t> samples{0};  // written (writer) / taken valid (reader)
  std::atomic<uint64_t> lost{0};     // reader: samples lost (sample_lost status)
  std::atomic<int32_t> matched{0};   // currently matched remote endpoints
  std::atomic<uint64_t> last_missed_deadline_ns{
      0};  // [ns] now_ns() at the latest deadline miss, 0: none
};

// Writer listener: counts deadline misses and matches. One per writer (2.9.1 bug).
class CountingWriterListener : public eprosima::fastdds::dds::DataWriterListener {
 public:
  explicit CountingWriterListener(EndpointCounters& c) : c_(c) {}
  void on_offered_deadline_missed(
      eprosima::fastdds::dds::DataWriter*,
      const eprosima::fastdds::dds::OfferedDeadlineMissedStatus& s) override {
    c_.last_missed_deadline_ns.store(now_ns(), std::memory_order_relaxed);
    c_.missed_deadlines.fetch_add(static_cast<uint64_t>(s.total_count_change),
                                  std::memory_order_relaxed);
  }
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override {
    c_.matched.store(s.current_count, std::memory_order_relaxed);
  }

 private:
  EndpointCounters& c_;
};

template <class T, class PubSubT>
class Writer {
 public:
  // Creates the DataWriter of `spec` with the registry QoS. Errors name the topic.
  static Result<std::unique_ptr<Writer>> create(Participant& p, const TopicSpec& spec) {
    auto topic = p.topic(spec, eprosima::fastdds::dds::TypeSupport(new PubSubT()));
    if (!topic) return Error{topic.error()};
    std::unique_ptr<Writer> w(new Writer(p, spec));
    w->writer_ =
        p.publisher(spec)->create_datawriter(*topic, writer_qos(spec, p.settings()), &w->listener_,
                                             eprosima::fastdds::dds::StatusMask::all());
    if (w->writer_ == nullptr) {
      return Error{std::string("could not create the writer of '") + spec.name + "'"};
    }
    return w;
  }
  ~Writer() {
    if (writer_ != nullptr) participant_.publisher(spec_)->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Sets sample.header().publish_stamp_ns to now_ns() and writes. False if DDS refused.
  bool write(T& sample) {
    stamp_publish(sample.header());
    return write_as_is(sample);
  }
  // Writes without touching the header (replay of recorded samples).
  bool write_as_is(const T& sample) {
    const bool ok = writer_->write(const_cast<T*>(&sample));
    if (ok) counters_.samples.fetch_add(1, std::memory_order_relaxed);
    return ok;
  }

  uint64_t missed_deadlines() const {
    return counters_.missed_deadlines.load(std::memory_order_relaxed);
  }
  uint64_t written() const { return counters_.samples.load(std::memory_order_relaxed); }
  int32_t matched_readers() const { return counters_.matched.load(std::memory_order_relaxed); }
  const TopicSpec& spec() const { return spec_; }
  eprosima::fastdds::dds::DataWriter* raw() const { return writer_; }

 private:
  Writer(Participant& p, const TopicSpec& spec)
      : participant_(p), spec_(spec), listener_(counters_) {}
  Participant& participant_;
  TopicSpec spec_;
  EndpointCounters counters_;
  CountingWriterListener listener_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

enum class ReaderMode {
  kLatestBox,  // a callback takes every sample; the loop reads latest() (no waiting)
  kWait,       // the loop waits with a DataWaiter and calls take_latest()
};

// The type-independent part of a reader, what DataWaiter and health reporting need.
class ReaderBase {
 public:
  virtual ~ReaderBase() = default;
  uint64_t missed_deadlines() const {
    return counters_.missed_deadlines.load(std::memory_order_relaxed);
  }
  uint64_t received() const { return counters_.samples.load(std::memory_order_relaxed); }
  uint64_t lost() const { return counters_.lost.load(std::memory_order_relaxed); }
  int32_t matched_writers() const { return counters_.matched.load(std::memory_order_relaxed); }
  // [ns] now_ns() of the latest requested-deadline miss, 0 if none yet.
  uint64_t last_missed_deadline_ns() const {
    return counters_.last_missed_deadline_ns.load(std::memory_order_relaxed);
  }
  const TopicSpec& spec() const { return spec_; }
  ReaderMode mode() const { return mode_; }
  eprosima::fastdds::dds::DataReader* raw() const { return reader_; }

 protected:
  ReaderBase(const TopicSpec& spec, ReaderMode mode) : spec_(spec), mode_(mode) {}
  TopicSpec spec_;
  ReaderMode mode_;
  EndpointCounters counters_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

template <class T, class PubSubT>
class Reader : public ReaderBase {
 public:
  using Sample = T;
  // Creates the DataReader of `spec` with the registry QoS. `prepare` (optional) runs
  // once on every internal sample buffer, e.g. to reserve sequence capacity so that the
  // callback never allocates.
  static Result<std::unique_ptr<Reader>> create(Participant& p, const TopicSpec& spec,
                                                ReaderMode mode = ReaderMode::kLatestBox,
                                                const std::function<void(T&)>& prepare = {}) {
    namespace f = eprosima::fastdds::dds;
    auto topic = p.topic(spec, f::TypeSupport(new PubSubT()));
    if (!topic) return Error{topic.error()};
    std::unique_ptr<Reader> r(new Reader(p, spec, mode));
    if (prepare) {
      prepare(r->scratch_);
      r->box_.prepare(prepare);
    }
    f::StatusMask mask = f::StatusMask::requested_deadline_missed();
    mask << f::StatusMask::subscription_matched() << f::StatusMask::sample_lost();
    // In wait mode the data-available status must stay with the StatusCondition.
    if (mode == ReaderMode::kLatestBox) mask << f::StatusMask::data_available();
    r->reader_ = p.subscriber(spec)->create_datareader(*topic, reader_qos(spec, p.settings()),
                                                       &r->listener_, mask);
    if (r->reader_ == nullptr) {
      return Error{std::string("could not create the reader of '") + spec.name + "'"};
    }
    return r;
  }
  ~Reader() override {
    if (reader_ != nullptr) participant_.subscriber(spec_)->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // kLatestBox mode, loop thread only: the newest sample, or nullptr before the first.
  // *is_new (optional) tells whether it arrived since the previous call. Lock-free.
  // The pointer stays valid until the next latest() call.
  const T* latest(bool* is_new = nullptr) {
    const bool fresh = box_.update();
    if (is_new != nullptr) *is_new = fresh;
    return box_.has_value() ? &box_.value() : nullptr;
  }

  // kWait mode, loop thread only: takes every available valid sample into `scratch` and
  // calls f(scratch, info) for each, oldest first (info.publication_handle names the
  // writer: issue 14's owner checks). Returns the number taken. f must not keep references.
  template <class F>
  int take_each(T& scratch, F&& f) {
    int n = 0;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&scratch, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++n;
      f(static_cast<const T&>(scratch),
        static_cast<const eprosima::fastdds::dds::SampleInfo&>(info));
    }
    counters_.samples.fetch_add(static_cast<uint64_t>(n), std::memory_order_relaxed);
    return n;
  }

  // kWait mode, loop thread only: takes every available sample; `out` receives the
  // newest valid one. Returns the number of valid samples taken (0: out untouched).
  int take_latest(T& out) {
    int n = 0;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&scratch_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++n;
      out = scratch_;
    }
    counters_.samples.fetch_add(static_cast<uint64_t>(n), std::memory_order_relaxed);
    return n;
  }

 private:
  class Listener : public eprosima::fastdds::dds::DataReaderListener {
   public:
    explicit Listener(Reader& r) : r_(r) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      // Callbacks of one reader may come from the SHM and the UDP receive threads.
      std::lock_guard<std::mutex> lock(r_.callback_mutex_);
      eprosima::fastdds::dds::SampleInfo info;
      T& slot = r_.box_.producer_slot();
      uint64_t n = 0;
      while (reader->take_next_sample(&r_.scratch_, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        ++n;
        slot = r_.scratch_;
      }
      if (n > 0) {
        r_.box_.commit();
        r_.counters_.samples.fetch_add(n, std::memory_order_relaxed);
      }
    }
    void on_requested_deadline_missed(
        eprosima::fastdds::dds::DataReader*,
        const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& s) override {
      r_.counters_.last_missed_deadline_ns.store(now_ns(), std::memory_order_relaxed);
      r_.counters_.missed_deadlines.fetch_add(static_cast<uint64_t>(s.total_count_change),
                                              std::memory_order_relaxed);
    }
    void on_subscription_matched(
        eprosima::fastdds::dds::DataReader*,
        const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
      r_.counters_.matched.store(s.current_count, std::memory_order_relaxed);
    }
    void on_sample_lost(eprosima::fastdds::dds::DataReader*,
                        const eprosima::fastdds::dds::SampleLostStatus& s) override {
      r_.counters_.lost.fetch_add(static_cast<uint64_t>(s.total_count_change),
                                  std::memory_order_relaxed);
    }

   private:
    Reader& r_;
  };

  Reader(Participant& p, const TopicSpec& spec, ReaderMode mode)
      : ReaderBase(spec, mode), participant_(p), listener_(*this) {}

  Participant& participant_;
  T scratch_{};  // deserialisation target (callback thread in box mode, loop in wait mode)
  LatestBox<T> box_;
  std::mutex callback_mutex_;  // serialises producers of box_ (callback side only)
  Listener listener_;
};

}  // namespace kite::dds
