// The confinement check refuses each kind of bad profile and accepts ours.
#include "dds/participant.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv6TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <cstdlib>

namespace kite::dds {
namespace {

namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;

const std::vector<std::string> kLoopback{"127.0.0.1"};

rtps::Locator_t udp(const char* ip, uint32_t port) {
  rtps::Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  rtps::IPLocator::setIPv4(l, ip);
  l.port = port;
  return l;
}

// The UDPv4 transport of a profile (the project profile always has one).
UDPv4TransportDescriptor& udp_transport(const fdds::DomainParticipantQos& q) {
  for (const auto& t : q.transport().user_transports) {
    if (auto* u = dynamic_cast<UDPv4TransportDescriptor*>(t.get())) return *u;
  }
  std::abort();
}

TEST(QosCheck, AcceptsProjectProfile) {
  DdsSettings s;
  EXPECT_EQ(check_participant_qos(build_participant_qos(s, "t"), s.allowed_addresses), "");
}

TEST(QosCheck, AcceptsMultiAddressAndDiscoveryServerProfiles) {
  DdsSettings s;
  s.allowed_addresses = {"127.0.0.1", "10.200.0.1"};
  s.discovery_server.enabled = true;
  s.discovery_server.address = "10.200.0.1";
  ASSERT_EQ(s.validate(), "");
  const auto q = build_participant_qos(s, "t");
  EXPECT_EQ(check_participant_qos(q, s.allowed_addresses), "");
  // The same profile is refused on a host that only allows loopback.
  EXPECT_NE(check_participant_qos(q, kLoopback), "");
}

TEST(QosCheck, RefusesBuiltinTransports) {
  auto q = build_participant_qos(DdsSettings{}, "t");
  q.transport().use_builtin_transports = true;
  const std::string e = check_participant_qos(q, kLoopback);
  EXPECT_NE(e.find("use_builtin_transports"), std::string::npos) << e;
}

TEST(QosCheck, RefusesDefaultQos) {
  // What a participant created without the project profile gets.
  const std::string e = check_participant_qos(fdds::PARTICIPANT_QOS_DEFAULT, kLoopback);
  EXPECT_NE(e, "");
}

TEST(QosCheck, RefusesMulticastMetatrafficLocator) {
  auto q = build_participant_qos(DdsSettings{}, "t");
  q.wire_protocol().builtin.metatrafficMulticastLocatorList.push_back(udp("239.255.0.1", 7400));
  const std::string e = check_participant_qos(q, kLoopback);
  EXPECT_NE(e.find("multicast"), std::string::npos) << e;
}

TEST(QosCheck, RefusesMulticastDefaultLocator) {
  auto q = build_participant_qos(DdsSettings{}, "t");
  q.wire_protocol().default_multicast_locator_list.push_back(udp("239.255.0.2", 7401));
  const std::string e = check_participant_qos(q, kLoopback);
  EXPECT_NE(e.find("multicast"), std::string::npos) << e;
}

TEST(QosCheck, RefusesMulticastAddressInUnicastListAndPeers) {
  auto q = build_participant_qos(DdsSettings{}, "t");
  q.wire_protocol().builtin.initialPeersList.push_back(udp("239.255.0.1", 7400));
  std::string e = check_participant_qos(q, kLoopback);
  EXPECT_NE(e.find("multicast"), std::string::npos) << e;

  q = build_participant_qos(DdsSettings{}, "t");
  q.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(udp("239.255.0.1", 7400));
  e = check_participant_qos(q, kLoopback);
  EXPECT_NE(e.find("multicast"), std::string::npos) << e;
}

TEST(QosCheck, RefusesNonAllowedWhitelistAddress) {
  auto q = build_participant_qos(DdsSettings{}, "t");
  udp_transport(q).interfaceWhiteList.push_back("192.168.1.10");
  const std::string e = check_participant_qos(q, kLoopback);
  EXPECT_NE(e.find("192.168.1.10"), std::string::npos) << e;
}

TEST(QosCheck, RefusesEmptyWhitelist) {
  auto q = build_participant_qos(DdsSettings{}, "t");
  udp_transport(q).interfaceWhiteList.clear();
  const std::string e = check_participant_qos(q, kLoopback);
  EXPECT_NE(e.find("interfaceWhiteList is empty"), std::string::npos) << e;
}

TEST(QosCheck, RefusesNonAllowedLocatorsAndPeers) {
  auto q = build_participant_qos(DdsSettings{}, "t");
  q.wire_protocol().default_unicast_locator_list.push_back(udp("0.0.0.0", 7411));
  EXPECT_NE(check_participant_qos(q, kLoopback).find("0.0.0.0"), std::string::npos);

  q = build_participant_qos(DdsSettings{}, "t");
  q.wire_protocol().builtin.initialPeersList.push_back(udp("8.8.8.8", 7410));
  EXPECT_NE(check_participant_qos(q, kLoopback).find("8.8.8.8"), std::string::npos);
}

TEST(QosCheck, RefusesMissingUnicastMetatrafficAndPeers) {
  // Empty lists make Fast DDS fall back to its multicast defaults.
  auto q = build_participant_qos(DdsSettings{}, "t");
  q.wire_protocol().builtin.metatrafficUnicastLocatorList.clear();
  EXPECT_NE(check_participant_qos(q, kLoopback), "");
  q = build_participant_qos(DdsSettings{}, "t");
  q.wire_protocol().builtin.initialPeersList.clear();
  EXPECT_NE(check_participant_qos(q, kLoopback).find("initialPeersList"), std::string::npos);
}

TEST(QosCheck, RefusesOtherTransports) {
  auto q = build_participant_qos(DdsSettings{}, "t");
  q.transport().user_transports.push_back(
      std::make_shared<eprosima::fastdds::rtps::UDPv6TransportDescriptor>());
  EXPECT_NE(check_participant_qos(q, kLoopback).find("other than SHM and UDPv4"),
            std::string::npos);
}

TEST(QosCheck, ProfileIsLeanOnTimersAndPeers) {
  DdsSettings s;
  const auto q = build_participant_qos(s, "name");
  const auto& b = q.wire_protocol().builtin;
  EXPECT_EQ(b.discovery_config.leaseDuration.seconds, 3);
  EXPECT_EQ(b.discovery_config.leaseDuration_announcementperiod.seconds, 1);
  EXPECT_EQ(udp_transport(q).maxInitialPeersRange, 32u);
  EXPECT_FALSE(q.transport().use_builtin_transports);
  EXPECT_EQ(q.transport().user_transports.size(), 1u);  // UDPv4 only: no SHM by default
  s.shared_memory = true;
  EXPECT_EQ(build_participant_qos(s, "name").transport().user_transports.size(), 2u);
}

TEST(QosCheck, InitialPeersSubsetOfTheAllowedAddresses) {
  DdsSettings s;
  s.allowed_addresses = {"127.0.0.1", "10.231.0.1", "10.231.0.2"};
  s.initial_peers = {"10.231.0.2"};
  ASSERT_EQ(s.validate(), "");
  const auto q = build_participant_qos(s, "name");
  const auto& b = q.wire_protocol().builtin;
  EXPECT_EQ(b.metatrafficUnicastLocatorList.size(), 3u);  // bind every allowed local one
  ASSERT_EQ(b.initialPeersList.size(), 1u);               // announce to the listed peer only
  EXPECT_EQ(rtps::IPLocator::ip_to_string(*b.initialPeersList.begin()), "10.231.0.2");
  EXPECT_EQ(check_participant_qos(q, s.allowed_addresses), "");
  // Empty: all allowed addresses are peers.
  s.initial_peers.clear();
  EXPECT_EQ(build_participant_qos(s, "name").wire_protocol().builtin.initialPeersList.size(), 3u);
  // A peer outside the allowed list is refused by the settings...
  s.initial_peers = {"10.9.9.9"};
  EXPECT_NE(s.validate().find("dds.initial_peers"), std::string::npos);
}

TEST(TopicQos, DataSharingOffUnlessAskedFor) {
  DdsSettings s;  // default: off on every topic (a killed process must not stall its peers)
  EXPECT_EQ(writer_qos(kKiteState, s).data_sharing().kind(), fdds::OFF);
  EXPECT_EQ(reader_qos(kMeasurement, s).data_sharing().kind(), fdds::OFF);
  EXPECT_EQ(writer_qos(kReferencePath, s).data_sharing().kind(), fdds::OFF);
  s.data_sharing = true;
  EXPECT_EQ(writer_qos(kKiteState, s).data_sharing().kind(), fdds::AUTO);
  EXPECT_EQ(reader_qos(kKiteState, s).data_sharing().kind(), fdds::AUTO);
}

TEST(TopicQos, ReliableTopicsAreReliableAndOnlyPeriodicOnes) {
  DdsSettings s;  // default: every periodic topic best effort
  EXPECT_EQ(writer_qos(kKiteState, s).reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  s.reliable_topics = {"kite/state"};
  EXPECT_EQ(writer_qos(kKiteState, s).reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(reader_qos(kKiteState, s).reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(writer_qos(kKiteState, s).history().depth, 1);
  EXPECT_EQ(reader_qos(kMeasurement, s).reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(check_reliable_topics(s.reliable_topics), "");
  EXPECT_NE(check_reliable_topics({"model/parameters"}).find("model/parameters"),
            std::string::npos);
  EXPECT_NE(check_reliable_topics({"kite/bogus"}).find("kite/bogus"), std::string::npos);
  s.reliable_topics = {"kite/bogus"};
  auto p = create_participant(s, "t");  // refused before any entity exists
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().find("kite/bogus"), std::string::npos) << p.error();
}

TEST(TopicQos, ServiceOutputsAreExclusiveWithTheInstanceStrength) {
  DdsSettings s;
  s.ownership_strength = 17;
  for (const TopicSpec* t : {&kKiteState, &kModelParameters, &kReferencePath, &kTrackingLimits,
                             &kHeadingCommand, &kSteeringCommand, &kHoldPlan}) {
    EXPECT_TRUE(t->exclusive) << t->name;
    EXPECT_EQ(writer_qos(*t, s).ownership().kind, fdds::EXCLUSIVE_OWNERSHIP_QOS) << t->name;
    EXPECT_EQ(reader_qos(*t, s).ownership().kind, fdds::EXCLUSIVE_OWNERSHIP_QOS) << t->name;
    EXPECT_EQ(topic_qos(*t).ownership().kind, fdds::EXCLUSIVE_OWNERSHIP_QOS) << t->name;
    EXPECT_EQ(writer_qos(*t, s).ownership_strength().value, 17u) << t->name;
    // One more than keep-last 1 (topics.cpp: a standby's sample must not evict the owner's).
    EXPECT_EQ(reader_qos(*t, s).history().depth, 2) << t->name;
  }
  // The clock, the plant and the status topics stay shared.
  for (const TopicSpec* t : {&kMeasurement, &kSimTruth, &kHealth, &kOwnership}) {
    EXPECT_FALSE(t->exclusive) << t->name;
    EXPECT_EQ(reader_qos(*t, s).ownership().kind, fdds::SHARED_OWNERSHIP_QOS) << t->name;
  }
  // system/ownership: reliable, volatile, a short history (requests are rare).
  EXPECT_EQ(writer_qos(kOwnership, s).reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(writer_qos(kOwnership, s).durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_STREQ(kOwnership.writers, "kite_swap");
}

TEST(InstanceSettings, NameAndStrengthAreChecked) {
  InstanceSettings i;
  EXPECT_EQ(i.validate(), "");  // the sole instance, strength 0
  i.instance = "b-2_x";
  i.ownership_strength = InstanceSettings::kMaxOwnershipStrength;
  EXPECT_EQ(i.validate(), "");
  i.instance = "a b";
  EXPECT_NE(i.validate().find("service.instance"), std::string::npos);
  i.instance = std::string(33, 'a');
  EXPECT_NE(i.validate().find("32"), std::string::npos);
  i.instance = "a";
  i.ownership_strength = -1;
  EXPECT_NE(i.validate().find("service.ownership_strength"), std::string::npos);
}

// The shipped XML profile for external tools is the same profile: load it with the
// library (the 2.9.1 XSD is unreliable) and check the resulting QoS in code.
TEST(QosCheck, ShippedXmlProfilePassesTheCheck) {
  auto* f = fdds::DomainParticipantFactory::get_instance();
  const std::string path = std::string(KITE_SOURCE_DIR) + "/deploy/dds/kite_loopback.xml";
  ASSERT_EQ(f->load_XML_profiles_file(path), ReturnCode_t::RETCODE_OK) << path;
  fdds::DomainParticipantQos q;
  ASSERT_EQ(f->get_participant_qos_from_profile("kite_loopback", q), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(check_participant_qos(q, kLoopback), "");
  const auto& b = q.wire_protocol().builtin;
  EXPECT_EQ(b.discovery_config.leaseDuration.seconds, 3);
  EXPECT_EQ(udp_transport(q).maxInitialPeersRange, 32u);
  EXPECT_EQ(q.transport().user_transports.size(), 1u);  // as the code's default: no SHM
}

TEST(CreateParticipant, RefusesInvalidSettingsBeforeCreatingAnything) {
  DdsSettings s;
  s.allowed_addresses = {"0.0.0.0"};
  auto p = create_participant(s, "t");
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().find("0.0.0.0"), std::string::npos) << p.error();
}

TEST(CreateParticipant, RefusesRosDiscoveryServerEnvironment) {
  setenv("ROS_DISCOVERY_SERVER", "192.168.0.1:11811", 1);
  auto p = create_participant(DdsSettings{}, "t");
  unsetenv("ROS_DISCOVERY_SERVER");
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().find("ROS_DISCOVERY_SERVER"), std::string::npos) << p.error();
}

}  // namespace
}  // namespace kite::dds
