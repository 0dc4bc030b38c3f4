// State estimator on synthetic figure-of-eight flights of eq. (3) with 0.1 deg encoders.
#include "estimation/state_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "model/kinematics.hpp"
#include "synthetic_flight.hpp"

namespace kite::estimation {
namespace {

using test::FlightConfig;
using test::FlightSample;
using test::generate_flight;

struct Errors {
  double gamma_rms = 0, gamma_max = 0, theta_dot_rms = 0, phi_dot_rms = 0, v_rel_rms = 0,
         theta_rms = 0, r_dot_rms = 0;
  int n = 0;
};

bool all_finite(const KiteStateEstimate& e) {
  const double v[] = {e.theta,         e.phi,      e.r,     e.theta_dot, e.phi_dot,     e.r_dot,
                      e.theta_ddot,    e.phi_ddot, e.gamma, e.gamma_dot, e.v_theta_phi, e.gamma_std,
                      e.heading_weight};
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return std::isfinite(e.quality);
}

// Errors over samples with t in [t0, t1) and not inside the excluded window.
Errors run(const std::vector<FlightSample>& f, double t0, double t1,
           const EstimatorSettings& s = {}, double ex0 = -1, double ex1 = -1) {
  StateEstimator est(s);
  Errors e;
  for (const auto& fs : f) {
    const auto& x = est.update(fs.m);
    EXPECT_TRUE(all_finite(x));
    const double t = static_cast<double>(fs.m.stamp_ns) * 1e-9;
    if (t < t0 || t >= t1 || (t >= ex0 && t < ex1)) continue;
    const double dg = model::wrap_pi(x.gamma - fs.gamma);
    e.gamma_rms += dg * dg;
    e.gamma_max = std::max(e.gamma_max, std::abs(dg));
    e.theta_dot_rms += std::pow(x.theta_dot - fs.theta_dot, 2);
    e.phi_dot_rms += std::pow(x.phi_dot - fs.phi_dot, 2);
    e.v_rel_rms += std::pow((x.v_theta_phi - fs.v) / fs.v, 2);
    e.theta_rms += std::pow(x.theta - fs.theta, 2);
    e.r_dot_rms += std::pow(x.r_dot - 0.0, 2);
    ++e.n;
  }
  const double n = e.n;
  e.gamma_rms = std::sqrt(e.gamma_rms / n);
  e.theta_dot_rms = std::sqrt(e.theta_dot_rms / n);
  e.phi_dot_rms = std::sqrt(e.phi_dot_rms / n);
  e.v_rel_rms = std::sqrt(e.v_rel_rms / n);
  e.theta_rms = std::sqrt(e.theta_rms / n);
  e.r_dot_rms = std::sqrt(e.r_dot_rms / n);
  std::printf(
      "  n=%d gamma rms %.4f max %.4f rad | theta_dot rms %.5f phi_dot rms %.5f rad/s | "
      "v rel rms %.4f | theta rms %.5f rad\n",
      e.n, e.gamma_rms, e.gamma_max, e.theta_dot_rms, e.phi_dot_rms, e.v_rel_rms, e.theta_rms);
  return e;
}

TEST(StateEstimator, SettingsValidateNamesTheField) {
  EXPECT_EQ(EstimatorSettings{}.validate(), "");
  EstimatorSettings s;
  s.sigma_phi = -1.0;
  EXPECT_NE(s.validate().find("sigma_phi"), std::string::npos);
  s = {};
  s.omega_hold = 0.05;
  EXPECT_NE(s.validate().find("omega_hold"), std::string::npos);
}

// Noise: 0.002 rad Gaussian + 0.1 deg quantisation on theta and phi (~0.3 m at 150 m), i.e.
// sigma ~0.0021 rad. At v/r = 0.17 rad/s the kite moves 0.0017 rad per sample, so one sample
// pair gives the direction to ~1.7 rad; the filter averages over ~0.3-0.5 s of a turning path.
// The measured RMS is ~0.038 rad (noise ~0.03, lag in the turns ~0.02, see docs/estimation.md);
// the bound 0.05 rad leaves ~30 % margin and is what the guidance can live with (the paper's
// tracking error bound b_e is 0.8 rad).
constexpr double kHeadingRmsBound = 0.05;

TEST(StateEstimator, HeadingAndRatesOnNoisyFigureEight) {
  FlightConfig c;
  const auto f = generate_flight(c);
  const Errors e = run(f, 2.0, c.duration);
  EXPECT_LT(e.gamma_rms, kHeadingRmsBound);
  EXPECT_LT(e.gamma_max, 0.25);
  EXPECT_LT(e.theta_dot_rms, 0.01);  // against ~0.17 rad/s of angular speed
  EXPECT_LT(e.phi_dot_rms, 0.01);
  EXPECT_LT(e.v_rel_rms, 0.06);
  EXPECT_LT(e.theta_rms, 0.0012);  // below the raw noise of 0.0021
}

TEST(StateEstimator, HeadingAcrossParametersAndSeeds) {
  for (std::uint64_t seed : {2ULL, 3ULL}) {
    for (double r0 : {124.0, 216.0}) {
      FlightConfig c;
      c.seed = seed;
      c.r0 = r0;
      c.period = 8.0 * r0 / 150.0;  // keep the figure-of-eight size in angles
      c.duration = 40.0;
      const auto f = generate_flight(c);
      // At 216 m the angular speed is 30 % lower for the same noise: the bound scales with it.
      const Errors e = run(f, 2.0, c.duration);
      EXPECT_LT(e.gamma_rms, kHeadingRmsBound * std::max(1.0, r0 / 150.0)) << r0 << " " << seed;
    }
  }
}

TEST(StateEstimator, PerAxisHeadingFallback) {
  FlightConfig c;
  const auto f = generate_flight(c);
  EstimatorSettings s;
  s.use_turn_model = false;
  const Errors e = run(f, 2.0, c.duration, s);
  EXPECT_LT(e.gamma_rms, 0.06);
}

TEST(StateEstimator, TurnModelIsActiveInNormalFlight) {
  FlightConfig c;
  const auto f = generate_flight(c);
  StateEstimator est;
  int active = 0, n = 0;
  for (const auto& fs : f) {
    const auto& e = est.update(fs.m);
    if (fs.m.stamp_ns < 2'000'000'000ULL) continue;
    ++n;
    active += e.turn_model_active ? 1 : 0;
    EXPECT_EQ(e.status, EstimateStatus::kOk);
  }
  EXPECT_EQ(active, n);
  EXPECT_EQ(est.estimate().counters.turn_model_starts, 1U);
  EXPECT_EQ(est.estimate().counters.turn_model_drops, 0U);
}

TEST(StateEstimator, LowSpeedSingularityNeverNaNAndRecovers) {
  FlightConfig c;
  c.slow_from = 20.0;  // the kite nearly stops (v down to 0.5 m/s) around t = 23 s
  c.slow_to = 26.0;
  c.slow_factor = 0.02;
  const auto f = generate_flight(c);
  StateEstimator est;
  double min_weight = 1.0;
  bool degraded_seen = false;
  for (const auto& fs : f) {
    const auto& e = est.update(fs.m);
    ASSERT_TRUE(all_finite(e)) << fs.m.stamp_ns;
    ASSERT_GE(e.gamma, -M_PI);
    ASSERT_LE(e.gamma, M_PI);
    min_weight = std::min(min_weight, e.heading_weight);
    degraded_seen |= e.status == EstimateStatus::kDegraded;
  }
  EXPECT_EQ(min_weight, 0.0);  // the heading was held
  EXPECT_GE(est.estimate().counters.turn_model_drops, 1U);
  EXPECT_GE(est.estimate().counters.turn_model_starts, 2U);
  EXPECT_TRUE(degraded_seen);
  // Before the dip and from 3 s after it the heading is as good as in normal flight.
  const Errors e = run(f, 2.0, c.duration, {}, 19.0, 29.0);
  EXPECT_LT(e.gamma_rms, kHeadingRmsBound);
}

TEST(StateEstimator, RejectsAndCountsBadSamples) {
  FlightConfig c;
  c.duration = 30.0;
  auto f = generate_flight(c);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Every 97th sample gets a NaN, every 89th an out-of-range azimuth, every 83rd an invalid
  // flag; samples 1000..1009 are dropped (seq gap); sample 1500 repeats the stamp of 1499 and
  // 1600 goes back in time.
  std::vector<FlightSample> in;
  std::uint64_t nan_n = 0, range_n = 0, stamp_n = 0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    FlightSample s = f[k];
    if (k >= 1000 && k < 1010) continue;
    if (k > 100) {
      if (k % 97 == 0) {
        s.m.theta = nan;
        ++nan_n;
      } else if (k % 89 == 0) {
        s.m.phi = 3.0;
        ++range_n;
      } else if (k % 83 == 0) {
        s.m.r_valid = false;
        ++nan_n;
      } else if (k == 1500) {
        s.m.stamp_ns = f[k - 1].m.stamp_ns;
        ++stamp_n;
      } else if (k == 1600) {
        s.m.stamp_ns = f[k - 5].m.stamp_ns;
        ++stamp_n;
      }
    }
    in.push_back(s);
  }
  StateEstimator est;
  double err2 = 0.0;
  int n = 0;
  for (const auto& s : in) {
    const auto& e = est.update(s.m);
    ASSERT_TRUE(all_finite(e));
    if (s.m.stamp_ns > 2'000'000'000ULL) {
      err2 += std::pow(model::wrap_pi(e.gamma - s.gamma), 2);
      ++n;
    }
  }
  const auto& cnt = est.estimate().counters;
  EXPECT_EQ(cnt.rejected_nan, nan_n);
  EXPECT_EQ(cnt.rejected_range, range_n);
  EXPECT_EQ(cnt.rejected_stamp, stamp_n);
  EXPECT_EQ(cnt.missing, 10U);
  EXPECT_EQ(cnt.resets, 0U);
  EXPECT_EQ(cnt.rejected_outlier, 0U);
  EXPECT_EQ(cnt.accepted, in.size() - nan_n - range_n - stamp_n);
  EXPECT_LT(std::sqrt(err2 / n), kHeadingRmsBound);
}

TEST(StateEstimator, OutlierGateRejectsASpike) {
  FlightConfig c;
  c.duration = 10.0;
  auto f = generate_flight(c);
  f[500].m.theta += 0.1;  // 50 sigma spike
  StateEstimator est;
  double max_jump = 0.0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const auto& e = est.update(f[k].m);
    if (k >= 499 && k <= 502) max_jump = std::max(max_jump, std::abs(e.theta - f[k].theta));
  }
  EXPECT_EQ(est.estimate().counters.rejected_outlier, 1U);
  EXPECT_LT(max_jump, 0.005);
}

TEST(StateEstimator, MissingSamplesUseStampsForDt) {
  FlightConfig c;
  const auto f = generate_flight(c);
  std::mt19937_64 rng(7);
  std::bernoulli_distribution drop(0.2);
  StateEstimator est;
  double err2 = 0.0;
  int n = 0;
  std::uint64_t dropped = 0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (k > 0 && k + 1 < f.size() && drop(rng)) {
      ++dropped;
      continue;
    }
    const auto& e = est.update(f[k].m);
    if (f[k].m.stamp_ns > 2'000'000'000ULL) {
      err2 += std::pow(model::wrap_pi(e.gamma - f[k].gamma), 2);
      ++n;
    }
  }
  EXPECT_EQ(est.estimate().counters.missing, dropped);
  std::printf("  20 %% dropped: gamma rms %.4f rad\n", std::sqrt(err2 / n));
  EXPECT_LT(std::sqrt(err2 / n), kHeadingRmsBound * 1.2);
}

TEST(StateEstimator, GapBeyondMaxGapRestartsTheFilter) {
  FlightConfig c;
  c.duration = 20.0;
  const auto f = generate_flight(c);
  EstimatorSettings es;
  es.max_gap_s = 0.5;  // the 1 s gap below exceeds it (gap_test.cpp: bridged gaps)
  StateEstimator est(es);
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (k >= 1000 && k < 1100) continue;  // 1 s without data
    const auto& e = est.update(f[k].m);
    if (k == 1100) {
      EXPECT_EQ(e.status, EstimateStatus::kInitializing);
    }
    if (k == 1400) {
      EXPECT_EQ(e.status, EstimateStatus::kOk);
    }
  }
  EXPECT_EQ(est.estimate().counters.resets, 1U);
  EXPECT_EQ(est.estimate().counters.missing, 100U);
}

TEST(StateEstimator, ReelOutSpeed) {
  FlightConfig c;
  c.r_dot = 0.3;  // paper: 124 m -> 216 m in 300 s
  c.duration = 30.0;
  const auto f = generate_flight(c);
  StateEstimator est;
  double err2 = 0.0;
  int n = 0;
  for (const auto& fs : f) {
    const auto& e = est.update(fs.m);
    if (fs.m.stamp_ns < 5'000'000'000ULL) continue;
    err2 += std::pow(e.r_dot - c.r_dot, 2);
    ++n;
    EXPECT_NEAR(e.r, fs.r, 0.1);
  }
  EXPECT_LT(std::sqrt(err2 / n), 0.05);
}

std::vector<std::uint64_t> bits_of(const KiteStateEstimate& e) {
  const double v[] = {e.theta,         e.phi,      e.r,     e.theta_dot, e.phi_dot,     e.r_dot,
                      e.theta_ddot,    e.phi_ddot, e.gamma, e.gamma_dot, e.v_theta_phi, e.gamma_std,
                      e.heading_weight};
  std::vector<std::uint64_t> b;
  for (double x : v) {
    std::uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    b.push_back(u);
  }
  b.push_back(e.stamp_ns);
  b.push_back(static_cast<std::uint64_t>(e.status));
  return b;
}

TEST(StateEstimator, DeterministicBitForBit) {
  FlightConfig c;
  c.duration = 20.0;
  c.slow_from = 8.0;
  c.slow_to = 12.0;
  const auto f = generate_flight(c);
  StateEstimator a, b;
  for (const auto& fs : f) ASSERT_EQ(bits_of(a.update(fs.m)), bits_of(b.update(fs.m)));
  // A reset estimator replays the same outputs.
  StateEstimator c2;
  std::vector<std::vector<std::uint64_t>> first;
  first.reserve(f.size());
  for (const auto& fs : f) first.push_back(bits_of(c2.update(fs.m)));
  c2 = StateEstimator{};
  for (std::size_t k = 0; k < f.size(); ++k) ASSERT_EQ(bits_of(c2.update(f[k].m)), first[k]);
}

}  // namespace
}  // namespace kite::estimation
