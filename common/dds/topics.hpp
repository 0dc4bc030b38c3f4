// The one registry of topic names, their types and their QoS (DESIGN.md rule 3).
//
// | topic                    | type                       | kind     | QoS |
// |--------------------------|----------------------------|----------|--------------------------------------|
// | kite/measurement         | kite_msgs::Measurement     | periodic | best effort, volatile,
// keep-last 1, deadline | | kite/state               | kite_msgs::KiteState       | periodic | " |
// | guidance/heading_command | kite_msgs::HeadingCommand  | periodic |                 " | |
// steering/command         | kite_msgs::SteeringCommand | periodic |                 " | |
// steering/hold_plan       | kite_msgs::HoldPlan        | periodic |                 " | |
// sim/truth                | kite_msgs::SimTruth        | periodic |                 " | |
// model/parameters         | kite_msgs::ModelParameters | config   | reliable, transient-local,
// keep-last 1 | | guidance/reference_path  | kite_msgs::ReferencePath   | config   | " | |
// guidance/limits          | kite_msgs::TrackingLimits  | config   |                 " | |
// system/health            | kite_msgs::Health          | health   | reliable, volatile, keep-last
// 10     |
//
// Periodic deadline: readers request DdsSettings::deadline_ms() (16 ms by default for a
// 10 ms period: 15 ms effective, see settings.hpp), writers offer the same value
// (offered <= requested, so they match).
#pragma once

#include "dds/settings.hpp"

#include <string>
#include <vector>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>

namespace kite::dds {

enum class TopicKind {
  kPeriodic,  // 100 Hz stream: latest value only, a late sample is worthless
  kConfig,    // slow, must arrive, late joiners get the last value
  kHealth,    // status reports: must arrive, no history for late joiners
};

struct TopicSpec {
  const char* name;       // DDS topic name
  const char* type_name;  // DDS type name of the generated type, e.g. "kite_msgs::Measurement"
  TopicKind kind;
};

inline constexpr TopicSpec kMeasurement{"kite/measurement", "kite_msgs::Measurement",
                                        TopicKind::kPeriodic};
inline constexpr TopicSpec kKiteState{"kite/state", "kite_msgs::KiteState", TopicKind::kPeriodic};
inline constexpr TopicSpec kModelParameters{"model/parameters", "kite_msgs::ModelParameters",
                                            TopicKind::kConfig};
inline constexpr TopicSpec kReferencePath{"guidance/reference_path", "kite_msgs::ReferencePath",
                                          TopicKind::kConfig};
inline constexpr TopicSpec kTrackingLimits{"guidance/limits", "kite_msgs::TrackingLimits",
                                           TopicKind::kConfig};
inline constexpr TopicSpec kHeadingCommand{"guidance/heading_command", "kite_msgs::HeadingCommand",
                                           TopicKind::kPeriodic};
inline constexpr TopicSpec kSteeringCommand{"steering/command", "kite_msgs::SteeringCommand",
                                            TopicKind::kPeriodic};
inline constexpr TopicSpec kHoldPlan{"steering/hold_plan", "kite_msgs::HoldPlan",
                                     TopicKind::kPeriodic};
inline constexpr TopicSpec kSimTruth{"sim/truth", "kite_msgs::SimTruth", TopicKind::kPeriodic};
inline constexpr TopicSpec kHealth{"system/health", "kite_msgs::Health", TopicKind::kHealth};

inline constexpr TopicSpec kAllTopics[] = {
    kMeasurement,    kKiteState,       kModelParameters, kReferencePath, kTrackingLimits,
    kHeadingCommand, kSteeringCommand, kHoldPlan,        kSimTruth,      kHealth};

// Looks a topic up by name; nullptr if it is not one of ours.
const TopicSpec* find_topic(const char* name);

// Empty when every name is a periodic topic of the registry, else names the culprit
// (DdsSettings::reliable_topics; checked by Participant::create).
std::string check_reliable_topics(const std::vector<std::string>& names);

// History depth of system/health.
inline constexpr int kHealthDepth = 10;

eprosima::fastdds::dds::TopicQos topic_qos(const TopicSpec& spec);
eprosima::fastdds::dds::DataWriterQos writer_qos(const TopicSpec& spec, const DdsSettings& s);
eprosima::fastdds::dds::DataReaderQos reader_qos(const TopicSpec& spec, const DdsSettings& s);

}  // namespace kite::dds
