// The kite plant: a physical point-mass kite on a straight tether of length r(t), the
// steering actuator, the winch and the ground sensors (docs/kite-model.md). It is NOT the
// control model of paper eq. (3): speed, turn rate, steering gain and delay emerge from
// the forces, the actuator and the line length.
//
// Inputs:  steering command delta_cmd [m] (line-length difference, held between calls),
//          set with set_command(); time advances with step(dt) in fixed RK4 sub-steps
//          of settings.step_s (default 1 ms).
// Outputs: sample() -> SensorSample, the noisy, quantised ground measurements (theta, phi,
//          r, line force, reel speed) stamped with the sim time [ns];
//          truth() -> Truth, the exact state plus the effective steering gain K and delay
//          t_d at the current operating point (for evaluation only, never for control).
//
// Sign convention of the steering: delta > 0 rolls the lift vector to the kite's right as
// seen from the ground station, so the kite turns clockwise in the view from the ground
// and the heading gamma of eq. (2) decreases: K = d gamma_dot / d delta < 0, as in the
// paper (C0 = -0.83 m) and model::ModelParams.
//
// Deterministic: the same settings (seed included) and command sequence give
// bit-identical samples and truth. Setup allocates; step/sample/truth do not.
#pragma once

#include "sim/delay_line.hpp"
#include "sim/rng.hpp"
#include "sim/sim_settings.hpp"
#include "sim/wind.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <string>

namespace kite::sim {

// Raw sensor words as a hardware link frame would carry them; value = counts * LSB.
struct SensorCounts {
  std::int32_t theta = 0;        // [counts] LSB 2 pi / sensors.angle_counts_per_rev
  std::int32_t phi = 0;          // [counts] same LSB, signed
  std::int32_t line_length = 0;  // [counts] LSB sensors.line_length_lsb_m
  std::int32_t force = 0;        // [counts] LSB sensors.force_lsb_n
  std::int32_t reel_speed = 0;   // [counts] LSB sensors.reel_speed_lsb_mps, signed
};

struct SensorSample {
  std::int64_t stamp_ns = 0;    // [ns] sim time of the measurement
  std::uint32_t sequence = 0;   // number of this sample, from 0
  double theta_rad = 0.0;       // [rad] elevation line angle (noisy, quantised)
  double phi_rad = 0.0;         // [rad] azimuth line angle
  double r_m = 0.0;             // [m] line length
  double force_n = 0.0;         // [N] line force at the ground
  double reel_speed_mps = 0.0;  // [m/s] reel-out speed, > 0 reeling out
  SensorCounts counts;
};

struct Truth {
  std::int64_t stamp_ns = 0;
  double theta_rad = 0.0, phi_rad = 0.0, r_m = 0.0;    // [rad, rad, m]
  double theta_dot = 0.0, phi_dot = 0.0, r_dot = 0.0;  // [rad/s, rad/s, m/s]
  double gamma_rad = 0.0;                              // [rad] heading, eq. (2) from the true rates
  double gamma_dot = 0.0;        // [rad/s] its rate (from the equations of motion)
  double v_theta_phi = 0.0;      // [m/s] speed tangential to the sphere
  Vec3 p_GK_G = Vec3::Zero();    // [m] kite position, eq. (1)
  Vec3 v_GK_G = Vec3::Zero();    // [m/s] kite velocity
  Vec3 v_w_G = Vec3::Zero();     // [m/s] wind at the kite
  double v_apparent = 0.0;       // [m/s] |v_w - v_kite|
  double tether_force_n = 0.0;   // [N] line force (radial constraint force), < 0 means slack
  double delta_cmd_m = 0.0;      // [m] last accepted command
  double delta_motor_m = 0.0;    // [m] after saturation and rate limit
  double delta_delayed_m = 0.0;  // [m] after the dead time (input of the lag)
  double delta_applied_m = 0.0;  // [m] at the kite (after the lag)
  double roll_rad = 0.0;         // [rad] roll of the lift vector
  double K_eff = 0.0;            // [rad/(s m)] d gamma_dot / d delta_applied at this state
  double dead_time_s = 0.0;      // [s] actuator dead time at the current line length
  double t_d_eff = 0.0;          // [s] dead time + lag time constant: the t_d of eq. (3a)
  double energy_j = 0.0;         // [J] kinetic + potential energy of the lumped kite
  bool crashed = false;          // touched the ground or left the valid state space
  double t_s() const { return static_cast<double>(stamp_ns) * 1e-9; }  // [s]
};

struct PlantStats {
  std::int64_t substeps = 0;
  std::int64_t rejected_commands = 0;  // non-finite commands, ignored
  std::int64_t slack_substeps = 0;     // sub-steps ending with a pushing (negative) tether
};

class KitePlant {
 public:
  // `settings.validate()` must be empty: callers validate user input first; an invalid
  // struct here is a bug (asserted).
  explicit KitePlant(const SimSettings& settings);

  // For callers holding unvalidated settings: the plant, or nullopt and *error set to the
  // validate() message naming the field.
  static std::optional<KitePlant> create(const SimSettings& settings, std::string* error);

  // Steering command [m], held until the next call. Non-finite values are rejected
  // (counted, the previous command stays); returns false then.
  bool set_command(double delta_cmd_m);

  // Advances the sim by dt [s] (rounded to ns) in sub-steps of settings.step_s; a
  // remainder shorter than a sub-step is integrated as one shorter step.
  void step(double dt_s);

  // Noisy, quantised measurement at the current time; draws from the sensor noise stream.
  SensorSample sample();

  // Exact state and evaluation quantities at the current time (does not change the sim).
  Truth truth() const;

  std::int64_t time_ns() const { return t_ns_; }
  double time_s() const { return static_cast<double>(t_ns_) * 1e-9; }
  bool crashed() const { return crashed_; }
  const PlantStats& stats() const { return stats_; }
  const SimSettings& settings() const { return s_; }

  // Actuator dead time [s] for line length r [m]: dead_time_base_s + r / wave_speed_mps.
  double dead_time_at(double r_m) const;

 private:
  // theta, phi, theta_dot, phi_dot, r, r_dot, filtered force, applied delta.
  using X = Eigen::Matrix<double, 8, 1>;
  enum : int { kTh, kPh, kThd, kPhd, kR, kRd, kFf, kDelta };
  struct Aux {
    double tether_force = 0.0;
    double v_apparent = 0.0;
    double roll = 0.0;
    Vec3 v_kite = Vec3::Zero();
    Vec3 wind = Vec3::Zero();
  };

  // Equations of motion (docs/kite-model.md): xdot = f(x, t, u) with u the delayed
  // command entering the lag, held over a sub-step.
  void deriv(const X& x, double t, double u, X* xdot, Aux* aux) const;
  static double gamma_rate(const X& x, const X& xdot);
  void substep(std::int64_t h_ns);
  double mass_inertia(double r) const;
  double mass_gravity(double r) const;

  SimSettings s_;
  std::int64_t h_ns_ = 1000000;
  double h_nominal_ = 1e-3;
  std::int64_t t_ns_ = 0;
  X x_ = X::Zero();
  double cmd_ = 0.0;
  double motor_ = 0.0;
  double delayed_ = 0.0;
  DelayLine delay_;
  WindField wind_;
  Rng sensor_rng_;
  double tether_mass_per_m_ = 0.0;  // [kg/m] all lines
  double tether_drag_per_m_ = 0.0;  // [m^2/m] Cd * d * lines * lumping
  double sin_max_roll_ = 0.0;       // sin(kite.max_roll_rad)
  bool winch_sqrt_ = false;
  bool crashed_ = false;
  std::uint32_t sequence_ = 0;
  PlantStats stats_;
};

}  // namespace kite::sim
