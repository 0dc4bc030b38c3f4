# Constant line length: winch held at 150 m, 60 s, wind 10 m/s along x, noise on.
# The closed-loop test scenario (figure-eights at fixed r, so K and t_d stay near constant).
# Keys map 1:1 onto kite::sim::SimSettings; omitted keys keep their defaults
# (docs/kite-model.md).
sim:
  seed: 2
  duration_s: 60.0
  step_s: 0.001
  wind:
    speed_mps: 10.0
    direction_rad: 0.0
  winch:
    enabled: false               # r stays at initial.r_m
  sensors:
    noise_enabled: true
  initial:
    theta_rad: 0.4
    phi_rad: 0.0
    r_m: 150.0
    heading_rad: 0.0
    speed_mps: 25.0
