// The wind envelope (issue 15, "Tests that must exist"): the whole cascade of kite-fly
// (tools/kite_fly/flight.hpp, the cores the services wrap) against the plant, in process.
//
// 1. Closed loop with gusts at 6, 12 and 20 m/s: config/scenarios/gusty.yaml as shipped (120 s,
//    line from 150 m with the winch, shear, 1-cos gusts, turbulence, noise) with only
//    sim.wind.speed_mps changed, seeds 1..3: not crashed, and the lowest true elevation above
//    the stated minimum of the ground protection (cascade.min_elevation_rad, read from the
//    loaded configuration) minus kMarginRad. The margin is what a gust may take from the
//    minimum before the protection has turned the kite (0.05 rad = 7.5 m at 150 m); the test
//    fails when the key does not exist (no ground protection) and when the kite comes lower.
// 2. Start-up with the initial guesses of K and t_d (cascade.initial) off by -50 % and +100 %,
//    each of the four combinations, gusty.yaml at its 10 m/s, 60 s: not crashed.
//
// bench/envelope/envelope.py flies the whole envelope (6-20 m/s x gusts x 100-300 m x 10 seeds).
#include "flight.hpp"

#include "config/system_config.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <tuple>
#include <vector>

namespace kite::fly {
namespace {

const std::string kDefault = std::string(KITE_SOURCE_DIR) + "/config/default.yaml";
const std::string kGusty = std::string(KITE_SOURCE_DIR) + "/config/scenarios/gusty.yaml";
constexpr const char* kMinElevationKey = "cascade.min_elevation_rad";
constexpr double kMarginRad = 0.05;  // [rad] below the stated minimum that a gust may take

struct Loaded {
  config::SystemConfig config;
  bool ok = false;
  std::string min_elevation;  // the value of kMinElevationKey, "" when the key does not exist
};

Loaded load(const std::vector<std::string>& overrides) {
  const auto l = config::load_system_config(kDefault, {kGusty}, overrides);
  Loaded out;
  out.ok = l.ok();
  EXPECT_TRUE(l.ok()) << config::format_errors(l.errors);
  out.config = l.config;
  for (const auto& v : l.values) {
    if (v.key == kMinElevationKey) out.min_elevation = v.value;
  }
  return out;
}

class GustyEnvelope : public ::testing::TestWithParam<std::tuple<double, int>> {};

TEST_P(GustyEnvelope, DoesNotCrashAndStaysAboveTheGroundProtectionMinimum) {
  const double wind = std::get<0>(GetParam());
  const int seed = std::get<1>(GetParam());
  const Loaded l =
      load({"sim.wind.speed_mps=" + std::to_string(wind), "sim.seed=" + std::to_string(seed)});
  ASSERT_TRUE(l.ok);
  Flight f;
  FlightOptions o;
  o.record = false;
  ASSERT_EQ(f.setup(l.config, o), "");
  f.run();
  const Summary& s = f.summary();
  EXPECT_FALSE(s.crashed) << "crashed at t = " << s.duration_s << " s, wind " << wind
                          << " m/s, seed " << seed;
  ASSERT_FALSE(l.min_elevation.empty())
      << kMinElevationKey << " is not a configuration key: no stated minimum elevation "
      << "(ground protection, issue 15 item 2); lowest elevation flown " << s.min_elevation_rad
      << " rad";
  const double min_elevation = std::strtod(l.min_elevation.c_str(), nullptr);
  EXPECT_GT(s.min_elevation_rad, min_elevation - kMarginRad)
      << "lowest elevation " << s.min_elevation_rad << " rad at t = " << s.min_elevation_t_s
      << " s, minimum " << min_elevation << " - margin " << kMarginRad;
}

INSTANTIATE_TEST_SUITE_P(WindsAndSeeds, GustyEnvelope,
                         ::testing::Combine(::testing::Values(6.0, 12.0, 20.0),
                                            ::testing::Values(1, 2, 3)));

class WrongInitialGuess : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(WrongInitialGuess, StartsWithoutCrashing) {
  const double k_factor = std::get<0>(GetParam());
  const double td_factor = std::get<1>(GetParam());
  const Loaded base = load({});
  ASSERT_TRUE(base.ok);
  const double k0 = base.config.cascade.initial.K * k_factor;
  const double td0 = base.config.cascade.initial.t_d * td_factor;
  const Loaded l = load(
      {"cascade.initial.K=" + std::to_string(k0), "cascade.initial.t_d=" + std::to_string(td0)});
  ASSERT_TRUE(l.ok);
  Flight f;
  FlightOptions o;
  o.duration_s = 60.0;
  o.record = false;
  ASSERT_EQ(f.setup(l.config, o), "") << "K0 " << k0 << ", t_d0 " << td0;
  f.run();
  const Summary& s = f.summary();
  EXPECT_FALSE(s.crashed) << "K0 " << k0 << ", t_d0 " << td0 << ": crashed at t = " << s.duration_s
                          << " s (first identification at " << s.first_identification_s << " s)";
  EXPECT_DOUBLE_EQ(s.duration_s, 60.0);
}

// -50 % and +100 % on K and on t_d, each combination.
INSTANTIATE_TEST_SUITE_P(MinusHalfAndDouble, WrongInitialGuess,
                         ::testing::Combine(::testing::Values(0.5, 2.0),
                                            ::testing::Values(0.5, 2.0)));

}  // namespace
}  // namespace kite::fly
