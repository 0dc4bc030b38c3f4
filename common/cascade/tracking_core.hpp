// Tracking core (service `tracking_loop`): Smith predictor (paper eq. 5) from the heading
// command to the steering delta, with one ladder of graded, bumpless fallbacks, every cycle.
//
// step(now, state, command): `now_ns` is the clock of this cycle (the state's stamp, or
// while the state is silent a measurement stamp or the watchdog's synthetic stamp, see
// tracking_watchdog.hpp); `state` the latest kite/state (nullptr: none yet), `command` the
// latest heading command (nullptr: none yet). Everything is measured from stamps, never the
// wall clock.
//
// Input trust: a kite/state with a non-finite or out-of-range field or stamped after `now`
// is rejected and counted (TrackingCounters); a state with ESTIMATE_INITIALIZING or
// ESTIMATE_INVALID is not usable (not counted). A heading command that is not valid, has a
// non-finite plan sample or is stamped more than command_future_s after `now` is treated as
// missing (the guidance fallback) and counted. A rejected sample never freezes the stream:
// the next good one is used in the same cycle it arrives.
//
// The ladder (a = now - stamp of the latest usable state; CascadeSettings):
//  - a = 0 (the state of this very stamp): NORMAL on the state.
//  - 0 < a <= state_bridge_s: NORMAL, bridged: the heading of the last usable state carried to
//    now with the Smith predictor's own model and the inputs actually applied
//    (SmithPredictor::acting_increment, eq. 3a discrete) plus the turn of gravity fitted
//    online (c_g cos(theta) sin(gamma), CascadeSettings::gravity_turn_tau_s), (theta, phi)
//    with f_d (eq. 3b, 3c);
//    counted in `bridged`.
//  - a <= state_fault_s: FALLBACK on the same prediction (counted in `predicted_fallback`):
//    the last plan sample by sample, then the safe heading (the zenith) at safe_heading_rate.
//  - beyond (or no usable state ever): FAULT (STARTING while the first state converges, its
//    stamp not older than state_timeout_s):
//    delta ramps to neutral at the rate bound.
//  - guidance silent (command missing, older than guidance_timeout_s or invalid): FALLBACK,
//    the last plan sample by sample, then the safe heading.
// Bumpless: the Smith predictor is never reset (its buffer always holds the applied inputs,
// dither included); every delta passes its saturation (l_m = delta_max) and rate bound;
// when a real state returns after a bridged/predicted cycle, the difference between the
// prediction and the state is blended out linearly over resume_blend_s.
// Ground protection (priority over the command, NORMAL and FALLBACK alike): when
// predicted_lowest_elevation() of the state steered on falls below min_elevation_rad, the
// heading command is replaced by one towards the zenith (at most 2 rad from the Smith
// prediction, so the predictor's wrapped error never points the long way), in the direction
// latched when the rule engages (the short way from the heading the turn begins with), until
// the prediction is back above min_elevation_rad + ground_release_rad (counted).
// The identification dither (excitation) is added inside the Smith limit, on real or bridged
// state only.
// set_limits (C0), set_params (K, t_d) take effect without a bump (SmithPredictor).
// Allocation-free, noexcept.
#pragma once

#include "cascade/cascade_settings.hpp"
#include "cascade/messages.hpp"
#include "tracking/hold_plan.hpp"
#include "tracking/smith_predictor.hpp"

#include <string>

namespace kite::cascade {

// Cycles per rung of the ladder and rejected inputs by reason (monotonic counters).
struct TrackingCounters {
  std::uint64_t bridged = 0;             // NORMAL cycles on a predicted state
  std::uint64_t predicted_fallback = 0;  // FALLBACK cycles on a predicted state
  std::uint64_t fault = 0;               // FAULT cycles (no usable state for state_fault_s)
  std::uint64_t resumed = 0;             // real state back after a predicted cycle
  std::uint64_t state_nonfinite = 0;     // kite/state rejected: a non-finite field
  std::uint64_t state_range = 0;         // kite/state rejected: a field out of range
  std::uint64_t state_future = 0;        // kite/state rejected: stamped after now
  std::uint64_t command_invalid = 0;     // heading command with valid = false or no plan
  std::uint64_t command_nonfinite = 0;   // heading command with a non-finite plan sample
  std::uint64_t command_future = 0;      // heading command stamped > command_future_s ahead
  std::uint64_t ground_protect = 0;      // cycles steered to the zenith by ground protection
  std::uint64_t rejected() const {
    return state_nonfinite + state_range + state_future + command_nonfinite + command_future;
  }
};

// The state the core steers on this cycle (the last usable one carried to now).
struct PredictedState {
  std::uint64_t stamp_ns = 0;  // [ns]
  double theta = 0.0;          // [rad]
  double phi = 0.0;            // [rad]
  double gamma = 0.0;          // [rad] heading, the Smith predictor's gamma_measured input
  double age_s = 0.0;          // [s] since the last usable state
};

// Ground protection (CascadeSettings::min_elevation_rad): the lowest elevation [rad] the kite
// reaches from elevation `theta` with heading `gamma` now (0 = towards the zenith) when the
// turn towards the zenith begins after `wait` [s] with the heading `gamma_start` and goes on
// at the turn rate `w_up` [rad/s] (eq. 3b: theta_dot = (v/r) cos gamma, v/r [rad/s]; sink(g)
// = max(0, -cos g), the heading taken linear over the wait):
//   theta - (v/r) [wait (sink(gamma) + sink(gamma_start))/2 + (1 - sin|gamma_start|)/w_up],
// the last term only for |gamma_start| > pi/2. The core waits t_d (the inputs already sent,
// whose effect the Smith predictor's sum gives, eq. 5) plus the actuator's ramp to the full
// turn up at smith.delta_rate_max, during which the last input goes on acting.
double predicted_lowest_elevation(double theta, double gamma, double gamma_start, double v_over_r,
                                  double wait, double w_up) noexcept;

// "NORMAL", "FALLBACK", "FAULT", "STARTING" (SteeringCommandMsg::mode).
const char* steering_mode_name(std::uint8_t mode) noexcept;

class TrackingCore {
 public:
  TrackingCore(const tracking::SmithSettings& smith, const CascadeSettings& cascade);

  // Rejected (returns the reason, nothing changes) when the values are invalid.
  std::string set_limits(const TrackingLimitsMsg& limits);
  std::string set_params(const ModelParametersMsg& params);

  const SteeringCommandMsg& step(std::uint64_t now_ns, const KiteStateMsg* state,
                                 const HeadingCommandMsg* command) noexcept;

  const SteeringCommandMsg& output() const noexcept { return out_; }
  const tracking::SmithPredictor& smith() const noexcept { return smith_; }
  const TrackingCounters& counters() const noexcept { return counters_; }
  const PredictedState& predicted() const noexcept { return pred_; }
  double gravity_turn() const noexcept { return c_gravity_; }  // [rad/s] fitted c_g
  bool ground_protecting() const noexcept { return ground_protecting_; }

  // The hold plan of the steering just output (steering/hold_plan): from the heading steered
  // on this cycle, the predictor's pending inputs and the fitted gravity turn at the
  // predicted elevation, to the safe heading (tracking/hold_plan.hpp). False (no plan) before
  // the first usable state. Call after step(); allocation-free.
  bool hold_plan(tracking::HoldPlan* out) const noexcept;

 private:
  bool accept_state(std::uint64_t now_ns, const KiteStateMsg& s, bool count) noexcept;
  bool accept_command(std::uint64_t now_ns, const HeadingCommandMsg& c) noexcept;
  void propagate(PredictedState* p, std::uint64_t to_ns) const noexcept;

  CascadeSettings cascade_;
  tracking::SmithSettings smith_settings_;
  tracking::SmithPredictor smith_;
  tracking::SmithParams params_;
  TrackingCounters counters_;
  bool have_anchor_ = false;            // a usable state seen
  std::uint64_t anchor_stamp_ = 0;      // [ns] its stamp
  double anchor_v_ = 0.0;               // [m/s] its v_theta_phi (f_d)
  double anchor_r_ = 0.0;               // [m] its line length (f_d)
  double anchor_gamma_ = 0.0;           // [rad] its heading (gravity fit)
  double anchor_theta_ = 0.0;           // [rad] its elevation (gravity fit)
  std::uint64_t seen_state_stamp_ = 0;  // the latest state sample (a rejection counted once)
  std::uint64_t seen_state_seq_ = 0;
  bool seen_state_ = false;
  std::uint64_t seen_cmd_stamp_ = 0;  // the latest command judged
  bool seen_cmd_ = false;
  HeadingCommandMsg good_cmd_;  // the latest command that passed the checks
  bool have_good_cmd_ = false;
  PredictedState pred_;           // the state steered on (prediction, no blend)
  bool predicting_ = false;       // the previous cycle ran on a predicted state
  double sxx_ = 0.0, sxy_ = 0.0;  // EW sums of the gravity-turn fit (x = cos th sin g)
  double c_gravity_ = 0.0;        // [rad/s] fitted c_g >= 0
  double blend_ = 0.0;            // [rad] prediction - state, decaying to 0
  double blend_step_ = 0.0;       // [rad] per cycle
  double gamma_fallback_ = 0.0;   // heading command of the safe fallback while turning
  bool fallback_turning_ = false;
  bool params_identified_ = false;  // the last set_params carried an accepted identification
  bool ground_protecting_ = false;  // the ground protection steers (hysteresis state)
  double ground_turn_dir_ = 1.0;    // its latched turn direction (+1: gamma increasing)
  double last_gamma_cmd_ = 0.0;     // [rad] heading tracked in the previous cycle
  double gamma_used_ = 0.0;         // [rad] heading steered on in the last step (with the blend)
  SteeringCommandMsg out_;
};

}  // namespace kite::cascade
