// Settings of the cascade glue (common/cascade): what the cores need beyond the settings of
// the algorithms they wrap (estimation, planner, robust, mpc, tracking). Bound from the
// `cascade:` section of the system config (config/default.yaml).
#pragma once

#include "model/kinematics.hpp"

#include <cstdint>
#include <string>

namespace kite::cascade {

// How the planner chooses the Smith-predictor gain C0 (paper section 4 / issue 4).
enum class C0Policy : std::uint8_t {
  kRobustStabilityMax,  // C0 = c0_margin x the largest C0 with robust stability, then l_r max of
                        // (9)
  kMaximiseLr           // the C0 (robustly stable) that maximises l_r of (9)
};

struct CascadeSettings {
  double ts = 0.01;  // [s] control period T_s

  // Model parameters used before the first accepted identification (eq. 3). K and t_d: the
  // typical values of this kite (docs/kite-model.md: K_eff ~ -2.36, t_d_eff 0.46..0.61 s,
  // an eq. (3a) fit sees t_d about 0.1 s longer); v: the mean tangential speed; r: the line
  // length at the start of the paper scenario.
  model::ModelParams initial{-2.3, 0.55, 32.0, 124.0};

  // Cautious start (docs/planner.md "Cautious start"): until the first identification is
  // accepted (ModelParametersMsg::valid false), the model is not trusted: the planner's
  // robust analysis (section 2.2, appendix A) covers the whole plausible range
  // K in [plausible_K_min, plausible_K_max], t_d in [plausible_t_d_min, plausible_t_d_max]
  // (cautious_model(): the nominal model is the middle of each range, dK_rel and dtd_rel its
  // half-widths relative to it), instead of robust.dk_rel/dtd_rel around `initial`; the
  // initial parameters of the cascade (the Smith predictor, the MPC, the path) take that
  // nominal K, t_d (start_parameters(); v, r stay `initial`). The path is planned for the
  // l_r that results. Off by default: over the shipped range l_r of (9) is about 0.3 rad/s
  // and the planner finds no eight within the bounds for it (docs/planner.md). Under the
  // cautious start the ground protection assumes the weakest gain of the range.
  // The range covers the kite over the wind envelope (docs/kite-model.md: K_eff -0.4..-5.6
  // rad/(s m) from 6 to 20 m/s; fitted t_d 0.45..0.85 s from 100 to 300 m of line).
  bool cautious_start = false;
  double plausible_K_min = -5.0;    // [rad/(s m)] same sign as plausible_K_max
  double plausible_K_max = -1.0;    // [rad/(s m)]
  double plausible_t_d_min = 0.4;   // [s]
  double plausible_t_d_max = 0.85;  // [s]

  // Planner: C0 and l_r (section 2.2).
  C0Policy c0_policy = C0Policy::kRobustStabilityMax;
  // The pure robust-stability maximum leaves no room for l_r in (9) (|W_m T0| -> 1 makes the
  // RHS of (9) reach 1 at any l_r), so C0 is this fraction of it (documented margin).
  double c0_margin = 0.5;  // [-] in (0, 1]
  double l_r_max = 3.0;    // [rad/s] cap on l_r (the bound of (9) grows without limit for tiny t_d)
  double l_r_min = 0.2;  // [rad/s] below this the limits are flagged invalid and the old ones kept
  // The reference path is planned for path_rate_fraction x l_r, so that the MPC keeps room
  // in the rate bound to correct deviations.
  double path_rate_fraction = 0.8;  // [-] in (0, 1]
  // Azimuth width of the eight [rad]: omega* is chosen per update so that the path has this
  // width for the identified v/r (planner::omega_for_width), then capped by the rate bound
  // (the path grows when l_r is small). 0: planner.omega as configured.
  double path_width_rad = 1.2;
  // A planned path that reaches below planner.theta_min is lifted (theta_c raised) so that
  // its lowest point is this much above planner.theta_min, when it fits under theta_max
  // (PlannerCore); before, such a path was refused (the planner kept the old one, or at start
  // had none: a short line or a cautious start's small l_r).
  double path_lift_margin_rad = 0.05;  // [rad] in [0, 0.5]
  bool rate_bound = true;  // false (ablation): l_r = 1e3 rad/s in the MPC, path rate unbounded
  bool adapt = true;       // false (ablation): parameters frozen at `initial`
  // Identified parameters accepted by the planner only within these bounds (else ignored).
  double min_quality = 0.0;  // [-]

  // Tracking-loop fallbacks: one ladder, measured from message stamps (TrackingCore header,
  // services/tracking_loop/README.md). Age a = now - stamp of the latest usable kite/state:
  //   a = 0 (the state of this stamp)       NORMAL, on the state;
  //   0 < a <= state_bridge_s               NORMAL, bridged: the state propagated with the
  //                                         control model and the commands sent (counted);
  //   state_bridge_s  < a <= state_fault_s  FALLBACK on the prediction: the last plan, then
  //                                         the safe heading (zenith);
  //   a > state_fault_s                     FAULT: delta ramps to neutral at the rate bound.
  // Heading command older than guidance_timeout_s, future-stamped or non-finite -> FALLBACK:
  // its plan sample by sample, then the safe heading.
  double guidance_timeout_s = 0.015;  // [s] > 1 period: one missing sample is detected
  double state_timeout_s = 0.015;     // [s] before the first usable state: a converging
                                      // state older than this is FAULT, not STARTING
  double state_bridge_s = 0.1;        // [s] missing state bridged by prediction in NORMAL
  double state_fault_s = 3.0;         // [s] missing state steered on the prediction until
  double resume_blend_s = 0.2;        // [s] prediction error blended out when state returns
  // The prediction adds the turn of gravity that eq. (3a) leaves out, gamma_dot += c_g
  // cos(theta) sin(gamma) (towards the ground; KPS3's turn-rate law), c_g >= 0 fitted online
  // to the heading residual of consecutive states with this forgetting time. 0: off.
  double gravity_turn_tau_s = 2.0;  // [s]
  double command_future_s = 0.05;   // [s] heading command stamped later than now by more: invalid
  double safe_heading_rad = 0.0;    // [rad] heading of the safe fallback (0 = zenith)
  // Ground protection (docs/mpc.md "Ground protection"), a rule of the tracking loop with
  // priority over path following: every cycle with a usable state (NORMAL and FALLBACK) it
  // predicts the lowest elevation the kite reaches if it starts turning towards the zenith
  // now: theta - (v/r) [max(0, -cos gamma) t_d + (1 - sin|gamma|)/w_up] (the second term for
  // |gamma| > pi/2 only; eq. 3b with the dead time t_d of eq. 3a, then a turn at w_up =
  // ground_turn_authority x |K| x delta_max). Below min_elevation_rad it steers towards the
  // zenith the short way (counted in TrackingCounters::ground_protect) until the prediction
  // is back above min_elevation_rad + ground_release_rad. The MPC's soft bound
  // (mpc.theta_min_rad) and the planner's path bound (planner.theta_min) lie above it
  // (SystemConfig cross-check). 0 disables the rule.
  double min_elevation_rad = 0.1;      // [rad]
  double ground_release_rad = 0.05;    // [rad] hysteresis of the release
  double ground_turn_authority = 0.5;  // [-] in (0, 1]: part of |K| delta_max assumed for w_up
  double safe_heading_rate = 0.5;      // [rad/s] rate at which the fallback turns to it
  // Stamp gate of the tracking loop's clock (TrackingWatchdog): a kite/state or
  // kite/measurement stamped more than stamp_future_s ahead of the clock (the last step's
  // stamp plus the wall time since) is rejected; stamp_resync_samples consecutive samples
  // that agree with each other (a real jump: the sender restarted, the simulator runs
  // faster than real time) are taken as a new epoch.
  double stamp_future_s = 0.5;   // [s]
  int stamp_resync_samples = 5;  // [-]

  // Identification excitation (not in the paper): a pseudo-random binary steering dither
  // +-excitation_m, switching on a excitation_bit_s grid, a pure function of the measurement
  // stamp (deterministic, the same in every process). A well-tracked eight is steered so
  // smoothly that the delay of (3a) is not identifiable (flat residual over the delays);
  // the dither makes it so (docs/results.md). It is added inside the Smith predictor's
  // saturation and rate bound (|delta| <= l_m, the predictor knows the input applied). 0
  // disables it.
  double excitation_m = 0.08;     // [m]
  double excitation_bit_s = 0.3;  // [s]

  std::string validate() const;  // empty when fine, else names the field and its range
};

const char* to_string(C0Policy p);

// The nominal model and its relative uncertainty of the cautious start (CascadeSettings).
struct CautiousModel {
  double K = 0.0;          // [rad/(s m)] middle of [plausible_K_min, plausible_K_max]
  double t_d = 0.0;        // [s] middle of [plausible_t_d_min, plausible_t_d_max]
  double dK_rel = 0.0;     // [-] half-width / |K|, < 1
  double dtd_rel = 0.0;    // [-] half-width / t_d, < 1
  double K_weakest = 0.0;  // [rad/(s m)] the end of the K range nearest to 0
};
CautiousModel cautious_model(const CascadeSettings& s) noexcept;

// The parameters of the cascade before the first accepted identification: `initial`, with
// K, t_d of cautious_model() when cautious_start.
model::ModelParams start_parameters(const CascadeSettings& s) noexcept;

// The excitation dither [m] at a stamp (see CascadeSettings::excitation_m).
double excitation(const CascadeSettings& s, std::uint64_t stamp_ns) noexcept;

}  // namespace kite::cascade
