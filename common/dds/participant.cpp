#include "dds/participant.hpp"

#include "dds/security.hpp"
#include "dds/socket_check.hpp"
#include "dds/topics.hpp"
#include "kite_msgs/type_objects.h"

#include <fastrtps/types/TypeObjectFactory.h>

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace kite::dds {

namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastdds::rtps::SharedMemTransportDescriptor;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
using eprosima::fastrtps::Duration_t;
using rtps::IPLocator;
using rtps::Locator_t;

namespace {

Locator_t udp_locator(const std::string& address, uint32_t port) {
  Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(l, address);
  l.port = port;
  return l;
}

Duration_t seconds(double s) {
  const auto sec = static_cast<int32_t>(s);
  const auto nsec = static_cast<uint32_t>((s - sec) * 1e9);
  return Duration_t(sec, nsec);
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// Checks one locator list; `what` names the list in the message.
std::string check_locators(const rtps::LocatorList_t& list, const char* what,
                           const std::vector<std::string>& allowed) {
  for (const Locator_t& l : list) {
    if (l.kind == LOCATOR_KIND_SHM) continue;  // shared memory never leaves the host
    if (l.kind != LOCATOR_KIND_UDPv4) {
      std::ostringstream e;
      e << what << ": locator of kind " << l.kind << " (" << l
        << ") refused: only UDPv4 and SHM are allowed";
      return e.str();
    }
    if (IPLocator::isMulticast(l)) {
      std::ostringstream e;
      e << what << ": multicast locator " << IPLocator::ip_to_string(l) << ":" << l.port
        << " refused";
      return e.str();
    }
    const std::string ip = IPLocator::ip_to_string(l);
    if (!contains(allowed, ip)) {
      std::ostringstream e;
      e << what << ": address " << ip << " is not in the allowed list";
      return e.str();
    }
  }
  return {};
}

}  // namespace

fdds::DomainParticipantQos build_participant_qos(const DdsSettings& s, const std::string& name) {
  fdds::DomainParticipantQos q;
  q.name(name);

  auto& t = q.transport();
  t.use_builtin_transports = false;
  t.user_transports.clear();
  if (s.shared_memory) {
    auto shm = std::make_shared<SharedMemTransportDescriptor>();
    t.user_transports.push_back(shm);
  }
  auto udp = std::make_shared<UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = s.allowed_addresses;
  udp->maxInitialPeersRange = s.max_initial_peers_range;
  udp->receiveBufferSize = s.socket_receive_buffer_bytes;  // 0: the OS default
  t.user_transports.push_back(udp);

  auto& w = q.wire_protocol();
  auto& b = w.builtin;
  b.metatrafficUnicastLocatorList.clear();
  b.metatrafficMulticastLocatorList.clear();
  b.initialPeersList.clear();
  w.default_unicast_locator_list.clear();
  w.default_multicast_locator_list.clear();
  // Port 0: Fast DDS assigns the standard metatraffic unicast port of this participant
  // (7400 + 250 domain + 10 + 2 participant_id) and expands initial peers over
  // participant ids 0..maxInitialPeersRange-1. Addresses that are not local interfaces are
  // dropped from the metatraffic list by the whitelist (they are remote hosts' addresses).
  for (const auto& a : s.allowed_addresses) {
    b.metatrafficUnicastLocatorList.push_back(udp_locator(a, 0));
  }
  for (const auto& a : s.peers()) {
    b.initialPeersList.push_back(udp_locator(a, 0));
  }
  b.discovery_config.leaseDuration = seconds(s.lease_duration_s);
  b.discovery_config.leaseDuration_announcementperiod = seconds(s.announcement_period_s);

  if (s.discovery_server.enabled) {
    const auto& ds = s.discovery_server;
    b.discovery_config.discoveryProtocol = ds.super_client ? rtps::DiscoveryProtocol_t::SUPER_CLIENT
                                                           : rtps::DiscoveryProtocol_t::CLIENT;
    rtps::RemoteServerAttributes server;
    rtps::get_server_client_default_guidPrefix(static_cast<int>(ds.server_id), server.guidPrefix);
    server.metatrafficUnicastLocatorList.push_back(udp_locator(ds.address, ds.port));
    b.discovery_config.m_DiscoveryServers.push_back(server);
    // Clients talk to the server only.
    b.initialPeersList.clear();
  } else {
    b.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::SIMPLE;
  }
  if (s.security.enabled) {
    for (const auto& [k, v] : security_properties(s.security, name)) {
      q.properties().properties().emplace_back(k, v);
    }
  }
  return q;
}

std::vector<std::pair<std::string, std::string>> security_properties(const SecuritySettings& sec,
                                                                     const std::string& name) {
  SecuritySettings abs = sec;
  std::error_code ec;
  const auto dir = std::filesystem::absolute(sec.keystore, ec);
  if (!ec) abs.keystore = dir.lexically_normal().string();
  const SecurityFiles f = security_files(abs, security_identity(sec, name));
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", "file://" + f.identity_ca},
      {auth + "identity_certificate", "file://" + f.certificate},
      {auth + "private_key", "file://" + f.private_key},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", "file://" + f.permissions_ca},
      {access + "governance", "file://" + f.governance},
      {access + "permissions", "file://" + f.permissions},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

std::string check_security_qos(const fdds::DomainParticipantQos& q, const SecuritySettings& sec,
                               const std::string& name) {
  if (!sec.enabled) return {};
  const auto& props = q.properties().properties();
  for (const auto& kv : security_properties(sec, name)) {
    const std::string& k = kv.first;
    const std::string& v = kv.second;
    const auto it = std::find_if(props.begin(), props.end(),
                                 [&k](const rtps::Property& p) { return p.name() == k; });
    if (it == props.end() || it->value() != v) {
      return "dds.security.enabled is true but the participant's property " + k + " is " +
             (it == props.end() ? std::string("missing") : "'" + it->value() + "'");
    }
  }
  return {};
}

std::string check_participant_qos(const fdds::DomainParticipantQos& q,
                                  const std::vector<std::string>& allowed) {
  const auto& t = q.transport();
  if (t.use_builtin_transports) {
    return "transport.use_builtin_transports is true: the builtin UDPv4 transport binds every "
           "interface and uses multicast; the project profile turns it off";
  }
  bool has_udp = false;
  for (const auto& d : t.user_transports) {
    if (dynamic_cast<const SharedMemTransportDescriptor*>(d.get()) != nullptr) continue;
    const auto* udp = dynamic_cast<const UDPv4TransportDescriptor*>(d.get());
    if (udp == nullptr) {
      return "transport.user_transports: a transport other than SHM and UDPv4 is present";
    }
    has_udp = true;
    if (udp->interfaceWhiteList.empty()) {
      return "UDPv4 transport: interfaceWhiteList is empty (that means every interface); "
             "it must list the allowed addresses";
    }
    for (const auto& a : udp->interfaceWhiteList) {
      if (!contains(allowed, a)) {
        return "UDPv4 transport: interfaceWhiteList entry '" + a + "' is not in the allowed list";
      }
    }
  }
  if (!has_udp) return "transport.user_transports: no UDPv4 transport (discovery needs it)";

  const auto& w = q.wire_protocol();
  const auto& b = w.builtin;
  if (!b.metatrafficMulticastLocatorList.empty()) {
    return "builtin.metatrafficMulticastLocatorList is not empty: multicast discovery refused";
  }
  if (!w.default_multicast_locator_list.empty()) {
    return "default_multicast_locator_list is not empty: multicast user traffic refused";
  }
  if (b.metatrafficUnicastLocatorList.empty()) {
    return "builtin.metatrafficUnicastLocatorList is empty: Fast DDS would add its default "
           "multicast discovery locator";
  }
  std::string e;
  if (!(e = check_locators(b.metatrafficUnicastLocatorList, "builtin.metatrafficUnicastLocatorList",
                           allowed))
           .empty()) {
    return e;
  }
  if (!(e = check_locators(w.default_unicast_locator_list, "default_unicast_locator_list", allowed))
           .empty()) {
    return e;
  }
  if (!(e = check_locators(b.initialPeersList, "builtin.initialPeersList", allowed)).empty()) {
    return e;
  }
  const auto proto = b.discovery_config.discoveryProtocol;
  if (proto == rtps::DiscoveryProtocol_t::SIMPLE && b.initialPeersList.empty()) {
    return "builtin.initialPeersList is empty with simple discovery: Fast DDS would add the "
           "default multicast initial peer (the RTPS well-known group)";
  }
  for (const auto& server : b.discovery_config.m_DiscoveryServers) {
    if (!server.metatrafficMulticastLocatorList.empty()) {
      return "discovery server with a multicast locator refused";
    }
    if (!(e = check_locators(server.metatrafficUnicastLocatorList, "discovery server locator",
                             allowed))
             .empty()) {
      return e;
    }
  }
  return {};
}

Result<fdds::DomainParticipant*> create_participant(const DdsSettings& s, const std::string& name,
                                                    fdds::DomainParticipantListener* listener) {
  if (const std::string e = s.validate(); !e.empty()) return Error{e};
  if (const std::string e = check_reliable_topics(s.reliable_topics); !e.empty()) return Error{e};
  if (const char* env = std::getenv("ROS_DISCOVERY_SERVER"); env != nullptr) {
    return Error{std::string("environment ROS_DISCOVERY_SERVER='") + env +
                 "' is set: it would turn participants into discovery clients behind the "
                 "project profile; unset it and configure dds.discovery_server instead"};
  }
  if (s.security.enabled) {
    // Before any entity: a bad keystore is a configuration error naming the file.
    const std::string id = security_identity(s.security, name);
    if (const std::string e = check_security_files(security_files(s.security, id), id);
        !e.empty()) {
      return Error{"dds.security: " + e};
    }
  }
  const fdds::DomainParticipantQos qos = build_participant_qos(s, name);
  if (const std::string e = check_participant_qos(qos, s.allowed_addresses); !e.empty()) {
    return Error{"participant '" + name + "': project profile refused (bug): " + e};
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Discovery callbacks reach the listener whatever the mask; no status callback goes to it.
  fdds::DomainParticipant* p =
      factory->create_participant(s.domain_id, qos, listener, fdds::StatusMask::none());
  if (p == nullptr) {
    return Error{"participant '" + name + "': Fast DDS could not create it on domain " +
                 std::to_string(s.domain_id) +
                 (s.security.enabled ? " (DDS Security refused the keystore " +
                                           s.security.keystore + ": see the Fast DDS log)"
                                     : std::string())};
  }
  // Check what the participant actually holds, not what we meant to give it...
  std::string e = check_participant_qos(p->get_qos(), s.allowed_addresses);
  if (e.empty()) e = check_security_qos(p->get_qos(), s.security, name);
  // ... and the UDP sockets it (and this process) actually bound.
  if (e.empty() && udp_sockets_of_this_process().ok()) e = check_udp_sockets(s.allowed_addresses);
  if (!e.empty()) {
    destroy_participant(p);
    return Error{"participant '" + name + "' refused: " + e};
  }
  return p;
}

void destroy_participant(fdds::DomainParticipant* p) {
  if (p == nullptr) return;
  p->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
}

Participant::Participant(const DdsSettings& s, std::string name, fdds::DomainParticipant* p)
    : settings_(s), name_(std::move(name)), participant_(p) {}

Result<std::unique_ptr<Participant>> Participant::create(
    const DdsSettings& s, const std::string& name, fdds::DomainParticipantListener* listener) {
  std::unique_ptr<DiscoveryWatch> own;
  if (listener == nullptr) {
    own = std::make_unique<DiscoveryWatch>();
    listener = own.get();
  }
  auto p = create_participant(s, name, listener);
  if (!p) return Error{p.error()};
  std::unique_ptr<Participant> out(new Participant(s, name, *p));
  out->watch_ = dynamic_cast<DiscoveryWatch*>(listener);
  out->own_watch_ = std::move(own);
  return out;
}

Participant::~Participant() { destroy_participant(participant_); }

Result<fdds::Topic*> Participant::topic(const TopicSpec& spec, const fdds::TypeSupport& type) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (type.get_type_name() != spec.type_name) {
    return Error{std::string("topic '") + spec.name + "' carries " + spec.type_name + ", not " +
                 type.get_type_name()};
  }
  auto it = topics_.find(spec.name);
  if (it != topics_.end()) return it->second;
  if (participant_->find_type(spec.type_name).empty()) {
    // The TypeObjects first: the EDP fills each endpoint's TypeInformation from them, and
    // a remote reader refuses a writer whose type hash differs (docs/security.md "Type
    // consistency").
    kite_msgs::register_type_objects();
    // The TypeObjects stay local (type_partition): sent in discovery, Fast DDS 2.9.1
    // crashes the remote participant (SIGSEGV in PDP::check_and_notify_type_discovery ->
    // TypeObjectFactory::build_dynamic_type, seen with the recorder's readers of types
    // with sequences, docs/security.md), and its own check refuses nothing we need.
    type->auto_fill_type_object(false);
    type->auto_fill_type_information(false);
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      return Error{std::string("could not register type ") + spec.type_name};
    }
  }
  if (publishers_.count(spec.type_name) == 0) {
    const std::string partition = type_partition(spec.type_name);
    if (partition.empty()) {
      return Error{std::string("type ") + spec.type_name +
                   " has no TypeObject (fastddsgen -typeobject)"};
    }
    fdds::PublisherQos pq = fdds::PUBLISHER_QOS_DEFAULT;
    pq.partition().push_back(partition.c_str());
    fdds::SubscriberQos sq = fdds::SUBSCRIBER_QOS_DEFAULT;
    sq.partition().push_back(partition.c_str());
    fdds::Publisher* pub = participant_->create_publisher(pq);
    fdds::Subscriber* sub = participant_->create_subscriber(sq);
    if (pub == nullptr || sub == nullptr) {
      return Error{std::string("could not create the publisher/subscriber of ") + spec.type_name +
                   " (partition " + partition + ")"};
    }
    publishers_.emplace(spec.type_name, pub);
    subscribers_.emplace(spec.type_name, sub);
  }
  fdds::Topic* t = participant_->create_topic(spec.name, spec.type_name, topic_qos(spec));
  if (t == nullptr) return Error{std::string("could not create topic '") + spec.name + "'"};
  topics_.emplace(spec.name, t);
  return t;
}

fdds::Publisher* Participant::publisher(const TopicSpec& spec) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = publishers_.find(spec.type_name);
  return it == publishers_.end() ? nullptr : it->second;
}

fdds::Subscriber* Participant::subscriber(const TopicSpec& spec) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = subscribers_.find(spec.type_name);
  return it == subscribers_.end() ? nullptr : it->second;
}

std::string type_partition(const char* type_name, bool register_kite_types) {
  if (register_kite_types) kite_msgs::register_type_objects();
  const eprosima::fastrtps::types::TypeIdentifier* id =
      eprosima::fastrtps::types::TypeObjectFactory::get_instance()->get_type_identifier(type_name,
                                                                                        true);
  if (id == nullptr || id->_d() != eprosima::fastrtps::types::EK_COMPLETE) return {};
  static const char kHex[] = "0123456789abcdef";
  std::string out = std::string(type_name) + "@";
  const eprosima::fastrtps::types::octet* hash = id->equivalence_hash();
  for (size_t i = 0; i < sizeof(eprosima::fastrtps::types::EquivalenceHash); ++i) {
    out += kHex[hash[i] >> 4];
    out += kHex[hash[i] & 15];
  }
  return out;
}

}  // namespace kite::dds
