#include "config/host_addresses.hpp"
#include "config/system_config.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace kite::config {
namespace {

const std::string kDefault = std::string(KITE_SOURCE_DIR) + "/config/default.yaml";

constexpr std::uint32_t ip(int a, int b, int c, int d) {
  return (static_cast<std::uint32_t>(a) << 24) | (static_cast<std::uint32_t>(b) << 16) |
         (static_cast<std::uint32_t>(c) << 8) | static_cast<std::uint32_t>(d);
}

// Host A of tests/multihost: lo and vethA 10.231.0.1/30.
const std::vector<InterfaceAddress> kHostA = {{ip(127, 0, 0, 1), ip(255, 0, 0, 0), "lo"},
                                              {ip(10, 231, 0, 1), ip(255, 255, 255, 252), "vethA"}};
// A fresh test namespace: loopback only.
const std::vector<InterfaceAddress> kLoopbackOnly = {{ip(127, 0, 0, 1), ip(255, 0, 0, 0), "lo"}};

std::vector<ConfigError> check(const std::vector<std::string>& addresses,
                               const std::vector<InterfaceAddress>& local) {
  ConfigReader r;
  EXPECT_TRUE(r.load_string(""));
  check_host_addresses(r, "dds.allowed_addresses", addresses, local);
  return r.errors();
}

TEST(HostAddresses, LoopbackAndLocalAddressesAreFine) {
  EXPECT_TRUE(check({"127.0.0.1"}, kLoopbackOnly).empty());
  EXPECT_TRUE(check({"127.0.0.2"}, kLoopbackOnly).empty());  // all of 127.0.0.0/8
  EXPECT_TRUE(check({"10.231.0.1"}, kHostA).empty());
}

TEST(HostAddresses, TheUnionWhitelistOfTheMultiHostMapIsFine) {
  // docs/deployment.md rule 1: every host lists 127.0.0.1 + every host's address; the other
  // host's address is on the veth's network.
  EXPECT_TRUE(check({"127.0.0.1", "10.231.0.1", "10.231.0.2"}, kHostA).empty());
}

TEST(HostAddresses, AnAddressOfNoAttachedNetworkIsRefused) {
  const auto e = check({"127.0.0.1", "8.8.8.8"}, kHostA);
  ASSERT_EQ(e.size(), 1u) << format_errors(e);
  EXPECT_EQ(e[0].key, "dds.allowed_addresses[1]");
  EXPECT_EQ(e[0].value, "8.8.8.8");
  EXPECT_NE(e[0].message.find("not an address of this host"), std::string::npos);
  EXPECT_NE(e[0].message.find("10.231.0.1/30 vethA"), std::string::npos) << e[0].message;
  // In a loopback-only namespace the other host's address is refused too.
  EXPECT_EQ(check({"127.0.0.1", "10.231.0.2"}, kLoopbackOnly).size(), 1u);
}

TEST(HostAddresses, AListWithNothingLocalIsRefused) {
  // 8.8.8.8 alone: the participant would bind nothing (the "runs deaf").
  const auto e = check({"8.8.8.8"}, kLoopbackOnly);
  ASSERT_EQ(e.size(), 2u) << format_errors(e);
  EXPECT_EQ(e[0].key, "dds.allowed_addresses[0]");
  EXPECT_EQ(e[1].key, "dds.allowed_addresses");
  EXPECT_NE(e[1].message.find("bind nothing"), std::string::npos);
  // Only the other host's address: attached, but nothing to bind here.
  const auto peer_only = check({"10.231.0.2"}, kHostA);
  ASSERT_EQ(peer_only.size(), 1u) << format_errors(peer_only);
  EXPECT_EQ(peer_only[0].key, "dds.allowed_addresses");
}

TEST(HostAddresses, LoadSystemConfigNamesTheKeyTheAddressAndTheFile) {
  const auto l =
      load_system_config(kDefault, {}, {"dds.allowed_addresses=[8.8.8.8]"}, kLoopbackOnly);
  ASSERT_EQ(l.errors.size(), 2u) << format_errors(l.errors);
  EXPECT_EQ(l.errors[0].to_string().rfind("dds.allowed_addresses[0] = 8.8.8.8: not an address", 0),
            0u)
      << l.errors[0].to_string();
  EXPECT_EQ(l.errors[0].source, "--set");
  // Without the host (a tool that only reads the files) the same list is well-formed.
  EXPECT_TRUE(load_system_config(kDefault, {}, {"dds.allowed_addresses=[8.8.8.8]"}).ok());
  // The default list holds in any namespace: loopback.
  EXPECT_TRUE(load_system_config(kDefault, {}, {}, kLoopbackOnly).ok());
}

TEST(HostAddresses, ThisNamespaceHasLoopback) {
  // getifaddrs works and, where lo is up (every test namespace), lists 127.0.0.1.
  const auto local = local_interface_addresses();
  bool lo = false;
  for (const auto& a : local) lo = lo || a.address == ip(127, 0, 0, 1);
  if (!lo) GTEST_SKIP() << "no 127.0.0.1 here (lo down?)";
  EXPECT_TRUE(check({"127.0.0.1"}, local).empty());
}

}  // namespace
}  // namespace kite::config
