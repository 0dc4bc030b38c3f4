#include "replay/topic_io.hpp"

#include "dds/endpoint.hpp"
#include "dds/messages.hpp"
#include "dds/stamp.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <mutex>

namespace kite::replay {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;

fdds::DataReaderQos recording_reader_qos(const dds::TopicSpec& spec, const dds::DdsSettings& s,
                                         int32_t depth) {
  fdds::DataReaderQos q = dds::reader_qos(spec, s);
  // No deadline requested: matches any offered deadline, and a recorder is no consumer
  // whose missing input must be acted on.
  q.deadline().period = eprosima::fastrtps::c_TimeInfinite;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  q.resource_limits().max_samples = depth;
  q.resource_limits().max_samples_per_instance = depth;
  q.resource_limits().allocated_samples = depth < 100 ? depth : 100;
  // No data-sharing: with it the reader reads from the WRITER's pool, whose KEEP_LAST 1
  // slot the next sample overwrites if this reader was late (lost under load). Off, the
  // sample is copied into this reader's deep history on arrival.
  q.data_sharing().off();
  return q;
}

namespace {

template <class T, class PubSubT>
class TypedReader final : public SampleReader, public fdds::DataReaderListener {
 public:
  static dds::Result<std::unique_ptr<SampleReader>> create(dds::Participant& p,
                                                           const dds::TopicSpec& spec,
                                                           SampleSink sink,
                                                           const std::string& topic_name) {
    std::unique_ptr<TypedReader> r(new TypedReader(p, std::move(sink)));
    r->name_ = topic_name.empty() ? spec.name : topic_name;
    dds::TopicSpec named = spec;
    named.name = r->name_.c_str();
    auto topic = p.topic(named, fdds::TypeSupport(new PubSubT()));
    if (!topic) return dds::Error{topic.error()};
    fdds::StatusMask mask = fdds::StatusMask::data_available();
    mask << fdds::StatusMask::subscription_matched() << fdds::StatusMask::sample_lost();
    r->subscriber_ = p.subscriber(named);
    r->reader_ = r->subscriber_->create_datareader(*topic, recording_reader_qos(spec, p.settings()),
                                                   r.get(), mask);
    if (r->reader_ == nullptr) {
      return dds::Error{"could not create the recording reader of '" + r->name_ + "'"};
    }
    return std::unique_ptr<SampleReader>(std::move(r));
  }
  ~TypedReader() override {
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      subscriber_->delete_datareader(reader_);
    }
  }

  int32_t matched_writers() const override { return matched_.load(); }
  uint64_t received() const override { return received_.load(); }
  uint64_t lost() const override { return lost_.load(); }

  void on_data_available(fdds::DataReader* reader) override {
    // SHM and UDP receive threads may both call in.
    std::lock_guard<std::mutex> lock(mutex_);
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const uint64_t now = dds::now_ns();
      const uint32_t need = type_.getSerializedSizeProvider(&sample_)();
      if (payload_.max_size < need) payload_.reserve(need);
      payload_.length = 0;
      payload_.pos = 0;
      if (!type_.serialize(&sample_, &payload_)) continue;
      SampleView v;
      v.data = payload_.data;
      v.size = payload_.length;
      v.reception_ns = now;
      v.publish_ns = sample_.header().publish_stamp_ns();
      v.stamp_ns = sample_.header().stamp_ns();
      v.seq = sample_.header().seq();
      received_.fetch_add(1);
      sink_(v);
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    matched_.store(s.current_count);
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) override {
    lost_.fetch_add(static_cast<uint64_t>(s.total_count_change));
  }

 private:
  TypedReader(dds::Participant& p, SampleSink sink) : participant_(p), sink_(std::move(sink)) {}
  dds::Participant& participant_;
  fdds::Subscriber* subscriber_ = nullptr;
  SampleSink sink_;
  std::string name_;
  fdds::DataReader* reader_ = nullptr;
  std::mutex mutex_;
  T sample_{};
  PubSubT type_;
  SerializedPayload_t payload_{1024};
  std::atomic<int32_t> matched_{0};
  std::atomic<uint64_t> received_{0};
  std::atomic<uint64_t> lost_{0};
};

template <class T, class PubSubT>
class TypedWriter final : public SampleWriter {
 public:
  static dds::Result<std::unique_ptr<SampleWriter>> create(dds::Participant& p,
                                                           const dds::TopicSpec& spec,
                                                           const std::string& topic_name) {
    std::unique_ptr<TypedWriter> w(new TypedWriter());
    w->name_ = topic_name.empty() ? spec.name : topic_name;
    dds::TopicSpec named = spec;
    named.name = w->name_.c_str();
    auto writer = dds::Writer<T, PubSubT>::create(p, named);
    if (!writer) return dds::Error{writer.error()};
    w->writer_ = std::move(*writer);
    return std::unique_ptr<SampleWriter>(std::move(w));
  }
  ~TypedWriter() override = default;

  bool write(const uint8_t* data, size_t size) override {
    return prepare(data, size) && write_prepared();
  }
  bool prepare(const uint8_t* data, size_t size) override {
    const size_t room = std::max<size_t>(size, type_.m_typeSize);
    if (room > payload_.max_size) payload_.reserve(static_cast<uint32_t>(room));
    std::memcpy(payload_.data, data, size);
    payload_.length = static_cast<uint32_t>(size);
    payload_.pos = 0;
    bool ok = false;
    try {
      ok = type_.deserialize(&payload_, &sample_);
    } catch (const std::exception& e) {
      // A recording made before fields were appended at the end of the type (the project
      // only extends types at the end, e.g. Health's "security (issue 13)" block): its
      // payload is shorter than the layout; read it with the appended fields zero.
      if (size < type_.m_typeSize && zero_extended_retry(size)) return true;
      error_ = "'" + name_ + "': payload of " + std::to_string(size) +
               " bytes does not deserialize as " + writer_->spec().type_name + ": " + e.what();
      return false;
    }
    if (!ok && size < type_.m_typeSize && zero_extended_retry(size)) return true;  // see above
    if (!ok) {
      error_ = "'" + name_ + "': payload of " + std::to_string(size) +
               " bytes does not deserialize as " + writer_->spec().type_name;
      return false;
    }
    return true;
  }
  bool zero_extended_retry(size_t size) {
    std::memset(payload_.data + size, 0, type_.m_typeSize - size);
    payload_.length = type_.m_typeSize;
    payload_.pos = 0;
    try {
      return type_.deserialize(&payload_, &sample_);
    } catch (const std::exception&) {
      return false;
    }
  }
  bool write_prepared() override {
    if (!writer_->write_as_is(sample_)) {
      error_ = "'" + name_ + "': DDS refused the write";
      return false;
    }
    return true;
  }
  int32_t matched_readers() const override { return writer_->matched_readers(); }
  uint64_t written() const override { return writer_->written(); }
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) override {
    const auto ms = timeout.count();
    eprosima::fastrtps::Duration_t d(static_cast<int32_t>(ms / 1000),
                                     static_cast<uint32_t>((ms % 1000) * 1000000));
    return writer_->raw()->wait_for_acknowledgments(d) == ReturnCode_t::RETCODE_OK;
  }
  const std::string& error() const override { return error_; }

 private:
  TypedWriter() = default;
  std::string name_;
  std::unique_ptr<dds::Writer<T, PubSubT>> writer_;
  T sample_{};
  PubSubT type_;
  SerializedPayload_t payload_{1024};
  std::string error_;
};

template <class T, class PubSubT>
class Ops final : public TypeOps {
 public:
  explicit Ops(const char* name) : name_(name) {}
  const char* type_name() const override { return name_; }
  dds::Result<std::unique_ptr<SampleReader>> make_reader(
      dds::Participant& p, const dds::TopicSpec& spec, SampleSink sink,
      const std::string& topic_name) const override {
    return TypedReader<T, PubSubT>::create(p, spec, std::move(sink), topic_name);
  }
  dds::Result<std::unique_ptr<SampleWriter>> make_writer(
      dds::Participant& p, const dds::TopicSpec& spec,
      const std::string& topic_name) const override {
    return TypedWriter<T, PubSubT>::create(p, spec, topic_name);
  }

 private:
  const char* name_;
};

}  // namespace

const TypeOps* find_type_ops(const std::string& type_name) {
  using namespace kite_msgs;  // NOLINT(google-build-using-namespace): the generated types
  static const Ops<Measurement, MeasurementPubSubType> measurement("kite_msgs::Measurement");
  static const Ops<KiteState, KiteStatePubSubType> state("kite_msgs::KiteState");
  static const Ops<ModelParameters, ModelParametersPubSubType> params("kite_msgs::ModelParameters");
  static const Ops<ReferencePath, ReferencePathPubSubType> path("kite_msgs::ReferencePath");
  static const Ops<TrackingLimits, TrackingLimitsPubSubType> limits("kite_msgs::TrackingLimits");
  static const Ops<HeadingCommand, HeadingCommandPubSubType> heading("kite_msgs::HeadingCommand");
  static const Ops<SteeringCommand, SteeringCommandPubSubType> steering(
      "kite_msgs::SteeringCommand");
  static const Ops<HoldPlan, HoldPlanPubSubType> hold("kite_msgs::HoldPlan");
  static const Ops<SimTruth, SimTruthPubSubType> truth("kite_msgs::SimTruth");
  static const Ops<Health, HealthPubSubType> health("kite_msgs::Health");
  static const Ops<OwnershipRequest, OwnershipRequestPubSubType> ownership(
      "kite_msgs::OwnershipRequest");
  static const TypeOps* const all[] = {&measurement, &state, &params, &path,   &limits,   &heading,
                                       &steering,    &hold,  &truth,  &health, &ownership};
  for (const TypeOps* o : all) {
    if (type_name == o->type_name()) return o;
  }
  return nullptr;
}

}  // namespace kite::replay
