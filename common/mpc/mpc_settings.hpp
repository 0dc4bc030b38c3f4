// Settings of the path-following guidance (paper section 3, eq. 10) and its delay
// compensation (section 3.1). Plain struct with the paper's defaults (section 4) and a
// validate() naming the offending field. The configured keys (section `mpc` of
// config/default.yaml), with their units and ranges, are declared once in
// for_each_param() below; validate() checks the same ranges.
#pragma once

#include "model/kinematics.hpp"
#include "param/param.hpp"
#include "qp/ipm_settings.hpp"

#include <string>

namespace kite::mpc {

inline constexpr int kMaxHorizon = 128;     // capacity of the horizon arrays
inline constexpr int kMaxDelaySteps = 255;  // capacity of the delay predictor (2.55 s at 10 ms)

struct MpcSettings {
  double ts = 0.01;  // [s] sampling time Ts of f_d, of the horizon and of the reference path
  int horizon = 30;  // H, paper section 4

  // Cost weights of (10), paper section 4. Q, QH, S, SH diagonal on chi = (theta, phi)
  // deviations [rad]; R on u [rad]. The cost has no 1/2 factor, as in the paper.
  model::Vec2 q = model::Vec2(1.0, 2.0);  // [1/rad^2] Q = diag(1, 2)
  double qh_scale = 5.0;                  // [-] QH = qh_scale Q
  double r = 5e-3;                        // [1/rad^2] R
  double s_scale = 1e5;                   // [-] S = s_scale Q   (quadratic slack weight)
  double sh_scale = 1e5;                  // [-] SH = sh_scale QH
  model::Vec2 q_terminal() const { return qh_scale * q; }
  model::Vec2 s() const { return s_scale * q; }
  model::Vec2 s_terminal() const { return sh_scale * q_terminal(); }
  double s_linear = 0.0;  // [1/rad] optional linear slack weight (0 = paper: quadratic only)

  // Command limits (section 3.2): |gamma_cmd| <= l_m, |d gamma_cmd / dt| <= l_r.
  double l_m = 2.5;   // [rad], l_m < pi
  double l_r = 0.99;  // [rad/s], paper Fig. 5/6 value; normally set online via set_limits

  // Soft position bounds xi_min <= xi <= xi_max [rad] (section 3.2); the paper does not
  // give them. planner::PlannerSettings' theta_max, phi_min and phi_max must lie inside
  // them (checked across sections by the config, config/system_config.cpp). The elevation
  // floor is the exception: theta_min 0.2 here is above the planner's 0.1, and the shipped
  // paper path dips to 0.179 rad, so there the soft bound lifts the kite above the path.
  double theta_min = 0.2;  // [rad] elevation, keeps the kite off the ground
  double theta_max = 1.3;  // [rad]
  double phi_min = -1.4;   // [rad] azimuth
  double phi_max = 1.4;    // [rad]

  // Lobe-aware closest reference point search (see docs/mpc.md).
  int search_back = 25;          // [steps] window behind l_prev + elapsed
  int search_forward = 50;       // [steps] window ahead of l_prev + elapsed
  double relock_distance = 0.3;  // [rad] window minimum farther than this -> global search
  double heading_weight = 0.01;  // [rad^2/rad^2] heading mismatch penalty of the global search

  // Interior-point solver settings. The gap tolerance is tighter than the solver default:
  // with R = 5e-3 a complementarity of 1e-8 still moves u by ~1e-5 rad.
  // Warm start: consecutive guidance QPs are the previous one shifted by a stage, so the
  // solver starts from its own previous solution shifted by one stage (deterministic: the
  // state is only the solver's last solve; reset after a global re-localisation; a failed
  // warm start falls back to a cold start in the same call). Mean iterations in
  // guidance-bench 9.2 -> 5.7 (docs/qp-solver.md).
  // Cold start (first cycle, after a re-localisation): start multipliers init_dual = 0.01
  // instead of the solver's 1 (a smaller initial complementarity): guidance-bench
  // --cold-start mean iterations 9.3 -> 7.2, p99 14 -> 11, same tolerances.
  // Warm start on one complementarity level warm_mu = 1e-3 (rows active at the last
  // solution keep lam, inactive ones keep t, the other variable is warm_mu / it) with
  // floor 3e-3, instead of flooring t and lam at 1e-2: guidance-bench mean iterations
  // 5.70 -> 5.37, p99 11 -> 8. Then warm_mu = 1e-5 with the stall test warm_min_step =
  // 0.05: without the stall test, 1e-5 failed in the closed loop when a bound became
  // active (the attempt crept at steps of 1e-3 to its cap, then the cold restart: max
  // 28-34 iterations over kite-fly's 3 scenarios x 2 seeds); with it the attempt ends
  // after 1-3 iterations. kite-fly, 3 scenarios x 2 seeds, mean / p99 / max iterations:
  // warm_mu 1e-3 4.96 / 7 / 14, 1e-5 with the stall test 4.10 / 6 / 20 (31 of 180 000
  // solves above 15); guidance-bench 5.37 -> 4.10 (docs/qp-solver.md, "Fourth round"). Cold starts
  // on one complementarity level too (init_centred, init_slack 0.03): --cold-start mean
  // iterations 7.22 -> 6.46, p99 11 -> 9 (seeds 2, 3: 7.17 -> 6.39, 7.13 -> 6.40).
  qp::IpmSettings ipm = default_ipm();
  static qp::IpmSettings default_ipm() {
    qp::IpmSettings s;
    s.tol_gap = 1e-10;
    s.warm_start = true;
    s.init_dual = 0.01;
    s.warm_mu = 1e-5;
    s.warm_min_step = 0.05;
    s.warm_floor = 3e-3;
    s.init_centred = true;
    s.init_slack = 0.03;
    return s;
  }

  // Ablation switches.
  bool constrained = true;          // false: predecessor's unconstrained guidance (no bounds)
  bool delay_compensation = true;   // false: d = 0, the MPC starts from xi_k
  bool reference_residual = false;  // true: c_i = f_d(xi*_i, gamma*_i) - xi*_{i+1} in the QP

  // Empty when valid, else "<field> = <value>: must be <range>" (the declared ranges of
  // for_each_param, then the rules between fields and the fields that are not keys).
  std::string validate() const;
};

// The keys of section `mpc` (config/default.yaml): f(spec, field) per configured field.
// ts is timing.ts_s; l_r is set online (set_limits); the other fields keep their defaults.
template <class F>
void for_each_param(MpcSettings& s, F&& f) {
  constexpr double kPi = 3.14159265358979323846;
  f(param::closed("horizon", 1, kMaxHorizon, "steps"), s.horizon);
  f(param::positive("q_diag", "1/rad^2"), s.q);
  f(param::positive("qh_scale"), s.qh_scale);
  f(param::positive("r", "1/rad^2"), s.r);
  f(param::positive("s_scale"), s.s_scale);
  f(param::positive("sh_scale"), s.sh_scale);
  f(param::open("lm_rad", 0.0, kPi, "rad"), s.l_m);
  f(param::closed_open("theta_min_rad", 0.0, kPi / 2, "rad"), s.theta_min);
  f(param::closed_open("theta_max_rad", 0.0, kPi / 2, "rad"), s.theta_max);
  f(param::closed("phi_min_rad", -kPi, kPi, "rad"), s.phi_min);
  f(param::closed("phi_max_rad", -kPi, kPi, "rad"), s.phi_max);
  f(param::closed("ipm_max_iterations", 1, 1000), s.ipm.max_iterations);
  f(param::open("ipm_tol_gap", 0.0, 1.0), s.ipm.tol_gap);
  f(param::flag("ipm_warm_start"), s.ipm.warm_start);
}

}  // namespace kite::mpc
