// DiscoveryWatch: the security alarm of the monitor (docs/security.md "Alarm"). A
// DomainParticipantListener that checks every discovered writer against the topic table
// (topics.hpp: the `writers` column and kAnyTopicWriters) and collects, as text events:
//  - unexpected-writer: a writer on one of our topics whose participant identity (the CN of
//    the authenticated certificate subject, or the participant name without security) is
//    not an allowed writer of that topic; also a writer of another type name;
//  - unknown-topic: a writer on a topic that is not in the table;
//  - authentication: a remote participant that failed authentication (PKI-DH);
//  - security-error: every Fast DDS SECURITY log error of this process (access control
//    refusals, handshake and crypto failures), with its message.
// Callbacks run on Fast DDS threads; take_events() hands the events to the owner's loop.
// Not for a 10 ms loop (allocates); the monitor polls it.
#pragma once

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace kite::dds {

struct SecurityEvent {
  std::string kind;  // unexpected-writer, unknown-topic, authentication, security-error
  std::string text;
};

struct SecurityCounts {
  uint64_t writers_seen = 0;
  uint64_t unexpected_writers = 0;
  uint64_t unknown_topics = 0;
  uint64_t authentication_failures = 0;
  uint64_t security_errors = 0;
};

// The identity of a writer is allowed on `topic` (topic table, kAnyTopicWriters), and
// `type_name` is the table's. Empty when fine, else why not. Pure.
std::string check_writer(const std::string& topic, const std::string& type_name,
                         const std::string& identity);

class DiscoveryWatch : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  // Registers a Fast DDS log consumer that forwards SECURITY errors to this watch (one
  // watch per process; the last one created receives them).
  DiscoveryWatch();
  ~DiscoveryWatch() override;

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void onParticipantAuthentication(
      eprosima::fastdds::dds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

  std::vector<SecurityEvent> take_events();
  // Lock-free (atomic counters): safe in a 10 ms loop (HealthReporter::poll).
  SecurityCounts counts() const noexcept;

  void add(const std::string& kind, const std::string& text);  // also used by the log consumer

 private:
  mutable std::mutex mutex_;
  std::vector<SecurityEvent> events_;
  std::atomic<uint64_t> writers_seen_{0};
  std::atomic<uint64_t> unexpected_writers_{0};
  std::atomic<uint64_t> unknown_topics_{0};
  std::atomic<uint64_t> authentication_failures_{0};
  std::atomic<uint64_t> security_errors_{0};
  // Participant GUID prefix (text) -> identity (certificate CN, else participant name).
  std::map<std::string, std::string> identities_;
};

}  // namespace kite::dds
