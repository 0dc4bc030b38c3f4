#include "dds/topics.hpp"

#include <cstring>

namespace kite::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

namespace {

Duration_t millis(uint32_t ms) {
  return Duration_t(static_cast<int32_t>(ms / 1000), (ms % 1000) * 1000000u);
}

// The parts common to topic, writer and reader QoS of one kind.
template <class Q>
void apply_kind(Q& q, const TopicSpec& spec, const DdsSettings& s) {
  switch (spec.kind) {
    case TopicKind::kPeriodic:
      q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
      q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 1;
      q.deadline().period = millis(s.deadline_ms());
      break;
    case TopicKind::kConfig:
      q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 1;
      break;
    case TopicKind::kHealth:
      q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = kHealthDepth;
      break;
  }
}

}  // namespace

const TopicSpec* find_topic(const char* name) {
  for (const TopicSpec& t : kAllTopics) {
    if (std::strcmp(t.name, name) == 0) return &t;
  }
  return nullptr;
}

fdds::TopicQos topic_qos(const TopicSpec& spec) {
  fdds::TopicQos q = fdds::TOPIC_QOS_DEFAULT;
  // The topic QoS carries no deadline: the endpoints carry it from the settings.
  DdsSettings no_deadline;
  apply_kind(q, spec, no_deadline);
  q.deadline().period = eprosima::fastrtps::c_TimeInfinite;
  return q;
}

fdds::DataWriterQos writer_qos(const TopicSpec& spec, const DdsSettings& s) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  apply_kind(q, spec, s);
  if (!s.data_sharing) q.data_sharing().off();
  // Let the (unbounded-size) sequences of generated types reuse their memory.
  q.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return q;
}

fdds::DataReaderQos reader_qos(const TopicSpec& spec, const DdsSettings& s) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  apply_kind(q, spec, s);
  if (!s.data_sharing) q.data_sharing().off();
  q.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return q;
}

}  // namespace kite::dds
