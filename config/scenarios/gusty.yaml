# Gusty wind: power-law shear, discrete 1-cos gusts and Gauss-Markov turbulence on top of
# 10 m/s (at 60 m, about the mean kite height), winch on from 150 m, 120 s, noise on.
# Keys map 1:1 onto kite::sim::SimSettings; omitted keys keep their defaults
# (docs/kite-model.md).
sim:
  seed: 3
  duration_s: 120.0
  step_s: 0.001
  wind:
    speed_mps: 10.0
    direction_rad: 0.0
    shear:
      model: power
      reference_height_m: 60.0   # 10 m/s at 60 m; 8.6 m/s at 20 m, 11.1 m/s at 120 m
      exponent: 0.14
      min_height_m: 2.0
    gusts:
      enabled: true
      mean_interval_s: 15.0
      amplitude_mps: 3.0
      duration_s: 6.0
    turbulence:
      enabled: true
      intensity: 0.08
      time_constant_s: 2.0
      knot_interval_s: 0.05
  winch:
    enabled: true
    model: linear
  sensors:
    noise_enabled: true
  initial:
    theta_rad: 0.4
    phi_rad: 0.0
    r_m: 150.0
    heading_rad: 0.0
    speed_mps: 25.0
