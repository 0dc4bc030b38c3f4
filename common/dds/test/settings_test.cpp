#include "dds/settings.hpp"

#include <gtest/gtest.h>

namespace kite::dds {
namespace {

TEST(DdsSettings, DefaultsAreValid) {
  DdsSettings s;
  EXPECT_EQ(s.validate(), "");
  EXPECT_EQ(s.deadline_ms(), 16u);
}

TEST(DdsSettings, DeadlineMustDetectOneMissingSample) {
  DdsSettings s;
  s.deadline_s = 0.020;  // == 2 periods: one missing sample would go unnoticed
  EXPECT_NE(s.validate().find("dds.deadline_s"), std::string::npos);
  s.deadline_s = 0.011;  // effective 10..11 ms: normal jitter would fire
  EXPECT_NE(s.validate().find("dds.deadline_s"), std::string::npos);
  s.deadline_s = 0.0194;  // rounds to 19 ms: fine
  EXPECT_EQ(s.validate(), "") << s.validate();
  s.deadline_s = 0.0196;  // rounds to 20 ms
  EXPECT_NE(s.validate().find("20 ms"), std::string::npos) << s.validate();
  s.deadline_s = 0.012;
  EXPECT_EQ(s.validate(), "");
}

TEST(DdsSettings, SocketReceiveBufferRange) {
  DdsSettings s;
  for (uint32_t ok : {0u, 65536u, 4194304u, 67108864u}) {
    s.socket_receive_buffer_bytes = ok;
    EXPECT_EQ(s.validate(), "") << ok;
  }
  for (uint32_t bad : {1u, 65535u, 67108865u}) {
    s.socket_receive_buffer_bytes = bad;
    EXPECT_NE(s.validate().find("dds.socket_receive_buffer_bytes"), std::string::npos) << bad;
  }
}

TEST(DdsSettings, AddressesAreUnicastIpv4) {
  DdsSettings s;
  for (const char* bad : {"0.0.0.0", "239.255.0.1", "255.255.255.255", "localhost", "::1", ""}) {
    s.allowed_addresses = {bad};
    EXPECT_NE(s.validate().find("dds.allowed_addresses"), std::string::npos) << bad;
  }
  s.allowed_addresses = {};
  EXPECT_NE(s.validate(), "");
  s.allowed_addresses = {"127.0.0.1", "10.0.0.2"};
  EXPECT_EQ(s.validate(), "");
}

TEST(DdsSettings, DiscoveryServerMustBeAllowed) {
  DdsSettings s;
  s.discovery_server.enabled = true;
  s.discovery_server.address = "10.0.0.2";
  EXPECT_NE(s.validate().find("dds.discovery_server.address"), std::string::npos);
  s.allowed_addresses.push_back("10.0.0.2");
  EXPECT_EQ(s.validate(), "");
}

TEST(DdsSettings, RangesNameTheField) {
  DdsSettings s;
  s.domain_id = 233;
  EXPECT_NE(s.validate().find("dds.domain_id"), std::string::npos);
  s = DdsSettings{};
  s.max_initial_peers_range = 0;
  EXPECT_NE(s.validate().find("dds.max_initial_peers_range"), std::string::npos);
  s = DdsSettings{};
  s.announcement_period_s = 3.0;
  EXPECT_NE(s.validate().find("dds.announcement_period_s"), std::string::npos);
  s = DdsSettings{};
  s.lease_duration_s = 0.1;
  EXPECT_NE(s.validate().find("dds.lease_duration_s"), std::string::npos);
}

}  // namespace
}  // namespace kite::dds
