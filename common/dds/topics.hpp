// The one registry of topic names, their types and their QoS (DESIGN.md rule 3).
//
// Writers (who may publish, the permissions documents are generated from it): see the
// `writers` column of each TopicSpec below.
//
// | topic                    | type                       | kind     | QoS                                          |
// |--------------------------|----------------------------|----------|----------------------------------------------|
// | kite/measurement         | kite_msgs::Measurement     | periodic | best effort, volatile, keep-last 1, deadline |
// | kite/state               | kite_msgs::KiteState       | periodic |                      "                       |
// | guidance/heading_command | kite_msgs::HeadingCommand  | periodic |                      "                       |
// | steering/command         | kite_msgs::SteeringCommand | periodic |                      "                       |
// | steering/hold_plan       | kite_msgs::HoldPlan        | periodic |                      "                       |
// | sim/truth                | kite_msgs::SimTruth        | periodic |                      "                       |
// | model/parameters         | kite_msgs::ModelParameters | config   | reliable, transient-local, keep-last 1       |
// | guidance/reference_path  | kite_msgs::ReferencePath   | config   |                      "                       |
// | guidance/limits          | kite_msgs::TrackingLimits  | config   |                      "                       |
// | system/health            | kite_msgs::Health          | health   | reliable, volatile, keep-last 10             |
// | system/ownership         | kite_msgs::OwnershipRequest| command  |                      "                       |
//
// Ownership (issue 14, docs/services.md "Standby and swap"): the output topics of the
// services that may run as several instances (TopicSpec::exclusive: kite/state,
// model/parameters, guidance/reference_path, guidance/limits, guidance/heading_command,
// steering/command, steering/hold_plan) are EXCLUSIVE on topic, writers and readers: a
// reader takes only the samples of the strongest live writer; the writer's strength is
// DdsSettings::ownership_strength (service.ownership_strength / --strength), changeable at
// run time (system/ownership). Every endpoint of such a topic, tools included, gets the same
// kind from this registry (a SHARED reader would not match an EXCLUSIVE writer).
//
// A periodic topic named in dds.reliable_topics is sent reliable instead (keep-last 1,
// heartbeat every period; docs/dds.md has the measured comparison).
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
  kCommand,   // requests to services (system/ownership): must arrive, no history
};

struct TopicSpec {
  const char* name;       // DDS topic name
  const char* type_name;  // DDS type name of the generated type, e.g. "kite_msgs::Measurement"
  TopicKind kind;
  // The participant identities (service names) that may publish the topic, separated by
  // spaces. The signed permissions documents are generated from this column
  // (deploy/security/kite-keystore, via `kite-topics --json`); the monitor names any other
  // writer it discovers. kAnyTopicWriters may publish every topic besides.
  const char* writers = "";
  // EXCLUSIVE ownership (issue 14): readers take only the strongest live writer's samples.
  // True for the outputs of the services that run hot standbys.
  bool exclusive = false;
};

// Identities allowed to publish every topic: replay plays recorded topics back into a
// service under test (docs/security.md: never deploy the replay identity on a flight host).
inline constexpr const char* kAnyTopicWriters = "replay";
// Identities that subscribe only (no topic lists them as a writer). The identities of the
// project are the writers of every topic, kAnyTopicWriters and these.
inline constexpr const char* kSubscribeOnly = "monitor recorder viewer";

inline constexpr TopicSpec kMeasurement{"kite/measurement", "kite_msgs::Measurement",
                                        TopicKind::kPeriodic, "sensor_acquisition"};
inline constexpr TopicSpec kKiteState{"kite/state", "kite_msgs::KiteState", TopicKind::kPeriodic,
                                      "estimator", true};
inline constexpr TopicSpec kModelParameters{"model/parameters", "kite_msgs::ModelParameters",
                                            TopicKind::kConfig, "estimator", true};
inline constexpr TopicSpec kReferencePath{"guidance/reference_path", "kite_msgs::ReferencePath",
                                          TopicKind::kConfig, "path_planner", true};
inline constexpr TopicSpec kTrackingLimits{"guidance/limits", "kite_msgs::TrackingLimits",
                                           TopicKind::kConfig, "path_planner", true};
inline constexpr TopicSpec kHeadingCommand{"guidance/heading_command", "kite_msgs::HeadingCommand",
                                           TopicKind::kPeriodic, "mpc_guidance", true};
inline constexpr TopicSpec kSteeringCommand{"steering/command", "kite_msgs::SteeringCommand",
                                            TopicKind::kPeriodic, "tracking_loop", true};
inline constexpr TopicSpec kHoldPlan{"steering/hold_plan", "kite_msgs::HoldPlan",
                                     TopicKind::kPeriodic, "tracking_loop", true};
inline constexpr TopicSpec kSimTruth{"sim/truth", "kite_msgs::SimTruth", TopicKind::kPeriodic,
                                     "kite_sim"};
inline constexpr TopicSpec kHealth{"system/health", "kite_msgs::Health", TopicKind::kHealth,
                                   "sensor_acquisition estimator path_planner mpc_guidance "
                                   "tracking_loop kite_sim"};

// Ownership requests (issue 14): written by deploy/kite-swap (identity "kite_swap": identities are letters, digits and _).
inline constexpr TopicSpec kOwnership{"system/ownership", "kite_msgs::OwnershipRequest",
                                      TopicKind::kCommand, "kite_swap"};

inline constexpr TopicSpec kAllTopics[] = {kMeasurement,     kKiteState,      kModelParameters,
                                           kReferencePath,   kTrackingLimits, kHeadingCommand,
                                           kSteeringCommand, kHoldPlan,       kSimTruth,
                                           kHealth,          kOwnership};

// Looks a topic up by name; nullptr if it is not one of ours.
const TopicSpec* find_topic(const char* name);

// Empty when every name is a periodic topic of the registry, else names the culprit
// (DdsSettings::reliable_topics; checked by Participant::create).
std::string check_reliable_topics(const std::vector<std::string>& names);

// History depth of system/health.
inline constexpr int kHealthDepth = 10;

eprosima::fastdds::dds::TopicQos topic_qos(const TopicSpec& spec);
// The writer QoS; an exclusive topic's writer carries s.ownership_strength.
eprosima::fastdds::dds::DataWriterQos writer_qos(const TopicSpec& spec, const DdsSettings& s);
eprosima::fastdds::dds::DataReaderQos reader_qos(const TopicSpec& spec, const DdsSettings& s);

}  // namespace kite::dds
