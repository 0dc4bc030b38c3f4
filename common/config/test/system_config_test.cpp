#include "config/system_config.hpp"

#include <gtest/gtest.h>

#include <string>

namespace kite::config {
namespace {

const std::string kDefault = std::string(KITE_SOURCE_DIR) + "/config/default.yaml";

TEST(SystemConfig, DefaultYamlIsValidAndHoldsThePaperValues) {
  const auto l = load_system_config(kDefault, {});
  ASSERT_TRUE(l.ok()) << format_errors(l.errors);
  const SystemConfig& c = l.config;
  EXPECT_EQ(c.timing.ts_s, 0.01);
  EXPECT_EQ(c.mpc.horizon, 30);
  EXPECT_EQ(c.mpc.q_diag[0], 1.0);
  EXPECT_EQ(c.mpc.q_diag[1], 2.0);
  EXPECT_EQ(c.mpc.qh_diag()[1], 10.0);  // Q_H = 5 Q
  EXPECT_EQ(c.mpc.r, 5.0e-3);
  EXPECT_EQ(c.mpc.s_diag()[1], 2.0e5);   // S = 1e5 Q
  EXPECT_EQ(c.mpc.sh_diag()[0], 5.0e5);  // S_H = 1e5 Q_H
  EXPECT_EQ(c.mpc.lm_rad, 2.5);
  EXPECT_EQ(c.robust.dk_rel, 0.2);
  EXPECT_EQ(c.robust.dtd_rel, 0.2);
  EXPECT_EQ(c.robust.be_rad, 0.8);
}

TEST(SystemConfig, YamlAndStructDefaultsAgree) {
  // The file must not silently differ from the struct defaults: every bound key is in it.
  const auto l = load_system_config(kDefault, {});
  ASSERT_TRUE(l.ok());
  for (const auto& v : l.values) EXPECT_EQ(v.source, "file") << v.key << " missing in default.yaml";
  const SystemConfig d;
  EXPECT_EQ(l.config.timing.ts_s, d.timing.ts_s);
  EXPECT_EQ(l.config.mpc.theta_max_rad, d.mpc.theta_max_rad);
  EXPECT_EQ(l.config.robust.be_rad, d.robust.be_rad);
}

TEST(SystemConfig, OverridesApply) {
  const auto l = load_system_config(kDefault, {"mpc.horizon=40", "robust.be_rad=0.5"});
  ASSERT_TRUE(l.ok()) << format_errors(l.errors);
  EXPECT_EQ(l.config.mpc.horizon, 40);
  EXPECT_EQ(l.config.robust.be_rad, 0.5);
}

TEST(SystemConfig, ServiceInstanceKeys) {
  const auto d = load_system_config(kDefault, {});
  ASSERT_TRUE(d.ok()) << format_errors(d.errors);
  EXPECT_EQ(d.config.service.instance, "");
  EXPECT_EQ(d.config.service.ownership_strength, 0);
  const auto l =
      load_system_config(kDefault, {"service.instance=b", "service.ownership_strength=10"});
  ASSERT_TRUE(l.ok()) << format_errors(l.errors);
  EXPECT_EQ(l.config.service.instance, "b");
  EXPECT_EQ(l.config.dds_settings().ownership_strength, 10u);
  const auto bad =
      load_system_config(kDefault, {"service.instance=a/b", "service.ownership_strength=-3"});
  ASSERT_EQ(bad.errors.size(), 2u) << format_errors(bad.errors);
  const std::string text = format_errors(bad.errors);
  EXPECT_NE(text.find("service.instance"), std::string::npos) << text;
  EXPECT_NE(text.find("service.ownership_strength"), std::string::npos) << text;
}

TEST(SystemConfig, AllErrorsReportedAtOnce) {
  const auto l = load_system_config(
      kDefault, {"mpc.horizon=0", "mpc.q_diag=[1]", "timing.ts_s=abc", "robust.nope=1"});
  ASSERT_EQ(l.errors.size(), 4u) << format_errors(l.errors);
  const std::string text = format_errors(l.errors);
  EXPECT_NE(text.find("mpc.horizon = 0: out of range, allowed [1, 128] steps"), std::string::npos);
  EXPECT_NE(text.find("mpc.q_diag = [1]"), std::string::npos);
  EXPECT_NE(text.find("timing.ts_s = abc"), std::string::npos);
  EXPECT_NE(text.find("robust.nope"), std::string::npos);
}

TEST(SystemConfig, CrossFieldChecks) {
  const auto b = load_system_config(kDefault, {"mpc.theta_min_rad=1.5"});
  ASSERT_EQ(b.errors.size(), 1u);
  EXPECT_EQ(b.errors[0].key, "mpc.theta_max_rad");
  const auto c = load_system_config(kDefault, {"mpc.phi_min_rad=1.4"});
  ASSERT_EQ(c.errors.size(), 1u);
}

TEST(SystemConfig, DdsSectionDefaultsAreTheLoopbackProfile) {
  const auto l = load_system_config(kDefault, {});
  ASSERT_TRUE(l.ok()) << format_errors(l.errors);
  const dds::DdsSettings s = l.config.dds_settings();
  const dds::DdsSettings d;
  EXPECT_EQ(s.allowed_addresses, d.allowed_addresses);
  EXPECT_TRUE(s.initial_peers.empty());
  EXPECT_EQ(s.domain_id, d.domain_id);
  EXPECT_EQ(s.deadline_ms(), 16u);
  EXPECT_EQ(s.period_s, l.config.timing.ts_s);  // one key for the period
  EXPECT_FALSE(s.discovery_server.enabled);
  EXPECT_EQ(s.validate(), "");
}

TEST(SystemConfig, DdsSectionMultiHost) {
  const auto l = load_system_config(
      kDefault,
      {"dds.allowed_addresses=[127.0.0.1, 10.231.0.1, 10.231.0.2]",
       "dds.initial_peers=[10.231.0.2]", "dds.domain_id=17", "dds.discovery_server.enabled=true",
       "dds.discovery_server.address=10.231.0.1", "dds.discovery_server.super_client=true"});
  ASSERT_TRUE(l.ok()) << format_errors(l.errors);
  const auto& s = l.config.dds;
  ASSERT_EQ(s.allowed_addresses.size(), 3u);
  EXPECT_EQ(s.allowed_addresses[2], "10.231.0.2");
  EXPECT_EQ(s.peers(), std::vector<std::string>{"10.231.0.2"});
  EXPECT_EQ(s.domain_id, 17u);
  EXPECT_TRUE(s.discovery_server.enabled);
  EXPECT_TRUE(s.discovery_server.super_client);
}

TEST(SystemConfig, ViewerSection) {
  const auto l = load_system_config(kDefault, {});
  ASSERT_TRUE(l.ok()) << format_errors(l.errors);
  const kite::viewer::ViewerSettings d;  // struct defaults == default.yaml
  EXPECT_EQ(l.config.viewer.address, d.address);
  EXPECT_EQ(l.config.viewer.port, d.port);
  EXPECT_EQ(l.config.viewer.queue_messages, d.queue_messages);
  EXPECT_EQ(l.config.viewer.queue_bytes, d.queue_bytes);
  EXPECT_EQ(l.config.viewer.json_rate_hz, d.json_rate_hz);
  EXPECT_EQ(l.config.viewer.validate(), "");
  struct Case {
    const char* set;
    const char* key;
    const char* text;
  };
  const Case cases[] = {
      {"viewer.address=0.0.0.0", "viewer.address", "not a unicast IPv4"},
      {"viewer.address=localhost", "viewer.address", "host names"},
      {"viewer.port=80", "viewer.port", "[1024, 65535]"},
      {"viewer.max_clients=0", "viewer.max_clients", "[1, 64] clients"},
      {"viewer.queue_messages=2", "viewer.queue_messages", "messages"},
      {"viewer.stall_timeout_s=0", "viewer.stall_timeout_s", "[0.5, 600] s"},
      {"viewer.json_rate_hz=5000", "viewer.json_rate_hz", "Hz"},
      {"viewer.adress=127.0.0.1", "viewer.adress", "did you mean 'viewer.address'"},
  };
  for (const Case& c : cases) {
    const auto e = load_system_config(kDefault, {c.set});
    ASSERT_EQ(e.errors.size(), 1u) << c.set << ": " << format_errors(e.errors);
    EXPECT_EQ(e.errors[0].key, c.key) << c.set;
    EXPECT_NE(e.errors[0].to_string().find(c.text), std::string::npos)
        << c.set << ": " << e.errors[0].to_string();
  }
}

TEST(SystemConfig, DdsSectionRejectsWhatWouldLeaveTheAllowedNetwork) {
  struct Case {
    const char* set;
    const char* key;
    const char* text;
  };
  const Case cases[] = {
      {"dds.allowed_addresses=[0.0.0.0]", "dds.allowed_addresses[0]", "not a unicast IPv4"},
      {"dds.allowed_addresses=[127.0.0.1, 239.255.0.1]", "dds.allowed_addresses[1]",
       "not a unicast IPv4"},
      {"dds.allowed_addresses=[localhost]", "dds.allowed_addresses[0]", "host names"},
      {"dds.allowed_addresses=[127.0.0.1, 127.0.0.1]", "dds.allowed_addresses[1]", "twice"},
      {"dds.allowed_addresses=[]", "dds.allowed_addresses", "list of 1 to 64"},
      {"dds.initial_peers=[10.0.0.9]", "", "dds.initial_peers: '10.0.0.9' is not one of"},
      {"dds.discovery_server.address=10.0.0.9", "", ""},  // fine while disabled
      {"dds.domain_id=233", "dds.domain_id", "[0, 232]"},
      {"dds.discovery_server.port=80", "dds.discovery_server.port", "[1024, 65535]"},
      {"dds.max_initial_peers_range=0", "dds.max_initial_peers_range", "[1, 120]"},
      {"dds.lease_duration_s=0.1", "dds.lease_duration_s", "[0.5, 60] s"},
      {"dds.announcement_period_s=5", "", "dds.announcement_period_s = 5"},
      {"dds.deadline_s=0.020", "", "dds.deadline_s = 0.02"},   // two periods: a gap unseen
      {"dds.deadline_s=0.011", "", "dds.deadline_s = 0.011"},  // jitter would fire
      {"dds.shared_memroy=false", "dds.shared_memroy", "did you mean 'dds.shared_memory'"},
  };
  for (const Case& c : cases) {
    const auto l = load_system_config(kDefault, {c.set});
    if (std::string(c.text).empty()) {
      EXPECT_TRUE(l.ok()) << c.set << ": " << format_errors(l.errors);
      continue;
    }
    ASSERT_EQ(l.errors.size(), 1u) << c.set << ": " << format_errors(l.errors);
    EXPECT_EQ(l.errors[0].key, c.key) << c.set;
    EXPECT_NE(l.errors[0].to_string().find(c.text), std::string::npos)
        << c.set << ": " << l.errors[0].to_string();
  }
  // The discovery server must be reachable on an allowed address once enabled.
  const auto ds = load_system_config(
      kDefault, {"dds.discovery_server.enabled=true", "dds.discovery_server.address=10.0.0.9"});
  ASSERT_EQ(ds.errors.size(), 1u) << format_errors(ds.errors);
  EXPECT_NE(ds.errors[0].message.find("dds.discovery_server.address"), std::string::npos);
  // The deadline follows the control period: 25 ms is fine for ts_s = 0.02 only.
  EXPECT_FALSE(load_system_config(kDefault, {"dds.deadline_s=0.025"}).ok());
  EXPECT_TRUE(load_system_config(kDefault, {"dds.deadline_s=0.025", "timing.ts_s=0.02"}).ok());
}

TEST(SystemConfig, AcquisitionSectionFromTheLinkDeclaration) {
  const auto l = load_system_config(kDefault, {});
  ASSERT_TRUE(l.ok()) << format_errors(l.errors);
  const hwlink::LinkSettings s = l.config.link_settings();
  EXPECT_EQ(s.frame_period_s, l.config.timing.ts_s);  // one key for the period
  EXPECT_EQ(s.max_gap_s, hwlink::LinkSettings{}.max_gap_s);
  EXPECT_EQ(s.resync_frames, hwlink::LinkSettings{}.resync_frames);
  // Ranges from hwlink::for_each_setting, cross rules from LinkSettings::validate().
  const auto a = load_system_config(kDefault, {"acquisition.resync_frames=1"});
  EXPECT_NE(format_errors(a.errors).find("acquisition.resync_frames = 1: out of range"),
            std::string::npos)
      << format_errors(a.errors);
  const auto b = load_system_config(kDefault, {"acquisition.clock_tolerance_s=4"});
  EXPECT_NE(format_errors(b.errors).find("clock_tolerance_s = 4: must be < max_gap_s = 3"),
            std::string::npos)
      << format_errors(b.errors);
  const auto c = load_system_config(kDefault, {"acquisition.max_gap_s=0.1", "timing.ts_s=0.1"});
  EXPECT_NE(format_errors(c.errors).find("must be >= 2 frame periods"), std::string::npos)
      << format_errors(c.errors);
  EXPECT_TRUE(load_system_config(kDefault, {"acquisition.resync_frames=10"}).ok());
}

TEST(SystemConfig, MissingFile) {
  const auto l = load_system_config("/nonexistent.yaml", {"mpc.horizon=3"});
  ASSERT_EQ(l.errors.size(), 1u);
  EXPECT_EQ(l.errors[0].key, "--config");
}

}  // namespace
}  // namespace kite::config
