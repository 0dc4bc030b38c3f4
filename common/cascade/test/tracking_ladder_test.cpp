// Fixed-step tests of the tracking core's ladder of fallbacks (tracking_core.hpp): missing
// states bridged by prediction with the Smith predictor's own model, FALLBACK on the
// prediction, FAULT only after state_fault_s with the steering ramped, bumpless resume,
// the actuator limit with the dither, and the input checks.
#include "cascade/tracking_core.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace kite::cascade {
namespace {

constexpr std::uint64_t kMs = 1000000;
constexpr std::uint64_t kTs = 10 * kMs;
constexpr double kRate = 3.0;  // [m/s] smith.delta_rate_max of config/default.yaml

tracking::SmithSettings smith_settings() {
  tracking::SmithSettings s;
  s.delta_max = 1.0;
  s.delta_rate_max = kRate;
  return s;
}

CascadeSettings cascade_settings(double excitation = 0.0) {
  CascadeSettings c;
  c.excitation_m = excitation;
  return c;
}

KiteStateMsg state_at(std::uint64_t k, double gamma) {
  KiteStateMsg s;
  s.header.stamp_ns = k * kTs;
  s.header.seq = k;
  s.theta = 0.5;
  s.phi = 0.1;
  s.r = 150.0;
  s.gamma = gamma;
  s.v_theta_phi = 30.0;
  s.status = kEstimateOk;
  return s;
}

HeadingCommandMsg command_at(std::uint64_t k, double gamma) {
  HeadingCommandMsg c;
  c.header.stamp_ns = k * kTs;
  c.valid = true;
  for (int i = 0; i < 30; ++i) c.plan.push_back(gamma);
  c.gamma_cmd = gamma;
  return c;
}

// The control model as the plant: gamma_{k+1} = gamma_k + K Ts delta_{k-d} (eq. 3a, the
// Smith predictor's own model with SmithParams{} K = -2, t_d = 0.6 s).
struct ModelPlant {
  double gamma = 0.0;
  std::vector<double> applied;  // delta_0 .. delta_k
  void advance() {
    const int d = 60;
    const int k = static_cast<int>(applied.size()) - 1;
    const double u = k - d >= 0 ? applied[static_cast<std::size_t>(k - d)] : 0.0;
    gamma += -2.0 * 0.01 * u;
  }
};

// Runs the core against the model plant; `state_missing(k)` drops the state of cycle k
// (the core steps on the stamp with its last state). Returns the deltas.
struct Flight {
  TrackingCore core{smith_settings(), cascade_settings()};
  ModelPlant plant;
  KiteStateMsg last;
  bool have = false;
  std::vector<double> delta;
  std::vector<std::uint8_t> mode;
  void cycle(std::uint64_t k, bool missing, double cmd) {
    if (!missing) {
      last = state_at(k, plant.gamma);
      have = true;
    }
    const HeadingCommandMsg c = command_at(k, cmd);
    const auto& out = core.step(k * kTs, have ? &last : nullptr, &c);
    delta.push_back(out.delta);
    mode.push_back(out.mode);
    plant.applied.push_back(out.delta);
    plant.advance();
  }
};

double largest_step(const std::vector<double>& d) {
  double m = 0.0;
  for (std::size_t i = 1; i < d.size(); ++i) m = std::max(m, std::fabs(d[i] - d[i - 1]));
  return m;
}

TEST(TrackingLadder, SingleMissingStateIsBridgedInNormal) {
  Flight with_gap, without;
  for (std::uint64_t k = 1; k < 300; ++k) {
    const double cmd = k < 100 ? 0.0 : 0.8;  // a turn: the predictor's history matters
    with_gap.cycle(k, k == 150, cmd);
    without.cycle(k, false, cmd);
  }
  EXPECT_EQ(with_gap.mode[149], kSteeringNormal);
  EXPECT_EQ(with_gap.core.counters().bridged, 1U);
  EXPECT_EQ(with_gap.core.counters().fault, 0U);
  // On the model plant the prediction is exact: the steering is the same as without the gap.
  for (std::size_t i = 0; i < with_gap.delta.size(); ++i) {
    EXPECT_NEAR(with_gap.delta[i], without.delta[i], 1e-9) << i;
  }
}

TEST(TrackingLadder, PredictionIsTheSmithModelOverALongOutage) {
  Flight f;
  for (std::uint64_t k = 1; k < 400; ++k) {
    const bool missing = k >= 200 && k < 350;  // 1.5 s without state
    f.cycle(k, missing, k < 100 ? 0.0 : 0.6);
    if (missing) {
      // predicted() is the state at the stamp of this cycle, before this cycle's input.
      const double plant_gamma_before =
          f.plant.gamma +
          2.0 * 0.01 * (static_cast<int>(k) - 60 >= 1 ? f.plant.applied[k - 1 - 60] : 0.0);
      EXPECT_NEAR(f.core.predicted().gamma, plant_gamma_before, 1e-9) << k;
    }
  }
  EXPECT_EQ(f.core.counters().fault, 0U);
  EXPECT_EQ(f.core.counters().resumed, 1U);
  EXPECT_LE(largest_step(f.delta), kRate * 0.01 + 1e-12);
}

TEST(TrackingLadder, OutageGoesBridgedThenFallbackThenRampedFault) {
  TrackingCore t(smith_settings(), cascade_settings());
  const CascadeSettings cs = cascade_settings();
  KiteStateMsg s = state_at(1, 2.0);  // heading down the window, far from the zenith
  const HeadingCommandMsg c = command_at(1, 2.0);
  // Steer hard for a while (delta saturated at the command).
  double prev = 0.0;
  for (std::uint64_t k = 1; k < 100; ++k) {
    s = state_at(k, 1.0);
    const HeadingCommandMsg ck = command_at(k, 2.0);
    prev = t.step(k * kTs, &s, &ck).delta;
  }
  ASSERT_GT(std::fabs(prev), 0.3);
  double prev_cmd = t.output().gamma_cmd;
  double fallback_cmd = prev_cmd;
  std::vector<double> d{prev};
  for (std::uint64_t k = 100; k < 100 + 500; ++k) {  // 5 s without any state
    const auto& out = t.step(k * kTs, &s, &c);
    const double age = static_cast<double>(k - 99) * 0.01;
    d.push_back(out.delta);
    if (age <= cs.state_bridge_s + 1e-9) {
      EXPECT_NE(out.mode, kSteeringFault) << k;
    } else if (age <= cs.state_fault_s + 1e-9) {
      EXPECT_EQ(out.mode, kSteeringFallback) << k;
      fallback_cmd = out.gamma_cmd;
      // On the prediction, towards the zenith at the safe heading rate.
      EXPECT_LE(std::fabs(out.gamma_cmd - cs.safe_heading_rad),
                std::fabs(prev_cmd - cs.safe_heading_rad) + 1e-12)
          << k;
    } else {
      EXPECT_EQ(out.mode, kSteeringFault) << k;
    }
    prev_cmd = out.gamma_cmd;
  }
  EXPECT_LT(fallback_cmd, 2.0 - 1.0);                // turned up towards the zenith
  EXPECT_EQ(d.back(), 0.0);                          // neutral at last
  EXPECT_LE(largest_step(d), kRate * 0.01 + 1e-12);  // never a step, FAULT included
  EXPECT_GT(t.counters().bridged, 5U);
  EXPECT_GT(t.counters().predicted_fallback, 250U);
  EXPECT_GT(t.counters().fault, 150U);
}

TEST(TrackingLadder, ResumeAfterOutageIsBumpless) {
  TrackingCore t(smith_settings(), cascade_settings());
  std::vector<double> d, g;
  for (std::uint64_t k = 1; k < 300; ++k) {
    // The real heading when the state returns is 0.3 rad off the prediction.
    const bool missing = k >= 100 && k < 150;
    const KiteStateMsg s = state_at(k, missing ? 0.0 : (k < 100 ? 0.0 : 0.3));
    const HeadingCommandMsg c = command_at(k, 0.2);
    const auto& out = t.step(k * kTs, missing ? nullptr : &s, &c);
    (void)missing;
    d.push_back(out.delta);
    g.push_back(t.predicted().gamma);
  }
  EXPECT_EQ(t.counters().resumed, 1U);
  EXPECT_LE(largest_step(d), kRate * 0.01 + 1e-12);
  // The state steered on does not jump by the prediction error: it is blended out over
  // resume_blend_s (0.2 s, 20 cycles).
  TrackingCore t2(smith_settings(), cascade_settings());
  double prev_gamma_hat = 0.0, worst = 0.0;
  for (std::uint64_t k = 1; k < 300; ++k) {
    const bool missing = k >= 100 && k < 150;
    const KiteStateMsg s = state_at(k, k < 100 ? 0.0 : 0.3);
    const HeadingCommandMsg c = command_at(k, 0.0);
    const auto& out = t2.step(k * kTs, missing ? nullptr : &s, &c);
    if (k > 140 && k < 200)
      worst = std::max(worst, std::fabs(out.gamma_predicted - prev_gamma_hat));
    prev_gamma_hat = out.gamma_predicted;
  }
  EXPECT_LT(worst, 0.3 / 5.0);  // without the blend: 0.3 rad at once
}

TEST(TrackingLadder, DitherStaysInsideTheActuatorLimit) {
  TrackingCore t(smith_settings(), cascade_settings(0.08));
  double largest = 0.0;
  std::vector<double> d;
  for (std::uint64_t k = 1; k < 2000; ++k) {
    const KiteStateMsg s = state_at(k, 0.0);
    const HeadingCommandMsg c = command_at(k, (k / 300) % 2 == 0 ? 2.5 : -2.5);  // saturates
    const auto& out = t.step(k * kTs, &s, &c);
    largest = std::max(largest, std::fabs(out.delta));
    d.push_back(out.delta);
  }
  EXPECT_LE(largest, 1.0);
  EXPECT_GT(largest, 0.99);  // the limit is reached (the test can fail)
  EXPECT_LE(largest_step(d), kRate * 0.01 + 1e-12);
}

TEST(TrackingLadder, BadStatesAreRejectedAndTheNextGoodOneTaken) {
  TrackingCore t(smith_settings(), cascade_settings());
  KiteStateMsg s = state_at(1, 0.0);
  HeadingCommandMsg c = command_at(1, 0.3);
  ASSERT_EQ(t.step(1 * kTs, &s, &c).mode, kSteeringNormal);
  s = state_at(2, std::numeric_limits<double>::quiet_NaN());
  c = command_at(2, 0.3);
  t.step(2 * kTs, &s, &c);
  s = state_at(3, 0.0);
  s.theta = 3.0;  // below the ground, beyond the zenith
  c = command_at(3, 0.3);
  t.step(3 * kTs, &s, &c);
  s = state_at(1000, 0.0);  // stamped 10 s after the clock
  c = command_at(4, 0.3);
  t.step(4 * kTs, &s, &c);
  EXPECT_EQ(t.counters().state_nonfinite, 1U);
  EXPECT_EQ(t.counters().state_range, 1U);
  EXPECT_EQ(t.counters().state_future, 1U);
  EXPECT_EQ(t.output().mode, kSteeringNormal);  // bridged meanwhile
  EXPECT_TRUE(std::isfinite(t.output().delta));
  // The next good sample is used at once (the prediction age back to 0).
  s = state_at(5, 0.1);
  t.step(5 * kTs, &s, &c);
  EXPECT_EQ(t.predicted().age_s, 0.0);
  EXPECT_EQ(t.predicted().gamma, 0.1);
  EXPECT_EQ(t.counters().bridged, 3U);  // 10, 20 and 30 ms old
}

TEST(TrackingLadder, BadCommandsAreTheGuidanceFallback) {
  TrackingCore t(smith_settings(), cascade_settings());
  KiteStateMsg s = state_at(1, 0.0);
  HeadingCommandMsg c = command_at(1, 0.3);
  ASSERT_EQ(t.step(1 * kTs, &s, &c).mode, kSteeringNormal);
  s = state_at(2, 0.0);
  c = command_at(2 + 100, 3.1);  // 1 s in the future, straight down
  // Treated as missing: the last good plan, one cycle old, is still in time.
  EXPECT_EQ(t.step(2 * kTs, &s, &c).mode, kSteeringNormal);
  EXPECT_NEAR(t.output().gamma_cmd, 0.3, 1e-12);  // not obeyed
  s = state_at(3, 0.0);
  c = command_at(3, 0.2);
  c.plan[5] = std::numeric_limits<double>::quiet_NaN();
  // Missing again: the last good plan is two cycles old, the guidance fallback.
  EXPECT_EQ(t.step(3 * kTs, &s, &c).mode, kSteeringFallback);
  EXPECT_NEAR(t.output().gamma_cmd, 0.3, 1e-12);
  EXPECT_EQ(t.counters().command_future, 1U);
  EXPECT_EQ(t.counters().command_nonfinite, 1U);
  s = state_at(4, 0.0);
  c = command_at(4, 0.2);
  EXPECT_EQ(t.step(4 * kTs, &s, &c).mode, kSteeringNormal);
  EXPECT_NEAR(t.output().gamma_cmd, 0.2, 1e-12);
}

// The plant turns towards the ground as well (gravity, c_g cos(theta) sin(gamma), which
// eq. (3a) leaves out): the fitted turn keeps the prediction close over a 1 s outage.
double gravity_outage_error(double tau_s, double* c_fit) {
  CascadeSettings cs = cascade_settings();
  cs.gravity_turn_tau_s = tau_s;
  TrackingCore t(smith_settings(), cs);
  const double c_g = 0.6, theta = 0.5;
  double gamma = 0.0;
  std::vector<double> applied;
  double worst = 0.0;
  for (std::uint64_t k = 1; k < 2600; ++k) {
    const bool missing = k >= 2500;  // the last second without state
    KiteStateMsg s = state_at(k, gamma);
    s.theta = theta;
    const double cmd = 1.2 * std::sin(0.004 * static_cast<double>(k) * 3.14159);
    const HeadingCommandMsg c = command_at(k, cmd);
    const auto& out = t.step(k * kTs, missing ? nullptr : &s, &c);
    if (missing) worst = std::max(worst, std::fabs(model::wrap_pi(t.predicted().gamma - gamma)));
    applied.push_back(out.delta);
    const int d = 60;
    const int i = static_cast<int>(applied.size()) - 1 - d;
    gamma =
        model::wrap_pi(gamma + -2.0 * 0.01 * (i >= 0 ? applied[static_cast<std::size_t>(i)] : 0.0) +
                       c_g * std::cos(theta) * std::sin(gamma) * 0.01);
  }
  *c_fit = t.gravity_turn();
  return worst;
}

TEST(TrackingLadder, PredictionIncludesTheFittedTurnOfGravity) {
  double c_on = 0.0, c_off = 0.0;
  const double with_fit = gravity_outage_error(2.0, &c_on);
  const double without = gravity_outage_error(0.0, &c_off);
  EXPECT_NEAR(c_on, 0.6, 0.1);
  EXPECT_EQ(c_off, 0.0);
  EXPECT_GT(without, 0.05);  // the test can fail: gravity matters over 1 s
  EXPECT_LT(with_fit, without / 3.0) << with_fit << " vs " << without;
}

}  // namespace
}  // namespace kite::cascade
