#include "tracking/smith_predictor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <vector>

namespace kite::tracking {
namespace {

constexpr double kTs = 0.01;

// Discrete plant of (3a) with forward Euler: gamma_{k+1} = gamma_k + K Ts delta_{k-d}.
class DelayedIntegrator {
 public:
  DelayedIntegrator(double k, int d, double gamma0)
      : k_(k), pipe_(static_cast<std::size_t>(d), 0.0), gamma_(gamma0) {}
  double gamma() const { return gamma_; }
  void apply(double delta) {
    pipe_.push_back(delta);
    const double acting = pipe_.front();
    pipe_.pop_front();
    gamma_ += k_ * kTs * acting;
  }

 private:
  double k_;
  std::deque<double> pipe_;
  double gamma_;
};

double command(int k) {
  const double t = k * kTs;
  return (t > 0.5 ? 0.8 : 0.0) + 0.6 * std::sin(0.7 * t) + (t > 12.0 ? -1.2 : 0.0);
}

SmithSettings unsaturated() {
  SmithSettings s;
  s.delta_max = 1e6;
  return s;
}

// Closed loop on the nominal plant = nominal delay-free Euler loop shifted by d samples:
// z_{k+1} = (1 - K C0 Ts) z_k + K C0 Ts gamma_cmd_k, gamma_k = z_{k-d} (z_{j<0} = z_0).
TEST(Smith, NominalPlantGivesDelayedNominalResponse) {
  const SmithParams p;  // K = -2, t_d = 0.6 (d = 60), C0 = -0.83
  const int d = 60;
  SmithPredictor smith(unsaturated(), p);
  ASSERT_EQ(smith.delay_samples(), d);
  const double gamma0 = 0.3;
  DelayedIntegrator plant(p.K, d, gamma0);
  std::vector<double> z{gamma0};
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double expected = k >= d ? z[static_cast<std::size_t>(k - d)] : z[0];
    worst = std::max(worst, std::abs(plant.gamma() - expected));
    const double delta = smith.step(command(k), plant.gamma());
    plant.apply(delta);
    z.push_back((1.0 - p.K * p.C0 * kTs) * z.back() + p.K * p.C0 * kTs * command(k));
  }
  EXPECT_LT(worst, 1e-9);
  // It did track: the last command was reached (nominal loop bandwidth 1.66 rad/s).
  EXPECT_GT(std::abs(z.back()), 0.1);
}

// With saturation the prediction remains exact on the nominal plant (anti-windup: the model is
// driven by the applied delta) and a step is approached without overshoot.
TEST(Smith, SaturationKeepsPredictionExactNoOvershoot) {
  SmithSettings s;
  s.delta_max = 0.1;
  s.delta_rate_max = 0.5;
  const SmithParams p;
  SmithSettings sat = s;
  SmithPredictor smith(sat, p);
  DelayedIntegrator plant(p.K, 60, 0.0);
  std::vector<double> gamma_hat;
  std::vector<double> gamma;
  const double target = 2.0;
  double peak = -1e9;
  for (int k = 0; k < 3000; ++k) {
    gamma.push_back(plant.gamma());
    plant.apply(smith.step(target, plant.gamma()));
    gamma_hat.push_back(smith.prediction());
    peak = std::max(peak, plant.gamma());
    EXPECT_LE(std::abs(smith.last_delta()), s.delta_max);
  }
  EXPECT_GT(smith.saturated_steps(), 100u);
  for (std::size_t k = 0; k + 60 < gamma.size(); ++k) {
    ASSERT_NEAR(gamma[k + 60], gamma_hat[k], 1e-9) << k;
  }
  EXPECT_LE(peak, target + 1e-9);
  EXPECT_NEAR(gamma.back(), target, 1e-6);
}

// 20 % off in K and t_d, the robust-stability case of section 2.2: the loop stays stable
// (bounded) and the step response converges.
TEST(Smith, StableWithTwentyPercentMismatch) {
  const SmithParams p;
  for (double fk : {0.8, 1.2}) {
    for (double ft : {0.8, 1.2}) {
      SmithPredictor smith(unsaturated(), p);
      DelayedIntegrator plant(p.K * fk, static_cast<int>(std::lround(60 * ft)), 0.0);
      double peak = 0.0;
      double late_error = 0.0;
      for (int k = 0; k < 4000; ++k) {
        plant.apply(smith.step(1.0, plant.gamma()));
        peak = std::max(peak, std::abs(plant.gamma()));
        if (k > 3500) late_error = std::max(late_error, std::abs(plant.gamma() - 1.0));
      }
      EXPECT_LT(peak, 1.5) << fk << " " << ft;
      EXPECT_LT(late_error, 1e-3) << fk << " " << ft;
    }
  }
}

// Parameter changes during tracking of a 0.5 rad/s sinusoid: K +20 %, t_d +0.1 s, C0 +10 %.
struct BumpFigures {
  double step_before = 0.0;  // [m] largest |delta_k - delta_{k-1}| before the change
  double step_after = 0.0;   // [m] the same in the 1 s after it
  double hat_before = 0.0;   // [rad] largest |gamma_hat_k - gamma_hat_{k-1}| before
  double hat_after = 0.0;    // [rad] after
  int d_final = 0;
  double c0_final = 0.0;
};

BumpFigures run_parameter_change(const SmithSettings& s) {
  const SmithParams p;
  SmithPredictor smith(s, p);
  DelayedIntegrator plant(p.K, 60, 0.0);
  const auto cmd = [](int k) { return 1.2 * std::sin(0.5 * k * kTs); };
  BumpFigures f;
  double delta_prev = 0.0, hat_prev = 0.0;
  const int k_change = 2000;
  for (int k = 0; k < 2600; ++k) {
    if (k == k_change) {
      SmithParams q = p;
      q.K = 1.2 * p.K;
      q.t_d = p.t_d + 0.1;
      q.C0 = 1.1 * p.C0;
      EXPECT_TRUE(smith.set_parameters(q));
    }
    const double delta = smith.step(cmd(k), plant.gamma());
    plant.apply(delta);
    if (k > 500) {
      const double ds = std::abs(delta - delta_prev);
      const double dh = std::abs(smith.prediction() - hat_prev);
      if (k < k_change) {
        f.step_before = std::max(f.step_before, ds);
        f.hat_before = std::max(f.hat_before, dh);
      } else if (k < k_change + 100) {
        f.step_after = std::max(f.step_after, ds);
        f.hat_after = std::max(f.hat_after, dh);
      }
    }
    delta_prev = delta;
    hat_prev = smith.prediction();
  }
  f.d_final = smith.delay_samples();
  f.c0_final = smith.gain_in_use();
  return f;
}

TEST(Smith, ParameterChangeWithoutBump) {
  const BumpFigures f = run_parameter_change(unsaturated());
  EXPECT_EQ(f.d_final, 70);  // slewed to round(0.7/0.01)
  EXPECT_DOUBLE_EQ(f.c0_final, 1.1 * SmithParams{}.C0);
  EXPECT_LT(f.step_after, 3.0 * f.step_before);
  EXPECT_LT(f.hat_after, 3.0 * f.hat_before);
}

// The same check fails when the parameters are switched at once: it can detect a bump.
TEST(Smith, InstantParameterSwitchBumps) {
  SmithSettings s = unsaturated();
  s.gain_ramp_time = 0.0;
  s.delay_slew_rate = 0.0;
  const BumpFigures f = run_parameter_change(s);
  EXPECT_EQ(f.d_final, 70);
  EXPECT_GT(f.step_after, 3.0 * f.step_before);
  EXPECT_GT(f.hat_after, 3.0 * f.hat_before);
}

// Headings are measured in (-pi, pi]: flying through +-pi (e.g. straight down) the wrapped
// loop gives the same response as the unwrapped one, modulo 2 pi.
TEST(Smith, HeadingWrapAtPi) {
  const SmithParams p;
  SmithPredictor wrapped(unsaturated(), p);
  SmithPredictor plain(unsaturated(), p);
  DelayedIntegrator plant_w(p.K, 60, 2.8);
  DelayedIntegrator plant_p(p.K, 60, 2.8);
  const auto wrap = [](double a) { return std::remainder(a, 2.0 * M_PI); };
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double cmd = 2.8 + 0.6 * std::sin(0.8 * k * kTs);  // crosses pi and back
    plant_w.apply(wrapped.step(wrap(cmd), wrap(plant_w.gamma())));
    plant_p.apply(plain.step(cmd, plant_p.gamma()));
    worst = std::max(worst, std::abs(wrap(plant_w.gamma() - plant_p.gamma())));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(std::abs(plant_p.gamma()), 0.0);
}

TEST(Smith, RejectsBadInputAndParameters) {
  SmithSettings s;
  s.delta_rate_max = 1.0;
  SmithPredictor smith(s, SmithParams{});
  EXPECT_DOUBLE_EQ(smith.step(0.5, 0.0), -s.delta_rate_max * s.ts);  // rate limited, C0 < 0
  const double d = smith.step(std::nan(""), 0.0);
  EXPECT_TRUE(std::isfinite(d));
  EXPECT_EQ(smith.rejected_inputs(), 1u);
  EXPECT_LT(std::abs(d), s.delta_rate_max * s.ts + 1e-15);
  SmithParams bad;
  bad.t_d = 5.0;  // beyond t_d_max = 2 s
  EXPECT_FALSE(smith.set_parameters(bad));
  EXPECT_NE(bad.validate(s).find("t_d"), std::string::npos);
  bad = SmithParams{};
  bad.C0 = 0.83;  // wrong sign for K < 0
  EXPECT_FALSE(smith.set_parameters(bad));
  EXPECT_NE(bad.validate(s).find("C0"), std::string::npos);
  SmithSettings bs;
  bs.ts = 0.0;
  EXPECT_NE(bs.validate().find("ts"), std::string::npos);
}

TEST(Smith, OffsetIsInsideTheSaturationAndTheRateBound) {
  SmithSettings s;
  s.delta_max = 1.0;
  s.delta_rate_max = 3.0;
  SmithPredictor smith(s, SmithParams{});
  double prev = 0.0, largest = 0.0;
  for (int k = 0; k < 400; ++k) {
    // A command far away (saturates) and a dither of +-0.08 m on top.
    const double d = smith.step(3.0, 0.0, (k / 30) % 2 == 0 ? 0.08 : -0.08);
    EXPECT_LE(std::abs(d - prev), s.delta_rate_max * s.ts + 1e-15) << k;
    largest = std::max(largest, std::abs(d));
    prev = d;
  }
  EXPECT_LE(largest, s.delta_max);
  EXPECT_EQ(largest, s.delta_max);  // the limit is reached, not exceeded
}

TEST(Smith, ActingIncrementsAreTheDelayedInputs) {
  SmithSettings s;
  SmithParams p;
  p.t_d = 0.03;  // d = 3
  SmithPredictor smith(s, p);
  // apply() records inputs without the control law: 0.1, 0.2, 0.3, 0.4, 0.5 (newest).
  for (int i = 1; i <= 5; ++i) smith.apply(0.1 * i);
  const double kts = p.K * s.ts;
  // Over the last period the input of d = 3 periods before the newest acts: 0.2.
  EXPECT_NEAR(smith.acting_increments(1), kts * 0.2, 1e-15);
  // Over the last two: 0.2 + 0.1.
  EXPECT_NEAR(smith.acting_increments(2), kts * 0.3, 1e-15);
  // Steering to neutral with apply(0) is rate limited like any input.
  SmithSettings r;
  r.delta_rate_max = 1.0;
  SmithPredictor ramp(r, p);
  ramp.step(3.0, 0.0);
  EXPECT_NEAR(std::abs(ramp.apply(0.0)), 0.0, 1e-15);
  EXPECT_EQ(ramp.apply(5.0), r.delta_rate_max * r.ts);
}

}  // namespace
}  // namespace kite::tracking
