#include "recorder/recording_file.hpp"

#include "recorder/embedded_idl.hpp"

#include <cstring>

namespace kite::recorder {

namespace fdds = eprosima::fastdds::dds;

void SampleQueue::push(uint16_t channel, const replay::SampleView& v) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (n_pending_ == pending_.size()) pending_.emplace_back();
    QueuedSample& s = pending_[n_pending_++];
    s.channel = channel;
    s.sequence = static_cast<uint32_t>(v.seq & 0xffffffffu);
    s.log_time = v.reception_ns;
    s.publish_time = v.publish_ns != 0 ? v.publish_ns : v.reception_ns;
    s.data.assign(v.data, v.data + v.size);
    ++pushed_;
    if (n_pending_ > high_water_) high_water_ = n_pending_;
  }
  cv_.notify_one();
}

size_t SampleQueue::drain(std::chrono::nanoseconds timeout,
                          const std::function<void(const QueuedSample&)>& fn) {
  size_t n = 0;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return n_pending_ > 0 || woken_; });
    woken_ = false;
    n = n_pending_;
    // Swap the filled buffer out; the producer continues in the one we drained last time
    // (its elements keep their data capacity).
    if (draining_.size() < pending_.size()) draining_.resize(pending_.size());
    pending_.swap(draining_);
    n_pending_ = 0;
  }
  for (size_t i = 0; i < n; ++i) fn(draining_[i]);
  return n;
}

void SampleQueue::wake() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    woken_ = true;
  }
  cv_.notify_one();
}

uint64_t SampleQueue::pushed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pushed_;
}

size_t SampleQueue::high_water() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return high_water_;
}

mcap::KeyValueMap channel_metadata(const dds::TopicSpec& spec, const dds::DdsSettings& s) {
  const fdds::DataWriterQos q = dds::writer_qos(spec, s);
  mcap::KeyValueMap m;
  m["type_name"] = spec.type_name;
  m["qos.reliability"] =
      q.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS ? "reliable" : "best_effort";
  m["qos.durability"] =
      q.durability().kind == fdds::TRANSIENT_LOCAL_DURABILITY_QOS ? "transient_local" : "volatile";
  const auto& d = q.deadline().period;
  const bool infinite = d == eprosima::fastrtps::c_TimeInfinite;
  m["qos.deadline_ns"] =
      infinite ? "0" : std::to_string(static_cast<uint64_t>(d.seconds) * 1000000000ULL + d.nanosec);
  m["qos.history_depth"] = std::to_string(q.history().depth);
  return m;
}

mcap::Status RecordingFile::open(const std::string& path, const mcap::WriterOptions& options,
                                 const mcap::KeyValueMap& run_metadata) {
  mcap::Status s = writer_.open(path, options);
  if (!s.ok()) return s;
  if (!run_metadata.empty()) s = writer_.write_metadata("run", run_metadata);
  return s;
}

uint16_t RecordingFile::add_topic(const dds::TopicSpec& spec, const std::string& topic_name,
                                  const dds::DdsSettings& settings) {
  uint16_t schema = 0;
  auto it = schema_ids_.find(spec.type_name);
  if (it != schema_ids_.end()) {
    schema = it->second;
  } else {
    const char* file = idl_file_of(spec.type_name);
    const char* text = file != nullptr ? embedded_idl(file) : nullptr;
    if (text == nullptr) {
      error_ = std::string("no embedded IDL for type ") + spec.type_name;
      return 0;
    }
    schema = writer_.add_schema(spec.type_name, "omgidl", std::string(text));
    if (schema == 0) {
      error_ = writer_.last_error().message;
      return 0;
    }
    schema_ids_[spec.type_name] = schema;
  }
  const uint16_t ch =
      writer_.add_channel(topic_name, schema, "cdr", channel_metadata(spec, settings));
  if (ch == 0) error_ = writer_.last_error().message;
  return ch;
}

mcap::Status RecordingFile::write(const QueuedSample& s) {
  return writer_.write(s.channel, s.sequence, s.log_time, s.publish_time, s.data.data(),
                       s.data.size());
}

}  // namespace kite::recorder
