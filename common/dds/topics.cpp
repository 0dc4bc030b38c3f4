#include "dds/topics.hpp"

#include <algorithm>
#include <cstring>

namespace kite::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

namespace {

// Reader history depth of the EXCLUSIVE topics (reader_qos explains why not 1).
constexpr int kExclusiveReaderDepth = 2;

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
      for (const auto& t : s.reliable_topics) {
        if (t == spec.name) q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      }
      break;
    case TopicKind::kConfig:
      q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 1;
      break;
    case TopicKind::kHealth:
    case TopicKind::kCommand:
      q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = kHealthDepth;
      break;
  }
  q.ownership().kind = spec.exclusive ? fdds::EXCLUSIVE_OWNERSHIP_QOS : fdds::SHARED_OWNERSHIP_QOS;
}

}  // namespace

const TopicSpec* find_topic(const char* name) {
  for (const TopicSpec& t : kAllTopics) {
    if (std::strcmp(t.name, name) == 0) return &t;
  }
  return nullptr;
}

std::string check_reliable_topics(const std::vector<std::string>& names) {
  for (const auto& t : names) {
    const TopicSpec* spec = find_topic(t.c_str());
    if (spec == nullptr || spec->kind != TopicKind::kPeriodic) {
      return "dds.reliable_topics: '" + t + "' is not a periodic topic (dds/topics.hpp)";
    }
  }
  return {};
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
  if (spec.exclusive) q.ownership_strength().value = s.ownership_strength;
  if (spec.kind == TopicKind::kPeriodic && q.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS) {
    // A lost sample can only be repaired before the next one replaces it (keep-last 1):
    // announce every period, answer a NACK at once, never block the writer.
    q.reliable_writer_qos().times.heartbeatPeriod =
        Duration_t(static_cast<long double>(s.period_s));
    q.reliable_writer_qos().times.nackResponseDelay = Duration_t(0, 0);
    q.reliability().max_blocking_time = Duration_t(0, 0);
  }
  // Let the (unbounded-size) sequences of generated types reuse their memory.
  q.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return q;
}

fdds::DataReaderQos reader_qos(const TopicSpec& spec, const DdsSettings& s) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  apply_kind(q, spec, s);
  // EXCLUSIVE topics: room for one more sample than keep-last 1. Fast DDS 2.9 makes room in
  // a full keep-last instance BEFORE the ownership check, so a standby's sample arriving
  // just after the owner's (both compute the same input at once) evicted the owner's
  // untaken sample and was then dropped itself: readers that take in their loop (kWait)
  // saw nothing (measured: mpc_guidance never got a kite/state with an estimator standby).
  // Every reader takes all samples and uses the newest, so depth 2 changes nothing else.
  if (spec.exclusive) q.history().depth = std::max(q.history().depth, kExclusiveReaderDepth);
  if (!s.data_sharing) q.data_sharing().off();
  q.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return q;
}

}  // namespace kite::dds
