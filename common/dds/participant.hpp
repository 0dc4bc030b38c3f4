// The only way the project creates DDS participants: from the project profile, built in
// code from DdsSettings, and checked after creation (DESIGN.md "DDS stays on loopback").
//
// Profile: builtin transports off; UDPv4 with interfaceWhiteList = allowed addresses (plus
// SHM only when DdsSettings::shared_memory is set: off by default, docs/dds.md); metatraffic
// unicast locators and initial peers on those addresses (port 0: Fast DDS fills the standard RTPS
// ports per domain and participant id, initial peers for participant ids
// 0..max_initial_peers_range-1), hence no multicast locator at all; optional discovery-server
// client; participant lease 3 s / announcement 1 s. deploy/dds/kite_loopback.xml is the same
// profile as XML, for external tools.
//
// Example (a service shell):
//
//   kite::dds::DdsSettings s;                        // or from config
//   auto p = kite::dds::Participant::create(s, "estimator");
//   if (!p) { spdlog::error("{}", p.error()); return 1; }
//   auto meas = kite::dds::Reader<kite_msgs::Measurement,
//                                 kite_msgs::MeasurementPubSubType>::create(**p,
//                                 kite::dds::kMeasurement);
//   auto state = kite::dds::Writer<kite_msgs::KiteState,
//                                  kite_msgs::KiteStatePubSubType>::create(**p,
//                                  kite::dds::kKiteState);
//   // ... destroy readers/writers before the Participant (declare the Participant first).
#pragma once

#include "dds/discovery_watch.hpp"
#include "dds/result.hpp"
#include "dds/settings.hpp"
#include "dds/topics.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace kite::dds {

namespace fdds = eprosima::fastdds::dds;

// The project profile as a DomainParticipantQos (pure: no entity is created).
// `settings` must be valid (settings.validate() empty).
fdds::DomainParticipantQos build_participant_qos(const DdsSettings& settings,
                                                 const std::string& name);

// The DDS Security properties of a participant named `name` (PKI-DH, Access-Permissions,
// AES-GCM-GMAC; file: URIs of the keystore's files for its identity, see security.hpp).
// build_participant_qos adds them when settings.security.enabled.
std::vector<std::pair<std::string, std::string>> security_properties(const SecuritySettings& sec,
                                                                     const std::string& name);

// Empty when security is off or the QoS carries every security property; else what is
// missing (checked on the created participant's QoS).
std::string check_security_qos(const fdds::DomainParticipantQos& qos, const SecuritySettings& sec,
                               const std::string& name);

// Pure check of a participant QoS against the confinement rules. Returns an empty string
// when the QoS is acceptable, else a message naming what is wrong: builtin transports on;
// a transport other than SHM/UDPv4; a UDPv4 transport with an empty whitelist (= every
// interface) or a whitelist entry outside `allowed`; any multicast locator (metatraffic,
// default or initial peer); an empty metatraffic unicast list (Fast DDS would then add
// multicast defaults) or empty initial peers in simple discovery (multicast peer added);
// any UDP locator / discovery-server locator whose address is not in `allowed`.
std::string check_participant_qos(const fdds::DomainParticipantQos& qos,
                                  const std::vector<std::string>& allowed);

// Validates the settings, with security on checks the keystore files of the identity
// (check_security_files: "dds.security: FILE: reason"), refuses a ROS_DISCOVERY_SERVER environment
// (it would change discovery behind the QoS; configure DdsSettings::discovery_server instead),
// creates the participant on settings.domain_id, reads back its QoS and checks it with
// check_participant_qos, then checks that every UDP socket of the process is bound to an
// allowed address (/proc/self/net/udp; 0.0.0.0 is refused). On any failure nothing is
// left behind and the error names the culprit. The caller owns the participant (delete
// with destroy_participant). Create participants after the allowed interfaces are up:
// Fast DDS reads the whitelist once and silently never communicates otherwise.
// `listener` (optional, outlives the participant): discovery callbacks only, e.g. the
// monitor's DiscoveryWatch (discovery_watch.hpp). Participant::create without one gives the
// participant its own DiscoveryWatch (the security counters of system/health).
Result<fdds::DomainParticipant*> create_participant(
    const DdsSettings& settings, const std::string& name,
    fdds::DomainParticipantListener* listener = nullptr);
// Deletes everything the participant contains, then the participant. nullptr is fine.
void destroy_participant(fdds::DomainParticipant* p);

// RAII owner of a participant with one publisher and one subscriber and the topics
// created on it (each topic and type once). Readers and writers refer to it and must be
// destroyed before it. Setup-time only; not thread-safe against concurrent teardown.
// The DDS partition of the endpoints of a kite_msgs type: "<type name>@<hash>", the hash
// being the 14-byte equivalence hash (hex) of the type's complete XTypes TypeObject, which
// fastddsgen -typeobject generates from the IDL (idl/CMakeLists.txt). Two endpoints of
// the same type name and another layout (e.g. a service built from another IDL version)
// are in different partitions, so the EDP never matches them: Fast DDS 2.9.1's own
// TypeInformation/TypeObject check does not refuse them (measured, docs/security.md
// "Type consistency"). Empty when the type has no registered TypeObject.
// `register_kite_types` = false: the TypeObject already registered under that name is used
// (tests/security/type_probe, a type of another layout).
std::string type_partition(const char* type_name, bool register_kite_types = true);

class Participant {
 public:
  static Result<std::unique_ptr<Participant>> create(
      const DdsSettings& settings, const std::string& name,
      fdds::DomainParticipantListener* listener = nullptr);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  fdds::DomainParticipant* raw() const { return participant_; }
  // The publisher / subscriber of the type of `spec` (created by topic(); nullptr before).
  // Each type has its own, in the partition type_partition(spec.type_name): the guard of
  // type consistency (docs/security.md "Type consistency").
  fdds::Publisher* publisher(const TopicSpec& spec);
  fdds::Subscriber* subscriber(const TopicSpec& spec);
  const DdsSettings& settings() const { return settings_; }
  const std::string& name() const { return name_; }
  // The DiscoveryWatch of this participant (its own, or the listener given to create() when
  // that is one); nullptr when another listener was given.
  DiscoveryWatch* discovery_watch() const { return watch_; }

  // The topic `spec` with type `type` (registered on first use), and the publisher and
  // subscriber of its type. Refuses a type whose name differs from spec.type_name, so a
  // topic can never carry the wrong type.
  Result<fdds::Topic*> topic(const TopicSpec& spec, const fdds::TypeSupport& type);

 private:
  Participant(const DdsSettings& s, std::string name, fdds::DomainParticipant* p);
  DdsSettings settings_;
  std::string name_;
  fdds::DomainParticipant* participant_ = nullptr;
  std::unique_ptr<DiscoveryWatch> own_watch_;  // destroyed after participant_ (~Participant)
  DiscoveryWatch* watch_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*> topics_;
  std::map<std::string, fdds::Publisher*> publishers_;    // by type name
  std::map<std::string, fdds::Subscriber*> subscribers_;  // by type name
};

}  // namespace kite::dds
