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
  # Interior-point solver of (10) (common/qp/riccati_ipm.hpp IpmSettings).
  ipm_max_iterations: 30
  ipm_tol_gap: 1.0e-10   # mean complementarity at exit (1e-8 left 2.7e-3 rad between cold and warm u_0: docs/qp-solver.md)
  ipm_warm_start: true   # start from the shifted previous solution (fewer iterations)

robust:               # tracking limits of the Smith predictor, section 2.2 and appendix A
  dk_rel: 0.2         # delta K = 0.2 K
  dtd_rel: 0.2        # delta t_d = 0.2 t_d
  be_rad: 0.8         # b_e, largest shifted tracking error; l_m is mpc.lm_rad
  # C0 and l_r are computed online from the identified K and t_d (section 4).

# --- The cores' own settings, key = field name of the settings struct (common/*/...). ---
# The control period is timing.ts_s and l_m is mpc.lm_rad for every core (one key each).
# A scenario file (config/scenarios/*.yaml, --scenario/--overlay) is merged over this file.

estimator:  # common/estimation/state_estimator.hpp, docs/estimation.md
  sigma_theta: 0.002
  sigma_phi: 0.002
  sigma_r: 0.05
  q_angle: 0.03
  q_r: 0.01
  theta_min: -0.2
  theta_max: 1.6
  phi_min: -1.6
  phi_max: 1.6
  r_min: 1
  r_max: 2000
  innovation_gate: 8
  max_consecutive_outliers: 10
  max_gap_s: 6.0
  omega_hold: 0.01
  omega_full: 0.03
  use_turn_model: true
  q_turn: 1
  q_speed: 0.001
  q_position: 1e-08
  q_bridge: 0.002
  turn_nis_limit: 8
  converge_samples: 50

identifier:  # common/estimation/identifier.hpp: K, t_d of eq. (3a), twice per cycle
  delay_min: 0.1
  delay_max: 1.2
  window_max_s: 40
  window_min_s: 3
  increment_horizon_s: 0.5
  heading_source: chord
  chord_half_span: 5
  min_chord_rate: 0.02
  center_azimuth: 0
  crossing_hysteresis: 0.03
  fallback_period_s: 20
  fit_bias: true
  min_delta_std: 0.02
  min_speed: 3
  min_r2: 0.8
  max_sharpness: 0.5
  k_abs_min: 0.05
  k_abs_max: 50

planner:  # common/planner/figure_eight.hpp, section 2.1 (omega is set per update from cascade.path_width_rad)
  omega: 0.35
  theta_c: 0.5  # [rad] elevation of the crossing point
  phi_c: 0
  harmonic3: 0
  theta_min: 0.1
  theta_max: 1.3
  phi_min: -1.2
  phi_max: 1.2
  max_points: 4096  # N <= 4096 (idl/reference_path.idl)

smith:  # common/tracking/smith_predictor.hpp, eq. (5); ts = timing.ts_s
  t_d_max: 2
  delta_max: 1  # [m] the actuator saturation (sim.actuator.max_delta_m)
  delta_rate_max: 3  # [m/s] the actuator motor rate (sim.actuator.max_rate_mps)
  gain_ramp_time: 0.5
  delay_slew_rate: 0.2

cascade:  # common/cascade/cascade_settings.hpp (docs/results.md)
  initial:
    K: -2.3  # [rad/(s m)] until the first identification: typical K_eff of the kite
    t_d: 0.55  # [s] typical fitted delay (t_d_eff 0.46..0.61 s on the paper scenario)
    v: 32  # [m/s] typical v_theta_phi
    r: 124  # [m] line length at the start of the paper scenario
  # Cautious start: until the first accepted identification, C0 and l_r from the robust
  # analysis over the whole plausible range (nominal = the middle), not robust.dk_rel around
  # `initial` (docs/planner.md "Cautious start"). false: the paper's start on `initial`.
  cautious_start: false  # off: at the shipped range l_r of (9) is 0.3 rad/s, no eight fits (docs/planner.md)
  plausible_K_min: -5  # [rad/(s m)] K_eff over the envelope: -0.4..-5.6 (6..20 m/s)
  plausible_K_max: -1
  plausible_t_d_min: 0.4  # [s]
  plausible_t_d_max: 0.85
  c0_policy: robust_stability_max  # robust_stability_max | maximise_lr
  c0_margin: 0.5  # [-] C0 = margin x the largest robustly stable C0 (the maximum leaves l_r ~ 0)
  l_r_max: 3
  l_r_min: 0.2
  path_rate_fraction: 0.8  # [-] the path turns at <= this x l_r: room for the MPC to correct
  path_width_rad: 1.2  # [rad] azimuth width of the eight (0: planner.omega)
  path_lift_margin_rad: 0.05  # [rad] a path below planner.theta_min is lifted to this above it
  rate_bound: true  # false: ablation without the l_r bound
  adapt: true  # false: ablation with frozen parameters
  min_quality: 0
  guidance_timeout_s: 0.015  # [s] heading command older -> FALLBACK (last plan, then zenith)
  state_timeout_s: 0.015  # [s] before the first usable state: a converging state older -> FAULT
  state_bridge_s: 0.1  # [s] state missing up to this: bridged by prediction (NORMAL); longer:
                       # FALLBACK on the prediction (last plan, then zenith)
  state_fault_s: 3  # [s] missing longer -> FAULT (delta ramps to neutral at the rate bound)
  resume_blend_s: 0.2  # [s] the prediction error is blended out over this when state returns
  gravity_turn_tau_s: 2  # [s] forgetting time of the gravity turn fitted for the prediction (0: off)
  command_future_s: 0.05  # [s] heading command stamped further ahead: invalid (FALLBACK)
  stamp_future_s: 0.5  # [s] state/measurement stamped further ahead of the clock: rejected
  stamp_resync_samples: 5  # [-] consistent samples that re-anchor the clock (a real jump)
  safe_heading_rad: 0
  safe_heading_rate: 0.5
  min_elevation_rad: 0.1  # [rad] ground protection: below the predicted lowest elevation, steer to the zenith (0: off)
  ground_release_rad: 0.05  # [rad] released when the prediction is back above min + this
  ground_turn_authority: 0.5  # [-] the turn up is predicted at this x |K| x smith.delta_max
  excitation_m: 0.08      # [m] PRBS steering dither for the identifier (0: off; not in the paper)
  excitation_bit_s: 0.3   # [s] its bit time

sim:  # common/sim/sim_settings.hpp, docs/kite-model.md; a scenario file overrides these
  seed: 1
  duration_s: 300
  step_s: 0.001
  environment:
    air_density_kgpm3: 1.225
    gravity_mps2: 9.81
  wind:
    speed_mps: 10
    direction_rad: 0
    shear:
      model: none
      reference_height_m: 10
      exponent: 0.14
      roughness_length_m: 0.03
      min_height_m: 2
    gusts:
      enabled: false
      mean_interval_s: 20
      amplitude_mps: 3
      duration_s: 6
    turbulence:
      enabled: false
      intensity: 0.1
      time_constant_s: 2
      knot_interval_s: 0.05
  kite:
    mass_kg: 3
    area_m2: 14
    lift_coefficient: 0.9
    drag_coefficient: 0.2
    steering_lever_m: 36
    max_roll_rad: 0.35
    steering_drag_factor: 0
  tether:
    lines: 2
    diameter_m: 0.0025
    drag_coefficient: 0.958
    density_kgpm3: 724
    drag_lumping_factor: 0.25
    gravity_mass_fraction: 0.5
    inertia_mass_fraction: 0.3333333333333333
  actuator:
    dead_time_base_s: 0.1
    wave_speed_mps: 600
    lag_time_constant_s: 0.15
    max_delta_m: 1
    max_rate_mps: 3
    command_timeout_s: 0.03  # [s] then the actuator follows steering/hold_plan; 0: off
  winch:
    enabled: true
    model: linear
    force_offset_n: 4000
    linear_gain_mps_per_n: 5e-05
    sqrt_gain_mps_per_sqrt_n: 0.01
    max_speed_mps: 2
    time_constant_s: 0.5
    force_filter_time_constant_s: 1
    max_line_length_m: 400
  sensors:
    noise_enabled: true
    theta_noise_rad: 0.002
    phi_noise_rad: 0.002
    line_length_noise_m: 0.02
    force_noise_n: 20
    reel_speed_noise_mps: 0.01
    angle_counts_per_rev: 16384
    line_length_lsb_m: 0.001
    force_lsb_n: 1
    reel_speed_lsb_mps: 0.001
  initial:
    theta_rad: 0.4
    phi_rad: 0
    r_m: 124
    heading_rad: 0
    speed_mps: 25
    reel_speed_mps: 0
    delta_m: 0

acquisition:  # the hardware-link receiver (common/hwlink/link_settings.hpp, docs/hardware-link.md)
  # Frames arrive every timing.ts_s. A forward jump of at most max_gap_s (sequence and stamp)
  # is lost frames or a stalled sender: accepted at once. Beyond it, or a sender restart, the
  # new lineage is adopted after resync_frames consistent frames.
  max_gap_s: 3.0                  # [s] 0.05..60, >= 2 ts_s
  clock_tolerance_s: 0.25         # [s] stamp step vs receiver's clock, ts_s..max_gap_s
  resync_frames: 5                # [frames] 2..100 (5 = 50 ms blind after a restart)
  log_interval_s: 1.0             # [s] at most one log line per rejection reason per interval

dds:  # every DDS participant of the services (common/dds/settings.hpp, docs/dds.md)
  # DDS never leaves the machine unless a host map says so (deploy/hosts, docs/deployment.md).
  domain_id: 0                    # 0..232; --domain-id overrides (kite-run: one per run)
  # IPv4 addresses DDS may bind to and talk to: the UDP whitelist, the metatraffic unicast
  # locators and (by default) the initial peers. A multi-host deployment lists loopback plus
  # every host's address, the same list on every host (Fast DDS binds the local ones).
  allowed_addresses: [127.0.0.1]
  initial_peers: []               # unicast discovery peers, a subset of allowed_addresses; [] = all
  # Shared memory between processes, both off: in Fast DDS 2.9 a killed or crashed process can
  # leave an interprocess mutex of either locked and stall or abort its peers (docs/dds.md).
  shared_memory: false            # true: also the SHM transport (same host only)
  data_sharing: false             # true: 100 Hz topics by data-sharing within a host (Fast DDS AUTO)
  max_initial_peers_range: 32     # participants per address reachable by unicast discovery, 1..120
  lease_duration_s: 3.0           # a silent participant is dropped after this, 0.5..60 s
  announcement_period_s: 1.0      # participant announcements, < lease_duration_s
  # DEADLINE of the 100 Hz topics (period timing.ts_s), applied in whole ms: 16 ms requested
  # fires after (15, 16] ms of silence: one missing sample is detected, jitter up to 5 ms is
  # not. Must satisfy ts_s < deadline_s - 1 ms and deadline_s < 2 ts_s. --deadline-ms overrides.
  deadline_s: 0.016
  # Periodic topics sent RELIABLE (keep-last 1, heartbeat every period) instead of best effort;
  # measured against best effort under loss in docs/dds.md. Every participant must agree.
  reliable_topics: []
  discovery_server:               # instead of initial peers: clients of a discovery server
    enabled: false
    address: 127.0.0.1            # must be one of allowed_addresses
    port: 11811                   # 1024..65535
    server_id: 0                  # `fastdds discovery -i`, 0..255
    super_client: false           # true: sees every topic (recorder)
  # DDS Security (docs/security.md): authentication, signed permissions per service, encryption.
  # deploy/kite-run and the systemd units turn it on with a keystore (kite-run --insecure to
  # fly without); a bad keystore file is a configuration error (exit 2, the file named).
  security:
    enabled: false
    keystore: ""                  # deploy/security/kite-keystore init DIR (or DIR/hosts/HOST)
    identity: ""                  # identities/<identity>/ of the keystore; "" = the service name

viewer:  # kite-viewer: live view over HTTP + Foxglove WebSocket (services/viewer, common/viewer)
  # Loopback by default. Another address only on purpose, and only one of this host's
  # (the service refuses any other before it creates its DDS participant).
  address: 127.0.0.1
  port: 8765                      # 1024..65535 (Foxglove's default)
  max_clients: 16                 # WebSocket clients at once, 1..64; more get HTTP 503
  queue_messages: 512             # per-client send queue, 8..100000 messages; when full the
  queue_bytes: 4194304            #   oldest 100 Hz sample is dropped (64 KiB..256 MiB)
  stall_timeout_s: 5.0            # a write pending this long closes the client, 0.5..600 s
  max_request_bytes: 65536        # largest HTTP request / WebSocket message accepted, 256..1 MiB
  json_rate_hz: 50                # json/* twins of the 100 Hz topics at most this often, 1..1000 Hz
