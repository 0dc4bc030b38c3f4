// Closed loop (issue 4): the cascade cores of common/cascade against the plant of common/sim,
// wired exactly as kite-fly wires them (tools/kite_fly/flight.hpp), 60 s at constant line
// length (config/scenarios/constant_line.yaml).
//
// Path-error bound 0.08 rad: the eight planned for this scenario is ~1.2 rad wide and ~0.42
// rad high; 0.08 rad RMS (12 m at 150 m) keeps the kite within a fifth of the eight's height of
// the reference, i.e. it flies the planned pattern and not another one. The measured value is
// 0.035 rad (docs/results.md); the bound leaves a factor ~2 for other seeds and tuning, and
// fails when the delay compensation or the adaptation break (the ablations reach 0.05-0.2).
#include "flight.hpp"
#include "output.hpp"

#include "config/system_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace kite::fly {
namespace {

const std::string kDefault = std::string(KITE_SOURCE_DIR) + "/config/default.yaml";
const std::string kConstant = std::string(KITE_SOURCE_DIR) + "/config/scenarios/constant_line.yaml";

config::SystemConfig load(const std::vector<std::string>& overrides = {}) {
  const auto l = config::load_system_config(kDefault, {kConstant}, overrides);
  EXPECT_TRUE(l.ok()) << config::format_errors(l.errors);
  return l.config;
}

TEST(ClosedLoop, SixtySecondsOfFigureEightsAtConstantLineLength) {
  const config::SystemConfig c = load();
  Flight f;
  FlightOptions o;
  o.duration_s = 60.0;
  ASSERT_EQ(f.setup(c, o), "");
  f.run();
  const Summary& s = f.summary();
  EXPECT_FALSE(s.crashed);
  EXPECT_DOUBLE_EQ(s.duration_s, 60.0);
  // Figure-eights: the azimuth crosses the centre several times in both directions.
  EXPECT_GE(s.azimuth_crossings_pos, 3);
  EXPECT_GE(s.azimuth_crossings_neg, 3);
  // Never near the ground.
  EXPECT_GT(s.min_elevation_rad, 0.1);
  EXPECT_LT(s.path_error_rms_rad, 0.08);
  EXPECT_EQ(s.fallback_cycles, 0);
  // Command bounds at every cycle in which the guidance commanded: |rate| <= l_r, |gamma| <= l_m.
  const double ts = c.timing.ts_s;
  const double l_m = c.mpc.l_m;
  int checked = 0;
  const auto& rec = f.records();
  ASSERT_EQ(rec.size(), 6000U);
  for (std::size_t k = 1; k < rec.size(); ++k) {
    if (rec[k].mode != cascade::kSteeringNormal) continue;
    EXPECT_LE(std::fabs(rec[k].gamma_cmd), l_m + 1e-9) << "t = " << rec[k].t;
    if (rec[k - 1].mode != cascade::kSteeringNormal) continue;
    const double rate = std::fabs(model::wrap_pi(rec[k].gamma_cmd - rec[k - 1].gamma_cmd)) / ts;
    EXPECT_LE(rate, rec[k].l_r * (1.0 + 1e-6)) << "t = " << rec[k].t;
    ++checked;
  }
  EXPECT_GT(checked, 5800);  // only the estimator's start-up (0.5 s) is not steered
  EXPECT_LE(s.max_cmd_rate_over_lr, 1.0 + 1e-6);
  EXPECT_LE(s.max_abs_gamma_cmd, l_m + 1e-9);
  // The identifier ran and the planner followed.
  EXPECT_GE(s.identifications_accepted + s.identifications_rejected, 4);
  EXPECT_GE(s.path_updates, 2);
}

nlohmann::json deterministic_part(const Summary& s) {
  nlohmann::json j = summary_json(s);
  for (const char* k : kWallClockKeys) j.erase(k);
  return j;
}

TEST(ClosedLoop, SameScenarioAndSeedGiveTheSameSummary) {
  FlightOptions o;
  o.duration_s = 25.0;
  o.record = false;
  nlohmann::json a, b, other;
  {
    Flight f;
    ASSERT_EQ(f.setup(load(), o), "");
    f.run();
    a = deterministic_part(f.summary());
  }
  {
    Flight f;
    ASSERT_EQ(f.setup(load(), o), "");
    f.run();
    b = deterministic_part(f.summary());
  }
  {
    Flight f;
    ASSERT_EQ(f.setup(load({"sim.seed=7"}), o), "");
    f.run();
    other = deterministic_part(f.summary());
  }
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_NE(a.dump(), other.dump());  // the seed matters (sensor noise)
}

// Ground protection (CascadeSettings::min_elevation_rad, docs/mpc.md) in the closed loop:
// the paper scenario at 20 m/s, where the MPC's heading commands (|gamma_cmd| = l_m at the
// bottom of the eight, after an identification that put |K| above the plant's) fly the kite
// into the ground after 12 s without the rule (issue 15). With it: not crashed, lowest
// elevation above the stated minimum minus 0.05 rad (measured 0.057 rad).
TEST(ClosedLoop, GroundProtectionKeepsTheKiteUpAtTwentyMetresPerSecond) {
  const std::string paper = std::string(KITE_SOURCE_DIR) + "/config/scenarios/paper_reelout.yaml";
  FlightOptions o;
  o.duration_s = 60.0;
  o.record = false;
  auto fly = [&](const std::string& min_el) {
    const auto l = config::load_system_config(
        kDefault, {paper}, {"sim.wind.speed_mps=20", "cascade.min_elevation_rad=" + min_el});
    EXPECT_TRUE(l.ok()) << config::format_errors(l.errors);
    Flight f;
    EXPECT_EQ(f.setup(l.config, o), "");
    f.run();
    return f.summary();
  };
  const Summary off = fly("0");
  EXPECT_TRUE(off.crashed);  // the case the rule is for
  EXPECT_EQ(off.ground_protect_cycles, 0);
  const Summary on = fly("0.1");
  EXPECT_FALSE(on.crashed);
  EXPECT_GT(on.ground_protect_cycles, 0);
  EXPECT_GT(on.min_elevation_rad, 0.1 - 0.05);
}

TEST(ClosedLoop, UnknownScenarioKeyIsRejectedWithItsName) {
  const auto l = config::load_system_config(kDefault, {kConstant}, {"cascade.c0_margn=0.5"});
  ASSERT_FALSE(l.ok());
  EXPECT_NE(config::format_errors(l.errors).find("cascade.c0_margn"), std::string::npos);
  const auto r = config::load_system_config(kDefault, {kConstant}, {"cascade.c0_margin=1.5"});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(config::format_errors(r.errors).find("cascade.c0_margin = 1.5"), std::string::npos);
}

}  // namespace
}  // namespace kite::fly
