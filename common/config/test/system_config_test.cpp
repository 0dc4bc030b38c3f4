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

TEST(SystemConfig, MissingFile) {
  const auto l = load_system_config("/nonexistent.yaml", {"mpc.horizon=3"});
  ASSERT_EQ(l.errors.size(), 1u);
  EXPECT_EQ(l.errors[0].key, "--config");
}

}  // namespace
}  // namespace kite::config
