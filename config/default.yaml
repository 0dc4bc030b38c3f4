# Configuration of the ground station, with the paper's values (Wood, Hesse, Smith 2017).
# Keys name their unit (_s seconds, _rad radians, _rel relative); keys without a suffix are
# dimensionless weights or counts, explained beside them.
# Every key is validated at start-up; an unknown key or a value out of range stops the
# process with exit code 2 before any DDS entity exists. Override with --set a.b=value.

timing:
  ts_s: 0.01          # T_s, control period (section 4)

mpc:                  # path-following MPC, eq. (10), section 4
  horizon: 30         # H [steps], 1..128
  q_diag: [1, 2]      # Q = diag(1, 2) on (theta, phi) deviations
  qh_scale: 5         # Q_H = 5 Q
  r: 5.0e-3           # R
  s_scale: 1.0e5      # S = 1e5 Q, soft state-bound slack
  sh_scale: 1.0e5     # S_H = 1e5 Q_H
  lm_rad: 2.5         # l_m, |gamma_cmd| <= l_m
  # Soft bounds of the line angles; the paper does not give them.
  theta_min_rad: 0.2
  theta_max_rad: 1.3
  phi_min_rad: -1.4
  phi_max_rad: 1.4

robust:               # tracking limits of the Smith predictor, section 2.2 and appendix A
  dk_rel: 0.2         # delta K = 0.2 K
  dtd_rel: 0.2        # delta t_d = 0.2 t_d
  be_rad: 0.8         # b_e, largest shifted tracking error; l_m is mpc.lm_rad
  # C0 and l_r are computed online from the identified K and t_d (section 4).

# --- The cores' own settings, key = field name of the settings struct (common/*/...). ---
# The control period is timing.ts_s and l_m is mpc.lm_rad for every core (one key each).
# The simulator (kite::sim::SimSettings) is configured by the `sim:` section of a scenario
# file (config/scenarios/*.yaml, merged over this file with --scenario/--overlay); omitted
# keys keep the defaults of common/sim/sim_settings.hpp.

estimator:            # common/estimation/state_estimator.hpp, docs/estimation.md
  sigma_theta: 0.002  # [rad] measurement noise incl. quantisation
  sigma_phi: 0.002    # [rad]
  sigma_r: 0.05       # [m]
  use_turn_model: true

identifier:           # common/estimation/identifier.hpp: K, t_d of eq. (3a) twice per cycle
  delay_min: 0.1      # [s] candidate delays
  delay_max: 1.2      # [s]
  window_max_s: 40.0  # [s]
  min_r2: 0.8         # [-] fit rejected below
  max_sharpness: 0.5  # [-]

planner:              # common/planner/figure_eight.hpp, section 2.1 (omega set per update
  theta_c: 0.5        #   from cascade.path_width_rad) [rad] elevation of the crossing point
  phi_c: 0.0          # [rad] symmetry axis (the wind direction)
  harmonic3: 0.0      # [-] b3 shape of gamma*
  theta_min: 0.1      # [rad] the path must stay within these
  theta_max: 1.3
  phi_min: -1.2
  phi_max: 1.2
  max_points: 4096    # [-] N <= 4096 (idl/reference_path.idl)

smith:                # common/tracking/smith_predictor.hpp, eq. (5)
  t_d_max: 2.0        # [s] >= identifier.delay_max
  delta_max: 1.0      # [m] the actuator's saturation (sim.actuator.max_delta_m)
  delta_rate_max: 3.0 # [m/s] the actuator's motor rate (sim.actuator.max_rate_mps)
  gain_ramp_time: 0.5 # [s] a new C0 is ramped in
  delay_slew_rate: 0.2  # [s/s] a new t_d is slewed in

cascade:              # common/cascade/cascade_settings.hpp
  initial:            # eq. (3) parameters until the first identification (docs/results.md)
    K: -2.3           # [rad/(s m)] typical K_eff of the kite
    t_d: 0.6          # [s] typical fitted delay
    v: 32.0           # [m/s] typical v_theta_phi
    r: 124.0          # [m] line length at the start of the paper scenario
  c0_policy: robust_stability_max  # or maximise_lr
  c0_margin: 0.5      # [-] C0 = 0.5 x the largest robustly stable C0 (the maximum leaves l_r = 0)
  l_r_max: 3.0        # [rad/s]
  l_r_min: 0.2        # [rad/s]
  path_rate_fraction: 0.8  # [-] the path turns at <= 0.8 l_r: room for the MPC to correct
  path_width_rad: 1.2 # [rad] azimuth width of the eight (0: planner.omega)
  rate_bound: true    # false: ablation without the l_r bound
  adapt: true         # false: ablation with frozen parameters
  guidance_timeout_s: 0.015  # [s] heading command older -> FALLBACK (last plan, then zenith)
  state_timeout_s: 0.015     # [s] state older -> FAULT (neutral steering)
  safe_heading_rad: 0.0      # [rad] towards the zenith
  safe_heading_rate: 0.5     # [rad/s]
