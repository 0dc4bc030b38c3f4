// RecordingFile: an MCAP file of project topics (docs/mcap.md profile) on top of
// kite::mcap::McapWriter: one omgidl Schema per type (the embedded, self-contained IDL
// text), one cdr Channel per topic with the registry QoS in its metadata, Messages with
// log time = reception and publish time = header.publish_stamp_ns.
// SampleQueue: the hand-over from DDS callback threads to the one thread that writes.
//
//   RecordingFile f;
//   if (auto s = f.open("run.mcap", {}, {{"recorder", "kite-recorder"}}); !s.ok()) ...
//   uint16_t ch = f.add_topic(kite::dds::kKiteState, "kite/state", settings);
//   SampleQueue q;                      // reader sinks: q.push(ch, view)
//   q.drain(std::chrono::milliseconds(100), [&](const QueuedSample& s) { f.write(s); });
//   f.close();
#pragma once

#include "dds/settings.hpp"
#include "dds/topics.hpp"
#include "mcap/writer.hpp"
#include "replay/topic_io.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace kite::recorder {

struct QueuedSample {
  uint16_t channel = 0;
  uint32_t sequence = 0;      // low 32 bits of header.seq
  uint64_t log_time = 0;      // [ns] reception
  uint64_t publish_time = 0;  // [ns] header.publish_stamp_ns (reception if 0)
  std::vector<uint8_t> data;  // serialized payload
};

// Multi-producer, single-consumer queue. Never drops: it grows (a recorder must not lose
// samples; memory is bounded by how far the writer falls behind). Element buffers keep
// their capacity, so steady state does not allocate.
class SampleQueue {
 public:
  void push(uint16_t channel, const replay::SampleView& v);
  // Waits up to `timeout` for samples, then calls `fn` for every queued one in push
  // order (outside the lock). Returns how many were handed out.
  size_t drain(std::chrono::nanoseconds timeout,
               const std::function<void(const QueuedSample&)>& fn);
  void wake();
  uint64_t pushed() const;
  size_t high_water() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<QueuedSample> pending_;
  size_t n_pending_ = 0;
  std::vector<QueuedSample> draining_;
  uint64_t pushed_ = 0;
  size_t high_water_ = 0;
  bool woken_ = false;
};

class RecordingFile {
 public:
  mcap::Status open(const std::string& path, const mcap::WriterOptions& options,
                    const mcap::KeyValueMap& run_metadata);
  // Registers the channel of `topic_name` carrying spec's type (schema added once per
  // type). Returns the channel id, 0 on error (see error()).
  uint16_t add_topic(const dds::TopicSpec& spec, const std::string& topic_name,
                     const dds::DdsSettings& settings);
  mcap::Status write(const QueuedSample& s);
  mcap::Status flush() { return writer_.flush(); }
  mcap::Status close() { return writer_.close(); }
  bool is_open() const { return writer_.is_open(); }
  const std::string& error() const { return error_; }
  const mcap::McapWriter& writer() const { return writer_; }

 private:
  mcap::McapWriter writer_;
  std::map<std::string, uint16_t> schema_ids_;
  std::string error_;
};

// Channel metadata of a registry topic (docs/mcap.md): type_name and qos.* keys of the
// writer QoS.
mcap::KeyValueMap channel_metadata(const dds::TopicSpec& spec, const dds::DdsSettings& s);

}  // namespace kite::recorder
