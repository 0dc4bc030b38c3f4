// Hold plan: the steering the actuator follows when the tracking loop's commands stop
// (topic steering/hold_plan, idl/hold_plan.idl; the actuator's side: sim/command_hold.hpp,
// docs/hardware-link.md).
//
// Computed after each SmithPredictor::step from what the tracking loop knows then: the
// heading now, the inputs already sent but not yet acting (the predictor's delay buffer,
// SmithPredictor::applied_increment), K, the delay d = round(t_d / Ts), l_m (delta_max) and
// the rate bound (delta_rate_max) of the predictor's settings. It simulates forward, at Ts,
// the Smith predictor (eq. 5) steering to the safe heading on the control model
//   gamma_{k+1} = gamma_k + K Ts delta_{k-d} + g_c sin(gamma_k) Ts          (eq. 3a discrete)
// where g_c = c_g cos(theta) is the turn of gravity the tracking core fits online (0: eq.
// 3a alone): gamma_hat = gamma + the pending increments, delta = sat(C0 wrap(gamma_safe -
// gamma_hat)) within |delta| <= l_m and the rate bound, the gain C0 in use. The plan is one
// point every kHoldPlanPeriodS from the command's stamp; point 0 is the command just sent.
// On the model, the heading reaches the safe heading within the plan from any start
// (saturated turn at |K| l_m, then the nominal loop, time constant 1/(K C0)) and the last
// point holds it (delta -> 0 at the zenith, where sin(gamma) = 0).
//
// Pure, deterministic, allocation-free, noexcept.
#pragma once

#include "tracking/smith_predictor.hpp"

#include <array>

namespace kite::tracking {

// 80 points at 50 ms: 3.95 s, the turn from the opposite heading to the zenith on the model
// (saturated ~1 s, settling ~2 s, delay ~0.6 s) with margin. <= the HoldPlan.delta bound.
inline constexpr int kHoldPlanPoints = 80;
inline constexpr double kHoldPlanPeriodS = 0.05;  // [s] between two points
// Largest delay d [samples] the plan simulates (the ring of pending inputs).
inline constexpr int kHoldPlanMaxDelay = 1000;

struct HoldPlanStart {
  double gamma = 0.0;         // [rad] heading now (the state steered on this cycle)
  double gravity_turn = 0.0;  // [rad/s] g_c = c_g cos(theta) of the model; 0: eq. 3a alone
  double safe_heading = 0.0;  // [rad] the safe heading (CascadeSettings::safe_heading_rad)
};

struct HoldPlan {
  int points = 0;  // [-] 0: no plan (bad input, delay beyond kHoldPlanMaxDelay)
  double period_s = kHoldPlanPeriodS;
  std::array<double, kHoldPlanPoints> delta{};  // [m] at i * period_s from the command's stamp
  double gamma_start = 0.0;                     // [rad] HoldPlanStart::gamma
  double gamma_end = 0.0;                       // [rad] model heading at the last point
};

// Fills *out from the predictor's state after its step of this cycle. Returns false (and
// out->points = 0) on a non-finite input or a delay the plan cannot hold.
bool compute_hold_plan(const SmithPredictor& smith, const HoldPlanStart& start,
                       HoldPlan* out) noexcept;

}  // namespace kite::tracking
