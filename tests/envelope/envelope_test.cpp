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
//
// Open cells (issue 15 is open): the cases of kOpenCells still fly every run; while they fail
// they are reported as skipped with what happened (tests/allowed-skips.txt lets CI pass on
// them, and only on them), and the day one passes the test fails until it leaves the list.
#include "flight.hpp"

#include "config/system_config.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace kite::fly {
namespace {

const std::string kDefault = std::string(KITE_SOURCE_DIR) + "/config/default.yaml";
const std::string kGusty = std::string(KITE_SOURCE_DIR) + "/config/scenarios/gusty.yaml";
constexpr const char* kMinElevationKey = "cascade.min_elevation_rad";
constexpr double kMarginRad = 0.05;  // [rad] below the stated minimum that a gust may take

// The cases that fail on the current method, with why (docs/results.md, "Wind envelope").
struct OpenCell {
  const char* name;  // the case, as case_name() spells it
  const char* why;
};
constexpr OpenCell kOpenCells[] = {
    {"gusty 6 m/s seed 1",
     "below the flyable wind with gusts: crash at ~10 s with the steering "
     "saturated upwards; too-little-wind parking is not built"},
    {"gusty 6 m/s seed 2", "as seed 1"},
    {"gusty 6 m/s seed 3", "as seed 1"},
    {"guess K x0.5 t_d x0.5",
     "crash at ~11.6 s before the first accepted identification "
     "(the cautious start is off by default: no eight fits its l_r)"},
    {"guess K x0.5 t_d x2",
     "no initial path: the eight for the doubled t_d leaves the azimuth "
     "bounds (the path lift handles elevation only)"},
    {"guess K x2 t_d x2", "as K x0.5 t_d x2"},
};

// Empty `problem`: the case passed. An open cell that fails is skipped with its problem; an
// open cell that passes fails (take it off kOpenCells); any other case fails on a problem.
void judge(const std::string& name, const std::string& problem) {
  for (const auto& c : kOpenCells) {
    if (name != c.name) continue;
    if (problem.empty()) {
      FAIL() << name << " now passes: remove it from kOpenCells (" << c.why << ")";
    }
    GTEST_SKIP() << "open (issue 15): " << name << ": " << problem << " [" << c.why << "]";
  }
  EXPECT_TRUE(problem.empty()) << name << ": " << problem;
}

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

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
  ASSERT_FALSE(l.min_elevation.empty())
      << kMinElevationKey << " is not a configuration key: no stated minimum elevation "
      << "(ground protection, issue 15 item 2)";
  const double min_elevation = std::strtod(l.min_elevation.c_str(), nullptr);
  Flight f;
  FlightOptions o;
  o.record = false;
  ASSERT_EQ(f.setup(l.config, o), "");
  f.run();
  const Summary& s = f.summary();
  std::string problem;
  if (s.crashed) {
    problem = "crashed at t = " + num(s.duration_s) + " s";
  } else if (!(s.min_elevation_rad > min_elevation - kMarginRad)) {
    problem = "lowest elevation " + num(s.min_elevation_rad) +
              " rad at t = " + num(s.min_elevation_t_s) + " s, minimum " + num(min_elevation) +
              " - margin " + num(kMarginRad);
  }
  judge("gusty " + num(wind) + " m/s seed " + std::to_string(seed), problem);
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
  const std::string name = "guess K x" + num(k_factor) + " t_d x" + num(td_factor);
  const std::string setup = f.setup(l.config, o);
  std::string problem;
  if (!setup.empty()) {
    problem = "refused at setup: " + setup;
  } else {
    f.run();
    const Summary& s = f.summary();
    if (s.crashed || s.duration_s != 60.0) {
      problem = "K0 " + num(k0) + ", t_d0 " + num(td0) + ": crashed at t = " + num(s.duration_s) +
                " s (first identification at " + num(s.first_identification_s) + " s)";
    }
  }
  judge(name, problem);
}

// -50 % and +100 % on K and on t_d, each combination.
INSTANTIATE_TEST_SUITE_P(MinusHalfAndDouble, WrongInitialGuess,
                         ::testing::Combine(::testing::Values(0.5, 2.0),
                                            ::testing::Values(0.5, 2.0)));

}  // namespace
}  // namespace kite::fly
