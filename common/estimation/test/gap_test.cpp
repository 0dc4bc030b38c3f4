// Gaps in the measurement stream (issue 12 item 1): lost samples and stalls of 2 s and 5 s are
// bridged by the state estimator's prediction with the steering model (no restart, no
// kInitializing, a continuous heading), and the identifier never pairs heading and input
// across a gap, so that K and t_d stay within the spread of a flight without loss.
// Samples are fed as the estimator core feeds them: each with the steering delta applied since
// the previous received sample (over a gap: the latest command, held), the identifier sample
// of the previous estimate completed with that delta.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <vector>

#include "estimation/identifier.hpp"
#include "estimation/state_estimator.hpp"
#include "model/kinematics.hpp"
#include "synthetic_flight.hpp"

namespace kite::estimation {
namespace {

using test::FlightConfig;
using test::FlightSample;
using test::generate_flight;

struct GapRun {
  int initializing_after = 0;   // kInitializing outputs after the first kOk
  double err_first = 0.0;       // [rad] heading error of the first sample after the gap
  double err_pred = 0.0;        // [rad] heading error of the prediction to that sample
  double err_after_half_s = 0;  // [rad] largest heading error from 0.5 s after the gap on
  double excess_step = 0.0;     // [rad] largest |step of gamma - step of the truth| after the gap
  double rms = 0.0;             // [rad] heading error RMS after 2 s (gap samples excluded)
  EstimatorCounters counters;
  std::vector<ModelParameterEstimate> updates;
};

// `drop(k)`: sample k is lost. `gap_from`, `gap_to`: the samples of one gap (for the checks).
template <class Drop>
GapRun fly(const std::vector<FlightSample>& f, const FlightConfig& c, Drop drop,
           std::size_t gap_from = 0, std::size_t gap_to = 0, EstimatorSettings es = {}) {
  StateEstimator est(es);
  est.set_steering_model(c.K, c.t_d);
  OnlineIdentifier id;
  GapRun out;
  bool ok_seen = false, have_prev = false;
  KiteStateEstimate prev;
  double prev_gamma = 0.0, prev_truth = 0.0, rms = 0.0;
  int n = 0;
  std::size_t last_k = 0;
  for (std::size_t k = 1; k < f.size(); ++k) {
    if (drop(k)) continue;
    // The delta applied since the previous received sample: the latest command (k - 1's).
    const double delta = f[k - 1].delta;
    if (k >= gap_to && last_k < gap_from && gap_to > 0) {
      // The prediction alone to this stamp (a copy of the estimator, a NaN sample).
      StateEstimator probe = est;
      MeasurementSample bad = f[k].m;
      bad.theta = std::nan("");
      out.err_pred = std::abs(model::wrap_pi(probe.update(bad, delta).gamma - f[k].gamma));
    }
    const KiteStateEstimate& e = est.update(f[k].m, delta);
    if (have_prev) {
      const auto ev = id.update(make_identifier_sample(prev, delta));
      if (ev == IdentifierEvent::kUpdated) out.updates.push_back(id.parameters());
    }
    const double t = static_cast<double>(f[k].m.stamp_ns) * 1e-9;
    const double err = std::abs(model::wrap_pi(e.gamma - f[k].gamma));
    if (e.status == EstimateStatus::kOk) ok_seen = true;
    if (ok_seen && e.status == EstimateStatus::kInitializing) ++out.initializing_after;
    if (gap_to > 0 && k == gap_to) out.err_first = err;
    if (gap_to > 0 && k >= gap_to) {
      const double t_gap = static_cast<double>(f[gap_to].m.stamp_ns) * 1e-9;
      if (t >= t_gap + 0.5) out.err_after_half_s = std::max(out.err_after_half_s, err);
      if (k > gap_to && last_k >= gap_to) {
        const double step = model::wrap_pi(e.gamma - prev_gamma);
        const double truth = model::wrap_pi(f[k].gamma - prev_truth);
        out.excess_step = std::max(out.excess_step, std::abs(step - truth));
      }
    }
    if (t > 2.0) {
      rms += err * err;
      ++n;
    }
    prev = e;
    have_prev = true;
    prev_gamma = e.gamma;
    prev_truth = f[k].gamma;
    last_k = k;
  }
  out.rms = std::sqrt(rms / std::max(n, 1));
  out.counters = est.estimate().counters;
  return out;
}

FlightConfig flight() {
  FlightConfig c;
  c.duration = 60.0;
  return c;
}

TEST(Gaps, SingleLostSampleIsBridged) {
  const FlightConfig c = flight();
  const auto f = generate_flight(c);
  const GapRun r = fly(
      f, c, [](std::size_t k) { return k == 2000; }, 2000, 2001);
  // The same samples without the loss, checked over the same samples.
  const GapRun base = fly(
      f, c, [](std::size_t) { return false; }, 2000, 2001);
  std::printf(
      "  heading error after the lost sample %.4f rad (no loss %.4f), excess step %.4f "
      "(no loss %.4f)\n",
      r.err_first, base.err_first, r.excess_step, base.excess_step);
  EXPECT_EQ(r.counters.missing, 1U);
  EXPECT_EQ(r.counters.resets, 0U);
  EXPECT_EQ(r.initializing_after, 0);
  EXPECT_LT(r.err_first, base.err_first + 0.01);
  EXPECT_LT(r.excess_step, base.excess_step + 0.01);
}

TEST(Gaps, RandomLossTwoAndTenPercent) {
  const FlightConfig c = flight();
  const auto f = generate_flight(c);
  const GapRun base = fly(f, c, [](std::size_t) { return false; });
  for (double p : {0.02, 0.10}) {
    std::mt19937_64 rng(42);
    std::bernoulli_distribution lost(p);
    std::vector<bool> drop(f.size());
    for (std::size_t k = 0; k < f.size(); ++k) drop[k] = k > 0 && lost(rng);
    const GapRun r = fly(f, c, [&](std::size_t k) { return drop[k]; });
    std::printf("  loss %.0f %%: heading rms %.4f rad (no loss %.4f), %zu identifications\n",
                100 * p, r.rms, base.rms, r.updates.size());
    EXPECT_EQ(r.counters.resets, 0U);
    EXPECT_EQ(r.initializing_after, 0);
    EXPECT_LT(r.rms, 1.3 * base.rms + 0.005);
  }
}

struct GapCase {
  double gap_s;
  double first_excess;  // [rad] first state after the gap: at most this beyond the prediction
  double after_half_s;  // [rad] heading error bound from 0.5 s after the gap on
};

class GapOf : public ::testing::TestWithParam<GapCase> {};

TEST_P(GapOf, IsBridgedWithoutRestartAndContinuous) {
  const double gap_s = GetParam().gap_s;
  // The steering is held over the outage (a turn of 0.8 rad/s, so that the kite stays in the
  // sky): the delta the estimator receives at the end of the gap is the one applied over it.
  FlightConfig c = flight();
  c.hold_from = 20.0;
  c.hold_to = 20.0 + gap_s;
  c.hold_delta = 0.8 / c.K;
  c.duration = c.hold_to + 10.0;
  const auto f = generate_flight(c);
  const std::size_t from = 2000, to = from + static_cast<std::size_t>(std::lround(gap_s / 0.01));
  const GapRun r = fly(
      f, c, [&](std::size_t k) { return k >= from && k < to; }, from, to);
  std::printf(
      "  %.0f s gap: heading error predicted %.3f, first sample %.3f, max from +0.5 s %.3f rad; "
      "largest excess step %.3f rad; rms %.4f rad\n",
      gap_s, r.err_pred, r.err_first, r.err_after_half_s, r.excess_step, r.rms);
  EXPECT_EQ(r.counters.resets, 0U);
  EXPECT_EQ(r.counters.bridged, 1U);
  EXPECT_EQ(r.initializing_after, 0);
  // The prediction with eq. (3a) and the applied steering; the first state after the gap no
  // further from the truth than the prediction was, plus what the first samples can justify;
  // then re-converging. After 5 s the position error of the prediction (the speed varies
  // with the heading, the model holds it) pulls the heading for about a second.
  EXPECT_LT(r.err_pred, 0.1);
  EXPECT_LT(r.err_first, r.err_pred + GetParam().first_excess);
  EXPECT_LT(r.err_after_half_s, GetParam().after_half_s);
  EXPECT_LT(r.excess_step, 0.2);
  // The same gap beyond max_gap_s restarts the filter (the documented re-initialisation).
  EstimatorSettings es;
  es.max_gap_s = 0.5 * gap_s;
  const GapRun restart = fly(
      f, c, [&](std::size_t k) { return k >= from && k < to; }, from, to, es);
  EXPECT_EQ(restart.counters.resets, 1U);
  EXPECT_GT(restart.initializing_after, 0);
}

INSTANTIATE_TEST_SUITE_P(Stall, GapOf,
                         ::testing::Values(GapCase{2.0, 0.05, 0.15}, GapCase{5.0, 0.15, 0.4}));

TEST(Gaps, LostPredictionRestarts) {
  // After a 3 s gap the kite reappears 0.5 rad away from anywhere it could have flown (a
  // sensor re-zeroed during the outage): the gate after the bridge restarts the filter.
  const FlightConfig c = flight();
  auto f = generate_flight(c);
  for (std::size_t k = 2300; k < f.size(); ++k) f[k].m.phi += 1.0;
  EstimatorSettings es;
  es.q_angle = 1e-4;  // a tight per-axis model, so that the gated covariance stays small
  const GapRun r = fly(
      f, c, [](std::size_t k) { return k >= 2000 && k < 2300; }, 2000, 2300, es);
  EXPECT_EQ(r.counters.lost, 1U);
  EXPECT_EQ(r.counters.resets, 1U);
}

// Identified K, t_d under loss and gaps, against the spread of loss-free flights (3 seeds).
TEST(Gaps, IdentificationUnderLossStaysWithinTheLossFreeSpread) {
  double k_lo = 1e9, k_hi = -1e9, td_lo = 1e9, td_hi = -1e9;
  std::vector<std::vector<FlightSample>> flights;
  FlightConfig c = flight();
  for (std::uint64_t seed : {1, 2, 3}) {
    c.seed = seed;
    flights.push_back(generate_flight(c));
    const GapRun r = fly(flights.back(), c, [](std::size_t) { return false; });
    ASSERT_GE(r.updates.size(), 8U);
    for (const auto& u : r.updates) {
      k_lo = std::min(k_lo, u.p.K);
      k_hi = std::max(k_hi, u.p.K);
      td_lo = std::min(td_lo, u.p.t_d);
      td_hi = std::max(td_hi, u.p.t_d);
    }
  }
  std::printf("  no loss: K in [%.3f, %.3f] (true %.2f), t_d in [%.3f, %.3f] (true %.2f)\n", k_lo,
              k_hi, c.K, td_lo, td_hi, c.t_d);
  // The spread, widened by half its width on each side.
  const double kw = 0.5 * (k_hi - k_lo), tw = 0.5 * (td_hi - td_lo);
  struct Case {
    const char* name;
    double p;
    std::size_t gap_from, gap_len;
  };
  for (const Case& cs : {Case{"2 %", 0.02, 0, 0}, Case{"10 %", 0.10, 0, 0},
                         Case{"2 s gap", 0.0, 2500, 200}, Case{"5 s gap", 0.0, 2500, 500}}) {
    for (std::size_t i = 0; i < flights.size(); ++i) {
      std::mt19937_64 rng(100 + i);
      std::bernoulli_distribution lost(cs.p);
      std::vector<bool> drop(flights[i].size());
      for (std::size_t k = 0; k < drop.size(); ++k) {
        drop[k] = (k > 0 && cs.p > 0.0 && lost(rng)) ||
                  (k >= cs.gap_from && k < cs.gap_from + cs.gap_len);
      }
      c.seed = i + 1;
      const GapRun r = fly(flights[i], c, [&](std::size_t k) { return drop[k]; });
      double lo_k = 1e9, hi_k = -1e9, lo_t = 1e9, hi_t = -1e9;
      for (const auto& u : r.updates) {
        lo_k = std::min(lo_k, u.p.K);
        hi_k = std::max(hi_k, u.p.K);
        lo_t = std::min(lo_t, u.p.t_d);
        hi_t = std::max(hi_t, u.p.t_d);
      }
      std::printf("  %s seed %zu: %zu identifications, K in [%.3f, %.3f], t_d in [%.3f, %.3f]\n",
                  cs.name, i + 1, r.updates.size(), lo_k, hi_k, lo_t, hi_t);
      EXPECT_GE(r.updates.size(), 6U) << cs.name;
      EXPECT_GE(lo_k, k_lo - kw) << cs.name;
      EXPECT_LE(hi_k, k_hi + kw) << cs.name;
      EXPECT_GE(lo_t, td_lo - tw) << cs.name;
      EXPECT_LE(hi_t, td_hi + tw) << cs.name;
    }
  }
}

}  // namespace
}  // namespace kite::estimation
