// Online identifier of eq. (3a) on synthetic figure-of-eight flights with known K and t_d,
// through the state estimator (noisy 0.1 deg encoders), as it runs in the estimator service.
#include "estimation/identifier.hpp"

#include <gtest/gtest.h>

#include <time.h>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "estimation/state_estimator.hpp"
#include "synthetic_flight.hpp"

namespace kite::estimation {
namespace {

using test::FlightConfig;
using test::FlightSample;
using test::generate_flight;

IdentifierSample to_sample(const KiteStateEstimate& e, double delta) {
  return make_identifier_sample(e, delta);
}

struct RunResult {
  std::vector<ModelParameterEstimate> updates;  // accepted
  std::vector<IdentificationStats> rejected;
  std::uint32_t crossings = 0, attempts = 0;
};

RunResult fly(const std::vector<FlightSample>& f, const IdentifierSettings& is = {},
              double drop_fraction = 0.0) {
  StateEstimator est;
  OnlineIdentifier id(is);
  RunResult out;
  std::mt19937_64 rng(11);
  std::bernoulli_distribution drop(drop_fraction);
  for (const auto& fs : f) {
    if (drop_fraction > 0.0 && drop(rng)) continue;
    const auto& e = est.update(fs.m);
    const auto ev = id.update(to_sample(e, fs.delta));
    if (ev == IdentifierEvent::kUpdated) out.updates.push_back(id.parameters());
    if (ev == IdentifierEvent::kRejected) out.rejected.push_back(id.parameters().last);
  }
  out.crossings = id.crossings();
  out.attempts = id.parameters().attempt_count;
  return out;
}

TEST(Identifier, SettingsValidateNamesTheField) {
  EXPECT_EQ(IdentifierSettings{}.validate(), "");
  IdentifierSettings s;
  s.delay_max = 0.05;
  EXPECT_NE(s.validate().find("delay_max"), std::string::npos);
  s = {};
  s.min_r2 = 1.5;
  EXPECT_NE(s.validate().find("min_r2"), std::string::npos);
}

struct Case {
  double K, t_d;
};

class IdentifierRecovers : public ::testing::TestWithParam<Case> {};

TEST_P(IdentifierRecovers, KAndDelayWithinTenPercent) {
  FlightConfig c;
  c.K = GetParam().K;
  c.t_d = GetParam().t_d;
  c.duration = 60.0;
  c.seed = static_cast<std::uint64_t>(1000.0 * c.t_d + 10.0 * std::abs(c.K) + (c.K > 0 ? 7 : 0));
  const auto f = generate_flight(c);
  const RunResult r = fly(f);
  // 60 s of 8 s cycles: ~15 crossings; the first two only see part of a cycle.
  EXPECT_GE(r.updates.size(), 10U);
  double worst_k = 0, worst_td = 0;
  for (const auto& u : r.updates) {
    worst_k = std::max(worst_k, std::abs(u.p.K - c.K) / std::abs(c.K));
    worst_td = std::max(worst_td, std::abs(u.p.t_d - c.t_d) / c.t_d);
    EXPECT_NEAR(u.p.v, c.v0, 0.1 * c.v0);
    EXPECT_NEAR(u.p.r, c.r0, 0.5);
    EXPECT_GT(u.quality, 0.5);
  }
  const auto& l = r.updates.back();
  std::printf(
      "  K=%+.2f t_d=%.2f: %zu updates, %zu rejected; worst |dK|/K %.3f |dt_d|/t_d %.3f;"
      " last K %.3f t_d %.3f v %.2f r %.2f R2 %.4f sharp %.3f q %.3f\n",
      c.K, c.t_d, r.updates.size(), r.rejected.size(), worst_k, worst_td, l.p.K, l.p.t_d, l.p.v,
      l.p.r, l.last.r2, l.last.sharpness, l.quality);
  EXPECT_LT(worst_k, 0.10);
  EXPECT_LT(worst_td, 0.10);
}

INSTANTIATE_TEST_SUITE_P(SeveralPlants, IdentifierRecovers,
                         ::testing::Values(Case{-2.0, 0.3}, Case{-2.0, 0.7}, Case{1.5, 0.3},
                                           Case{1.5, 0.7}, Case{-0.8, 0.5}, Case{-4.0, 0.5}));

TEST(Identifier, TwoAttemptsPerCycle) {
  FlightConfig c;
  c.duration = 80.0;  // 10 cycles
  IdentifierSettings is;
  is.fallback_period_s = 0.0;
  const RunResult r = fly(generate_flight(c), is);
  EXPECT_GE(r.crossings, 19U);
  EXPECT_LE(r.crossings, 20U);
  EXPECT_EQ(r.attempts, r.crossings);
  // All but the first (partial cycle) are accepted.
  EXPECT_GE(r.updates.size(), r.crossings - 2U);
  for (std::size_t i = 1; i < r.updates.size(); ++i) {
    EXPECT_EQ(r.updates[i].update_count, r.updates[i - 1].update_count + 1);
  }
}

TEST(Identifier, StraightFlightGivesNoUpdate) {
  FlightConfig c;
  c.duration = 60.0;
  c.straight_until = 1e9;  // delta = 0 throughout
  const RunResult r = fly(generate_flight(c));
  EXPECT_TRUE(r.updates.empty());
  EXPECT_GE(r.attempts, 2U);  // the fallback period still tries, and rejects
  // The straight flight leaves the elevation range: its samples are rejected and give no
  // rows (the filter's time line stays at the last accepted one).
  for (const auto& s : r.rejected) {
    EXPECT_TRUE(s.reason == RejectReason::kLowExcitation ||
                s.reason == RejectReason::kTooFewSamples)
        << to_string(s.reason);
  }
}

TEST(Identifier, LittleSteeringGivesNoUpdate) {
  FlightConfig c;
  c.duration = 60.0;
  c.straight_until = 1e9;
  const auto base = generate_flight(c);
  // A small steering dither (3 mm) that the heading does not show above the noise.
  auto f = base;
  for (std::size_t k = 0; k < f.size(); ++k) f[k].delta = 0.003 * std::sin(0.7 * k * 0.01);
  const RunResult r = fly(f);
  EXPECT_TRUE(r.updates.empty());
  EXPECT_GE(r.attempts, 2U);
}

TEST(Identifier, SteeringWithoutResponseIsRejected) {
  // The steering moves but the heading does not follow it: no model, no update.
  FlightConfig c;
  c.duration = 60.0;
  c.straight_until = 1e9;
  auto f = generate_flight(c);
  for (std::size_t k = 0; k < f.size(); ++k) f[k].delta = 0.5 * std::sin(0.8 * k * 0.01);
  const RunResult r = fly(f);
  EXPECT_TRUE(r.updates.empty());
  EXPECT_GE(r.attempts, 2U);
}

TEST(Identifier, MissingSamples) {
  FlightConfig c;
  c.K = -2.0;
  c.t_d = 0.5;
  const RunResult r = fly(generate_flight(c), {}, 0.1);
  ASSERT_GE(r.updates.size(), 10U);
  for (const auto& u : r.updates) {
    EXPECT_NEAR(u.p.K, c.K, 0.1 * std::abs(c.K));
    EXPECT_NEAR(u.p.t_d, c.t_d, 0.1 * c.t_d);
  }
}

TEST(Identifier, LowSpeedSegmentNeverGivesNaN) {
  FlightConfig c;
  c.slow_from = 20.0;
  c.slow_to = 26.0;
  const RunResult r = fly(generate_flight(c));
  for (const auto& x : r.rejected) {
    std::printf("  rejected: %s window %.1f s rows %d R2 %.3f sharp %.3f K %.3f t_d %.3f\n",
                to_string(x.reason), x.window_s, x.rows, x.r2, x.sharpness, x.K, x.t_d);
  }
  for (const auto& u : r.updates) {
    EXPECT_TRUE(std::isfinite(u.p.K) && std::isfinite(u.p.t_d) && std::isfinite(u.quality));
    EXPECT_NEAR(u.p.K, c.K, 0.15 * std::abs(c.K));
  }
  // The open-loop figure-of-eight is displaced in azimuth by the stop (it keeps turning on the
  // spot), so after it the centre crossings come only from the fallback period.
  EXPECT_GE(r.updates.size(), 4U);
}

TEST(Identifier, CentreFollowsADisplacedPattern) {
  // After the stop the open-loop pattern is displaced in azimuth: a fixed phi_c sees no more
  // crossings, a tracked one (mean azimuth over ~2 cycles) keeps two attempts per cycle.
  FlightConfig c;
  c.slow_from = 20.0;
  c.slow_to = 26.0;
  c.duration = 80.0;
  const auto f = generate_flight(c);
  IdentifierSettings fixed, tracked;
  fixed.fallback_period_s = tracked.fallback_period_s = 0.0;
  tracked.center_time_constant_s = 16.0;
  const RunResult a = fly(f, fixed), b = fly(f, tracked);
  std::printf("  crossings in 80 s: fixed centre %u, tracked centre %u\n", a.crossings,
              b.crossings);
  EXPECT_GE(b.crossings, 16U);
  EXPECT_GT(b.crossings, a.crossings + 4U);
  EXPECT_GE(b.updates.size(), 10U);
  for (const auto& u : b.updates) {
    EXPECT_NEAR(u.p.K, c.K, 0.1 * std::abs(c.K));
    EXPECT_NEAR(u.p.t_d, c.t_d, 0.1 * c.t_d);
  }
}

TEST(Identifier, EstimatedHeadingSourceIncludesFilterPhase) {
  FlightConfig c;
  c.t_d = 0.5;
  IdentifierSettings is;
  is.heading_source = HeadingSource::kEstimate;
  const RunResult r = fly(generate_flight(c), is);
  ASSERT_FALSE(r.updates.empty());
  const auto& l = r.updates.back();
  std::printf("  estimate heading: K %.3f t_d %.3f (true %.2f, %.2f)\n", l.p.K, l.p.t_d, c.K,
              c.t_d);
  EXPECT_NEAR(l.p.K, c.K, 0.2 * std::abs(c.K));
  // The causal filter's phase error ends up in t_d (a few samples either way); the chord
  // heading (default) has none.
  EXPECT_NEAR(l.p.t_d, c.t_d, 0.1);
}

TEST(Identifier, DeterministicBitForBit) {
  FlightConfig c;
  c.duration = 40.0;
  const auto f = generate_flight(c);
  const RunResult a = fly(f), b = fly(f);
  ASSERT_EQ(a.updates.size(), b.updates.size());
  auto bits = [](const ModelParameterEstimate& u) {
    const double v[] = {u.p.K, u.p.t_d, u.p.v, u.p.r, u.quality, u.last.r2, u.last.sharpness};
    std::vector<std::uint64_t> out;
    for (double x : v) {
      std::uint64_t w;
      std::memcpy(&w, &x, sizeof w);
      out.push_back(w);
    }
    out.push_back(u.stamp_ns);
    return out;
  };
  for (std::size_t i = 0; i < a.updates.size(); ++i) {
    EXPECT_EQ(bits(a.updates[i]), bits(b.updates[i]));
  }
}

TEST(Identifier, RejectsBadSamplesWithoutNaN) {
  FlightConfig c;
  c.duration = 40.0;
  const auto f = generate_flight(c);
  StateEstimator est;
  OnlineIdentifier id;
  std::uint64_t bad = 0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    IdentifierSample s = to_sample(est.update(f[k].m), f[k].delta);
    if (k % 101 == 0 && k > 0) {
      s.gamma = std::nan("");
      ++bad;
    }
    if (k == 2000) {
      s.stamp_ns -= 20'000'000;  // back in time
      ++bad;
    }
    id.update(s);
  }
  EXPECT_EQ(id.rejected_samples(), bad);
  EXPECT_TRUE(id.parameters().valid);
  EXPECT_TRUE(std::isfinite(id.parameters().p.K));
  EXPECT_NEAR(id.parameters().p.K, c.K, 0.1 * std::abs(c.K));
}

TEST(Identifier, TurnRateBiasIsAbsorbed) {
  // A constant turn rate not caused by delta (steering trim, gravity) must not bias K or t_d.
  FlightConfig c;
  c.turn_bias = 0.15;  // [rad/s]
  const RunResult r = fly(generate_flight(c));
  ASSERT_GE(r.updates.size(), 10U);
  for (const auto& u : r.updates) {
    EXPECT_NEAR(u.p.K, c.K, 0.1 * std::abs(c.K));
    EXPECT_NEAR(u.p.t_d, c.t_d, 0.1 * c.t_d);
    EXPECT_NEAR(u.last.bias, c.turn_bias, 0.03);
  }
}

TEST(Identifier, ReelOutWindowAverages) {
  // Paper scenario: the line pays out at ~0.3 m/s; v and r are window averages.
  FlightConfig c;
  c.r0 = 124.0;
  c.r_dot = 0.3;
  c.duration = 80.0;
  const auto f = generate_flight(c);
  StateEstimator est;
  OnlineIdentifier id;
  int n = 0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const auto ev = id.update(to_sample(est.update(f[k].m), f[k].delta));
    if (ev != IdentifierEvent::kUpdated) continue;
    ++n;
    const auto& p = id.parameters();
    // Mean true r over the fit window ~ r at its middle.
    const double t_mid = static_cast<double>(f[k].m.stamp_ns) * 1e-9 - 0.5 * p.last.window_s;
    EXPECT_NEAR(p.p.r, c.r0 + c.r_dot * t_mid, 0.5);
    EXPECT_NEAR(p.p.v, c.v0, 0.1 * c.v0);
    EXPECT_NEAR(p.p.K, c.K, 0.1 * std::abs(c.K));
    EXPECT_NEAR(p.p.t_d, c.t_d, 0.1 * c.t_d);
  }
  EXPECT_GE(n, 10);
}

TEST(Identifier, CostOfOneIdentification) {
  // Not a timing assertion: prints the cost, checks the work done (delays x rows).
  FlightConfig c;
  c.duration = 50.0;
  const auto f = generate_flight(c);
  StateEstimator est;
  OnlineIdentifier id;
  for (const auto& fs : f) {
    const auto& e = est.update(fs.m);
    IdentifierSample s = to_sample(e, fs.delta);
    // Feed the buffer without crossings triggering fits (centre far away), then time one fit.
    s.phi += 10.0;
    id.update(s);
  }
  // CPU time of this thread, not wall time: the machine is shared.
  auto cpu_us = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
  };
  const int reps = 100;
  double us[2] = {0, 0};
  for (int w = 0; w < 2; ++w) {
    const double t0 = cpu_us();
    for (int i = 0; i < reps; ++i) id.identify_now(w == 0 ? 10.0 : 40.0);
    us[w] = (cpu_us() - t0) / reps;
  }
  const auto& st = id.parameters().last;
  std::printf(
      "  identification: %.0f us CPU per fit over 10 s, %.0f us over %.1f s (%d rows x %d "
      "delays)\n",
      us[0], us[1], st.window_s, st.rows, st.delays);
  EXPECT_EQ(st.delays, 111);
  EXPECT_GT(st.rows, 3000);
}

}  // namespace
}  // namespace kite::estimation
