// Smith predictor of the heading tracking loop: paper eq. (4)-(6), discrete at Ts.
//
// Inputs per step:  gamma_cmd [rad] from the guidance, gamma [rad] measured/estimated heading.
// Output per step:  delta [m], steering input (line length difference), saturated.
// Parameters:       K [rad/(s m)] and t_d [s] of G = K/s e^{-s t_d} (4), C0 [m/rad].
//
// Law (5) written as in section 2.2:
//   gamma_hat_k = gamma_k + G0 (1 - e^{-s t_d}) delta = gamma_k + sum_{i=1..d} inc_{k-i},
//   delta_k     = sat(C0 wrap_pi(gamma_cmd_k - gamma_hat_k)),
// with d = round(t_d/Ts) and inc_j = K Ts delta_j the heading increment the discrete
// (forward-Euler) integrator G0 predicts for the input applied at step j.
//
// Discrete nominal loop. On the plant gamma_{k+1} = gamma_k + K Ts delta_{k-d}:
//   gamma_hat_{k+1} = gamma_hat_k + K Ts delta_k   and   gamma_{k+d} = gamma_hat_k,
// so gamma_hat follows the delay-free Euler loop z_{k+1} = (1 - K C0 Ts) z_k + K C0 Ts gamma_cmd_k
// and gamma_k = z_{k-d}: the discrete counterpart of T = T0 e^{-s t_d} (6).
//
// Anti-windup. The buffer stores the increment of the applied (saturated, rate-limited) delta,
// so gamma_hat is the model's prediction for the input the plant actually receives. The only
// dynamic element of the controller is this internal model; driven by the true input it cannot
// wind up, and after a saturation the loop resumes as the nominal loop from the actual state
// (gamma_{k+d} = gamma_hat_k still holds on the nominal plant). C0 itself is static.
//
// Parameter changes without a bump (set_parameters, any cycle):
//  - K: the buffer keeps increments K_j Ts delta_j computed with the K valid when delta_j was
//    applied, so gamma_hat is continuous when K changes; only new inputs use the new K.
//    (Storing raw delta and multiplying by the new K would make gamma_hat jump by
//    (K_new/K_old - 1) times the pending increment.)
//  - t_d: the delay in use d_eff [samples, real] moves towards round(t_d/Ts) at
//    delay_slew_rate [s of delay per s]; the prediction sums the floor(d_eff) newest increments
//    plus the fraction d_eff - floor(d_eff) of the next older one, so it changes by at most
//    delay_slew_rate |K| Ts delta_max per step instead of jumping by the whole
//    extra/dropped window (a 0.1 s change adds about 0.06 rad at once otherwise).
//    The buffer keeps t_d_max of history, so a longer window is always available.
//  - C0: delta = C0 e is static, so a gain step would step delta by (C0_new - C0_old) e, and
//    e is not small when tracking a fast command (|S0| e.g. 0.3 at 0.5 rad/s). The gain in use
//    therefore ramps linearly to the new C0 over gain_ramp_time (0 = at once).
//
// step() allocates nothing and never throws. Non-finite inputs are rejected (counted): delta
// then moves towards neutral (0) within the rate limit, and the buffer records it.
#pragma once

#include "param/param.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace kite::tracking {

struct SmithSettings {
  double ts = 0.01;              // [s] step period Ts
  double t_d_max = 2.0;          // [s] largest dead time accepted; sets the buffer capacity
  double delta_max = 0.5;        // [m] |delta| <= delta_max
  double delta_rate_max = 0.0;   // [m/s] |delta_k - delta_{k-1}| <= delta_rate_max Ts; 0 = off
  double gain_ramp_time = 0.5;   // [s] time over which a new C0 is ramped in; 0 = at once
  double delay_slew_rate = 0.2;  // [s/s] rate at which the delay in use follows t_d; 0 = at once
  // Empty when fine, else names the field and its range (the declared ranges of
  // for_each_param, then ts and the buffer bound t_d_max <= 1e5 ts).
  std::string validate() const;
};

// The keys of section `smith` (config/default.yaml); ts is timing.ts_s.
template <class F>
void for_each_param(SmithSettings& s, F&& f) {
  f(param::positive("t_d_max", "s"), s.t_d_max);
  f(param::positive("delta_max", "m"), s.delta_max);
  f(param::non_negative("delta_rate_max", "m/s"), s.delta_rate_max);
  f(param::closed("gain_ramp_time", 0.0, 600.0, "s"), s.gain_ramp_time);
  f(param::non_negative("delay_slew_rate", "s/s"), s.delay_slew_rate);
}

struct SmithParams {
  double K = -2.0;    // [rad/(s m)]
  double t_d = 0.6;   // [s]
  double C0 = -0.83;  // [m/rad], C0 K > 0
  // Against settings (t_d <= t_d_max); empty when fine.
  std::string validate(const SmithSettings& s) const;
};

class SmithPredictor {
 public:
  // Allocates the ring buffer (capacity round(t_d_max/Ts) + 1). Settings must validate;
  // a violation is a bug of the caller (checked with assert in debug builds) and falls
  // back to defaults.
  SmithPredictor(const SmithSettings& settings, const SmithParams& params);

  // New K, t_d, C0 from the identification/robust analysis. Rejected (returns false, nothing
  // changes) when invalid. Allocation-free.
  bool set_parameters(const SmithParams& params) noexcept;

  // One cycle: delta [m] to apply now. `offset` [m] (the identification dither) is added
  // before the saturation and the rate bound, so |delta| <= delta_max always and the
  // buffer holds the input actually applied.
  double step(double gamma_cmd, double gamma_measured, double offset = 0.0) noexcept;

  // One cycle without the control law: delta_raw limited (saturation, rate bound) and
  // recorded as applied; e.g. 0 ramps the steering to neutral at the rate bound.
  double apply(double delta_raw) noexcept;

  // Heading change [rad] of the model plant (eq. 3a discrete: gamma_{k+1} = gamma_k +
  // K Ts delta_{k-d}) over the last n periods up to now, from the recorded inputs: the sum of
  // the increments of ages d_eff .. d_eff + n - 1 (age 0: the input of the previous cycle; a
  // fractional d_eff splits each between two inputs, as in the prediction). Call before this
  // cycle's step(): it carries the heading of a state n periods old to now with the
  // predictor's own model (TrackingCore bridges missing states so). Ages beyond the buffer
  // (t_d_max) count as 0.
  double acting_increments(int n) const noexcept;
  // The one of those increments acting over the period `periods_ago` periods before the
  // current one (0: from the previous cycle to now); acting_increments(n) is their sum over
  // periods_ago = 0 .. n-1.
  double acting_increment(int periods_ago) const noexcept;

  // Heading increment [rad] K_j Ts delta_j of the input applied `age` steps ago (0: the last
  // step's input), as recorded; 0 beyond the buffer (t_d_max). After a step, ages
  // 0 .. delay_samples() - 1 are the inputs sent but not yet acting on the model plant
  // (the hold plan, hold_plan.hpp, starts from them).
  double applied_increment(int age) const noexcept;

  // Clears the input history (plant at rest, delta = 0).
  void reset() noexcept;

  double prediction() const noexcept { return gamma_hat_; }   // [rad] gamma_hat of last step
  double last_delta() const noexcept { return delta_prev_; }  // [m]
  double delay_in_use() const noexcept { return d_; }         // d_eff [samples]
  int delay_samples() const noexcept { return static_cast<int>(std::lround(d_)); }
  int target_delay_samples() const noexcept { return d_target_; }
  std::uint64_t saturated_steps() const noexcept { return saturated_; }
  std::uint64_t rejected_inputs() const noexcept { return rejected_; }
  const SmithParams& parameters() const noexcept { return params_; }
  const SmithSettings& settings() const noexcept { return settings_; }
  double gain_in_use() const noexcept { return c0_; }  // [m/rad] C0 while ramping

 private:
  double limit(double delta_raw) noexcept;
  void push(double delta) noexcept;

  SmithSettings settings_;
  SmithParams params_;
  std::vector<double> inc_;  // ring of K_j Ts delta_j [rad], newest at head_
  int head_ = 0;
  double d_ = 0.0;  // d_eff [samples]
  int d_target_ = 0;
  double d_step_ = 0.0;   // [samples] largest change of d_eff per step
  double c0_ = 0.0;       // gain in use, ramps to params_.C0
  double c0_step_ = 0.0;  // [m/rad] largest gain change per step while ramping
  double delta_prev_ = 0.0;
  double gamma_hat_ = 0.0;
  std::uint64_t saturated_ = 0;
  std::uint64_t rejected_ = 0;
};

}  // namespace kite::tracking
