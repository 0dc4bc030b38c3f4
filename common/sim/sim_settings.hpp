// Settings of the kite plant (kite_sim). Plain structs with defaults; a scenario file
// (config/scenarios/*.yaml, top-level key `sim:`) maps 1:1 onto SimSettings: every YAML
// key is the field name below, nested sections are the nested structs. The core never
// reads YAML; the system config loader binds the file and calls validate().
//
// Units are SI and radians; the unit is part of every field name. Where a default comes
// from a published model or is tuned, docs/kite-model.md says which.
#pragma once

#include <cstdint>
#include <string>

namespace kite::sim {

struct EnvironmentSettings {
  double air_density_kgpm3 = 1.225;  // [kg/m^3] ISA sea level
  double gravity_mps2 = 9.81;        // [m/s^2]
};

// Wind speed as a function of height z (multiplies wind.speed_mps).
//   model "none":  1
//   model "power": (z / reference_height_m)^exponent
//   model "log":   ln(z / roughness_length_m) / ln(reference_height_m / roughness_length_m)
// with z clamped below at min_height_m.
struct ShearSettings {
  std::string model = "none";        // "none" | "power" | "log"
  double reference_height_m = 10.0;  // [m] height where the factor is 1
  double exponent = 0.14;            // [-] power law exponent (1/7 law)
  double roughness_length_m = 0.03;  // [m] log law roughness length
  double min_height_m = 2.0;         // [m] heights below are clamped to this
};

// Discrete 1-cos gusts along the mean wind direction: start times form a Poisson
// process (seeded), each gust u(t) = A/2 (1 - cos(2 pi (t - t0)/T)) on [t0, t0 + T].
struct GustSettings {
  bool enabled = false;
  double mean_interval_s = 20.0;  // [s] mean time from the end of one gust to the next
  double amplitude_mps = 3.0;     // [m/s] largest peak A (drawn in [0.5, 1] * this, +/- sign)
  double duration_s = 6.0;        // [s] mean gust length T (drawn in [0.5, 1.5] * this)
};

// Turbulence: a first-order Gauss-Markov process per wind component on a fixed time
// grid (knot_interval_s), linearly interpolated in between, so that the wind field does
// not depend on the integration step.
struct TurbulenceSettings {
  bool enabled = false;
  double intensity = 0.1;         // [-] sigma / speed_mps (horizontal; vertical is half)
  double time_constant_s = 2.0;   // [s] correlation time
  double knot_interval_s = 0.05;  // [s] grid of the process (>= sim step_s)
};

struct WindSettings {
  double speed_mps = 10.0;     // [m/s] mean wind at reference height
  double direction_rad = 0.0;  // [rad] azimuth the wind blows towards, from e_x (0: along x)
  ShearSettings shear;
  GustSettings gusts;
  TurbulenceSettings turbulence;
};

// Point-mass kite (a two-line ground-steered traction kite of ~14 m^2).
struct KiteSettings {
  double mass_kg = 3.0;           // [kg] wing mass incl. bridles
  double area_m2 = 14.0;          // [m^2] projected area
  double lift_coefficient = 0.9;  // [-] C_L at the flying angle of attack
  double drag_coefficient = 0.2;  // [-] C_D of the wing and bridles
  // Roll of the lift vector: psi = asin(delta / steering_lever_m). Tuned (see docs): the
  // point mass has no yaw dynamics, so the lever is an effective value that yields the
  // observed steering gain K ~ -2 rad/(s m), not the geometric span.
  double steering_lever_m = 36.0;  // [m]
  double max_roll_rad = 0.35;      // [rad] |psi| limit
  // Extra drag while steering, C_D *= 1 + f (delta / max_delta_m)^2 (KPS3 has 0.6 |u_s|).
  // Off by default: on a point mass this drag acts along the side-slipping apparent wind
  // and makes the steering gain depend on the flight direction (see docs).
  double steering_drag_factor = 0.0;  // [-]
};

// Two straight lines from the ground station to the kite.
struct TetherSettings {
  int lines = 2;                             // [-] number of lines (each carries drag and mass)
  double diameter_m = 0.0025;                // [m] per line
  double drag_coefficient = 0.958;           // [-] cylinder in cross flow (KPS3 value)
  double density_kgpm3 = 724.0;              // [kg/m^3] effective line density (KPS3 value)
  double drag_lumping_factor = 0.25;         // [-] share of the line drag acting at the kite
  double gravity_mass_fraction = 0.5;        // [-] share of the line weight carried by the kite
  double inertia_mass_fraction = 1.0 / 3.0;  // [-] share of the line mass in the inertia
};

// Steering actuator: command -> saturation -> rate limit (motor) -> dead time
// t_dead = dead_time_base_s + r / wave_speed_mps -> first-order lag -> applied delta.
struct ActuatorSettings {
  double dead_time_base_s = 0.1;      // [s] processing and motor delay
  double wave_speed_mps = 600.0;      // [m/s] apparent propagation speed along the lines
  double lag_time_constant_s = 0.15;  // [s] first-order lag of the steering response
  double max_delta_m = 1.0;           // [m] |delta| saturation
  double max_rate_mps = 3.0;          // [m/s] |d delta/dt| limit
  // Silence of steering/command after which the controller follows the latest
  // steering/hold_plan (sim/command_hold.hpp, docs/hardware-link.md); 0: off, the last
  // command is held for ever. Default: 3 periods, so one or two lost commands change nothing.
  double command_timeout_s = 0.03;  // [s]
};

// Winch: reel-out speed set from the low-pass filtered line force,
//   model "linear": v_set = linear_gain_mps_per_n * (F - force_offset_n)
//   model "sqrt":   v_set = sqrt_gain_mps_per_sqrt_n * sqrt(max(F - force_offset_n, 0))
// clamped to [0, max_speed_mps] (0 beyond max_line_length_m), reached through a
// first-order lag time_constant_s.
struct WinchSettings {
  bool enabled = true;
  std::string model = "linear";               // "linear" | "sqrt"
  double force_offset_n = 4000.0;             // [N] force below which the winch holds
  double linear_gain_mps_per_n = 5.0e-5;      // [m/(s N)]
  double sqrt_gain_mps_per_sqrt_n = 0.01;     // [m/(s sqrt(N))]
  double max_speed_mps = 2.0;                 // [m/s]
  double time_constant_s = 0.5;               // [s] speed loop of the drive
  double force_filter_time_constant_s = 1.0;  // [s] low-pass of the force feedback
  double max_line_length_m = 400.0;           // [m] the drum stops reeling out here
};

// Ground sensors: Gaussian noise (seeded) then quantisation to the LSB of each channel.
struct SensorSettings {
  bool noise_enabled = true;
  double theta_noise_rad = 0.002;      // [rad] 1 sigma, elevation line-angle sensor
  double phi_noise_rad = 0.002;        // [rad] 1 sigma, azimuth line-angle sensor
  double line_length_noise_m = 0.02;   // [m] 1 sigma, drum encoder
  double force_noise_n = 20.0;         // [N] 1 sigma, load cell
  double reel_speed_noise_mps = 0.01;  // [m/s] 1 sigma
  int angle_counts_per_rev = 16384;    // [-] 14-bit absolute line-angle encoders
  double line_length_lsb_m = 0.001;    // [m]
  double force_lsb_n = 1.0;            // [N]
  double reel_speed_lsb_mps = 0.001;   // [m/s]
};

// Initial condition: position on the sphere, heading (eq. 2 convention: 0 towards the
// zenith, +pi/2 towards +phi) and tangential speed.
struct InitialSettings {
  // Default: up the middle of the wind window, the safe start (unsteered, the kite climbs
  // to the zenith region for ~10 s; crosswind starts turn down under gravity at once).
  double theta_rad = 0.4;
  double phi_rad = 0.0;
  double r_m = 124.0;
  double heading_rad = 0.0;
  double speed_mps = 25.0;      // [m/s] v_theta_phi
  double reel_speed_mps = 0.0;  // [m/s]
  double delta_m = 0.0;         // [m] steering already applied (fills the dead time)
};

struct SimSettings {
  std::uint64_t seed = 1;     // every random source of the plant derives from it
  double duration_s = 300.0;  // [s] scenario length (used by the runner, not the plant)
  double step_s = 0.001;      // [s] RK4 sub-step, well below the 10 ms control period
  EnvironmentSettings environment;
  WindSettings wind;
  KiteSettings kite;
  TetherSettings tether;
  ActuatorSettings actuator;
  WinchSettings winch;
  SensorSettings sensors;
  InitialSettings initial;

  // Empty when valid, otherwise "sim.<section>.<field> = <value>: must be <range>".
  std::string validate() const;
};

// Calls f(key, field) for every field of SimSettings, key being the dotted path under the
// scenario's `sim:` section ("wind.shear.model"), field a (const) reference of type
// double, bool, int, std::uint64_t or std::string. One generic loop binds a scenario file
// 1:1 (the system config loader, the sim tests) without a hand-written line per key.
template <class Settings, class F>
void for_each_field(Settings& s, F&& f) {
  f("seed", s.seed);
  f("duration_s", s.duration_s);
  f("step_s", s.step_s);
  f("environment.air_density_kgpm3", s.environment.air_density_kgpm3);
  f("environment.gravity_mps2", s.environment.gravity_mps2);
  f("wind.speed_mps", s.wind.speed_mps);
  f("wind.direction_rad", s.wind.direction_rad);
  f("wind.shear.model", s.wind.shear.model);
  f("wind.shear.reference_height_m", s.wind.shear.reference_height_m);
  f("wind.shear.exponent", s.wind.shear.exponent);
  f("wind.shear.roughness_length_m", s.wind.shear.roughness_length_m);
  f("wind.shear.min_height_m", s.wind.shear.min_height_m);
  f("wind.gusts.enabled", s.wind.gusts.enabled);
  f("wind.gusts.mean_interval_s", s.wind.gusts.mean_interval_s);
  f("wind.gusts.amplitude_mps", s.wind.gusts.amplitude_mps);
  f("wind.gusts.duration_s", s.wind.gusts.duration_s);
  f("wind.turbulence.enabled", s.wind.turbulence.enabled);
  f("wind.turbulence.intensity", s.wind.turbulence.intensity);
  f("wind.turbulence.time_constant_s", s.wind.turbulence.time_constant_s);
  f("wind.turbulence.knot_interval_s", s.wind.turbulence.knot_interval_s);
  f("kite.mass_kg", s.kite.mass_kg);
  f("kite.area_m2", s.kite.area_m2);
  f("kite.lift_coefficient", s.kite.lift_coefficient);
  f("kite.drag_coefficient", s.kite.drag_coefficient);
  f("kite.steering_lever_m", s.kite.steering_lever_m);
  f("kite.max_roll_rad", s.kite.max_roll_rad);
  f("kite.steering_drag_factor", s.kite.steering_drag_factor);
  f("tether.lines", s.tether.lines);
  f("tether.diameter_m", s.tether.diameter_m);
  f("tether.drag_coefficient", s.tether.drag_coefficient);
  f("tether.density_kgpm3", s.tether.density_kgpm3);
  f("tether.drag_lumping_factor", s.tether.drag_lumping_factor);
  f("tether.gravity_mass_fraction", s.tether.gravity_mass_fraction);
  f("tether.inertia_mass_fraction", s.tether.inertia_mass_fraction);
  f("actuator.dead_time_base_s", s.actuator.dead_time_base_s);
  f("actuator.wave_speed_mps", s.actuator.wave_speed_mps);
  f("actuator.lag_time_constant_s", s.actuator.lag_time_constant_s);
  f("actuator.max_delta_m", s.actuator.max_delta_m);
  f("actuator.max_rate_mps", s.actuator.max_rate_mps);
  f("actuator.command_timeout_s", s.actuator.command_timeout_s);
  f("winch.enabled", s.winch.enabled);
  f("winch.model", s.winch.model);
  f("winch.force_offset_n", s.winch.force_offset_n);
  f("winch.linear_gain_mps_per_n", s.winch.linear_gain_mps_per_n);
  f("winch.sqrt_gain_mps_per_sqrt_n", s.winch.sqrt_gain_mps_per_sqrt_n);
  f("winch.max_speed_mps", s.winch.max_speed_mps);
  f("winch.time_constant_s", s.winch.time_constant_s);
  f("winch.force_filter_time_constant_s", s.winch.force_filter_time_constant_s);
  f("winch.max_line_length_m", s.winch.max_line_length_m);
  f("sensors.noise_enabled", s.sensors.noise_enabled);
  f("sensors.theta_noise_rad", s.sensors.theta_noise_rad);
  f("sensors.phi_noise_rad", s.sensors.phi_noise_rad);
  f("sensors.line_length_noise_m", s.sensors.line_length_noise_m);
  f("sensors.force_noise_n", s.sensors.force_noise_n);
  f("sensors.reel_speed_noise_mps", s.sensors.reel_speed_noise_mps);
  f("sensors.angle_counts_per_rev", s.sensors.angle_counts_per_rev);
  f("sensors.line_length_lsb_m", s.sensors.line_length_lsb_m);
  f("sensors.force_lsb_n", s.sensors.force_lsb_n);
  f("sensors.reel_speed_lsb_mps", s.sensors.reel_speed_lsb_mps);
  f("initial.theta_rad", s.initial.theta_rad);
  f("initial.phi_rad", s.initial.phi_rad);
  f("initial.r_m", s.initial.r_m);
  f("initial.heading_rad", s.initial.heading_rad);
  f("initial.speed_mps", s.initial.speed_mps);
  f("initial.reel_speed_mps", s.initial.reel_speed_mps);
  f("initial.delta_m", s.initial.delta_m);
}

}  // namespace kite::sim
