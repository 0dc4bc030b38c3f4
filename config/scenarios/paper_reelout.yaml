# Paper scenario (Wood, Hesse, Smith 2017, section 4): constant wind of 10 m/s along x,
# line reeled out from 124 m to about 216 m in 300 s by a force-dependent winch law,
# measurement noise on, model parameters identified online.
# Every key maps 1:1 onto kite::sim::SimSettings (common/sim/sim_settings.hpp); the keys
# and the sources of the values are in docs/kite-model.md. Omitted keys keep their
# defaults; the full set is written out here so the scenario is readable on its own.
sim:
  seed: 1
  duration_s: 300.0
  step_s: 0.001                  # RK4 sub-step, 10 per 10 ms control period
  environment:
    air_density_kgpm3: 1.225
    gravity_mps2: 9.81
  wind:
    speed_mps: 10.0
    direction_rad: 0.0           # along e_x
    shear:
      model: none                # the paper's wind is uniform; "power" | "log" add shear
      reference_height_m: 10.0
      exponent: 0.14
      roughness_length_m: 0.03
      min_height_m: 2.0
    gusts:
      enabled: false
      mean_interval_s: 20.0
      amplitude_mps: 3.0
      duration_s: 6.0
    turbulence:
      enabled: false
      intensity: 0.1
      time_constant_s: 2.0
      knot_interval_s: 0.05
  kite:
    mass_kg: 3.0
    area_m2: 14.0
    lift_coefficient: 0.9
    drag_coefficient: 0.2
    steering_lever_m: 36.0       # tuned: K_eff ~ -2.3 rad/(s m) over the reel-out
    max_roll_rad: 0.35
    steering_drag_factor: 0.0
  tether:
    lines: 2
    diameter_m: 0.0025
    drag_coefficient: 0.958
    density_kgpm3: 724.0
    drag_lumping_factor: 0.25
    gravity_mass_fraction: 0.5
    inertia_mass_fraction: 0.3333333333333333
  actuator:
    dead_time_base_s: 0.1        # t_d = 0.1 + r/600 + 0.15: 0.46 s at 124 m, 0.61 s at 216 m
    wave_speed_mps: 600.0
    lag_time_constant_s: 0.15
    max_delta_m: 1.0
    max_rate_mps: 3.0
    command_timeout_s: 0.03       # then the actuator follows steering/hold_plan; 0: off
  winch:
    enabled: true
    model: linear                # v = 5e-5 (F - 4000 N), clamped to [0, 2] m/s
    force_offset_n: 4000.0
    linear_gain_mps_per_n: 5.0e-5
    sqrt_gain_mps_per_sqrt_n: 0.01
    max_speed_mps: 2.0
    time_constant_s: 0.5
    force_filter_time_constant_s: 1.0
    max_line_length_m: 400.0
  sensors:
    noise_enabled: true
    theta_noise_rad: 0.002
    phi_noise_rad: 0.002
    line_length_noise_m: 0.02
    force_noise_n: 20.0
    reel_speed_noise_mps: 0.01
    angle_counts_per_rev: 16384
    line_length_lsb_m: 0.001
    force_lsb_n: 1.0
    reel_speed_lsb_mps: 0.001
  initial:
    theta_rad: 0.4               # up the middle of the wind window
    phi_rad: 0.0
    r_m: 124.0
    heading_rad: 0.0
    speed_mps: 25.0
    reel_speed_mps: 0.0
    delta_m: 0.0
