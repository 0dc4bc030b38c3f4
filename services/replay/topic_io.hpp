// Type-erased access to the project topics for the recorder and replay: serialized CDR
// payloads in and out of DDS, for every type of the topic registry (common/dds/topics.hpp).
//
// Readers take every sample (deep KEEP_LAST history, no deadline requested: compatible
// with any offered deadline; reliable/transient-local on config topics so late joiners
// still get the last value) and hand the sample serialized by its PubSubType's
// serialize() (4-byte encapsulation header + XCDR1 body, exactly what is on the wire) to
// a sink, on the DDS callback thread. Writers take such a payload, deserialize it into a
// preallocated sample and write it unchanged (header included: the stamps are data)
// with the registry QoS of the original topic, possibly under another topic name.
//
//   auto ops = kite::replay::find_type_ops("kite_msgs::KiteState");
//   auto w = ops->make_writer(participant, *kite::dds::find_topic("kite/state"), "test/state");
//   (*w)->write(bytes, size);
#pragma once

#include "dds/participant.hpp"
#include "dds/result.hpp"
#include "dds/topics.hpp"
#include "replay/sample_header.hpp"  // read_header, same_except_publish_stamp (common/)

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace kite::replay {

// One received sample, valid only during the call. Times in ns, CLOCK_REALTIME.
struct SampleView {
  const uint8_t* data = nullptr;  // serialized payload incl. encapsulation header
  size_t size = 0;
  uint64_t reception_ns = 0;  // now_ns() when taken
  uint64_t publish_ns = 0;    // header.publish_stamp_ns of the sample
  uint64_t stamp_ns = 0;      // header.stamp_ns
  uint64_t seq = 0;           // header.seq
};
using SampleSink = std::function<void(const SampleView&)>;

class SampleReader {
 public:
  virtual ~SampleReader() = default;
  virtual int32_t matched_writers() const = 0;
  virtual uint64_t received() const = 0;
  virtual uint64_t lost() const = 0;  // sample_lost status (best-effort gaps seen by DDS)
};

class SampleWriter {
 public:
  virtual ~SampleWriter() = default;
  // Deserializes `data` into the typed sample and writes it as is. False (with error())
  // if the payload does not deserialize or DDS refused.
  virtual bool write(const uint8_t* data, size_t size) = 0;
  // The two halves of write(): prepare() deserializes into the writer's one typed sample
  // (allocation only when a sequence grows), write_prepared() hands it to DDS. The timed
  // replay prepares the next message before it sleeps, so only the DDS write is on the
  // clock.
  virtual bool prepare(const uint8_t* data, size_t size) = 0;
  virtual bool write_prepared() = 0;
  virtual int32_t matched_readers() const = 0;
  virtual uint64_t written() const = 0;
  // Reliable topics: blocks until every matched reader acknowledged (or timeout).
  virtual bool wait_for_acknowledgments(std::chrono::milliseconds timeout) = 0;
  virtual const std::string& error() const = 0;
};

// The reader QoS of the recorder for `spec`: registry QoS, no deadline, KEEP_LAST
// `depth` so that a burst between two callbacks is not overwritten, data-sharing off
// (a late reader would lose samples overwritten in the writer's depth-1 pool).
eprosima::fastdds::dds::DataReaderQos recording_reader_qos(const dds::TopicSpec& spec,
                                                           const dds::DdsSettings& s,
                                                           int32_t depth = 1000);

class TypeOps {
 public:
  virtual ~TypeOps() = default;
  virtual const char* type_name() const = 0;
  // Reader of `topic_name` (default spec.name) with recording_reader_qos.
  virtual dds::Result<std::unique_ptr<SampleReader>> make_reader(
      dds::Participant& p, const dds::TopicSpec& spec, SampleSink sink,
      const std::string& topic_name = {}) const = 0;
  // Writer of `topic_name` (default spec.name) with the registry writer QoS of `spec`.
  virtual dds::Result<std::unique_ptr<SampleWriter>> make_writer(
      dds::Participant& p, const dds::TopicSpec& spec,
      const std::string& topic_name = {}) const = 0;
};

// nullptr if `type_name` is not a project type.
const TypeOps* find_type_ops(const std::string& type_name);

}  // namespace kite::replay
