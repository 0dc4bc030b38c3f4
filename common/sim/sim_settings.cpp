#include "sim/sim_settings.hpp"

#include <cmath>
#include <sstream>

namespace kite::sim {
namespace {

// Collects the first violation; later checks are skipped once one failed.
class Checker {
 public:
  // lo < v <= hi (open_lo) or lo <= v <= hi.
  void range(const char* field, double v, double lo, double hi, bool open_lo = false) {
    if (!err_.empty()) return;
    const bool ok = std::isfinite(v) && (open_lo ? v > lo : v >= lo) && v <= hi;
    if (!ok) {
      std::ostringstream os;
      os.precision(12);
      os << "sim." << field << " = " << v << ": must be in " << (open_lo ? "(" : "[") << lo << ", "
         << hi << "]";
      err_ = os.str();
    }
  }
  void one_of(const char* field, const std::string& v, const char* a, const char* b,
              const char* c = nullptr) {
    if (!err_.empty()) return;
    if (v == a || v == b || (c != nullptr && v == c)) return;
    err_ = std::string("sim.") + field + " = \"" + v + "\": must be one of \"" + a + "\", \"" + b +
           "\"" + (c != nullptr ? std::string(", \"") + c + "\"" : std::string());
  }
  void fail(const std::string& msg) {
    if (err_.empty()) err_ = msg;
  }
  const std::string& error() const { return err_; }

 private:
  std::string err_;
};

}  // namespace

std::string SimSettings::validate() const {
  Checker c;
  c.range("duration_s", duration_s, 0.0, 1e6, true);
  c.range("step_s", step_s, 1e-5, 0.005);
  // The sub-step is kept as an integer number of nanoseconds.
  if (c.error().empty() && std::fabs(step_s * 1e9 - std::round(step_s * 1e9)) > 1e-3) {
    c.fail("sim.step_s: must be a whole number of nanoseconds");
  }

  c.range("environment.air_density_kgpm3", environment.air_density_kgpm3, 0.0, 2.0, true);
  c.range("environment.gravity_mps2", environment.gravity_mps2, 0.0, 20.0);

  c.range("wind.speed_mps", wind.speed_mps, 0.0, 40.0);
  c.range("wind.direction_rad", wind.direction_rad, -M_PI, M_PI);
  c.one_of("wind.shear.model", wind.shear.model, "none", "power", "log");
  c.range("wind.shear.reference_height_m", wind.shear.reference_height_m, 0.0, 1000.0, true);
  c.range("wind.shear.exponent", wind.shear.exponent, 0.0, 0.6);
  c.range("wind.shear.roughness_length_m", wind.shear.roughness_length_m, 0.0, 2.0, true);
  c.range("wind.shear.min_height_m", wind.shear.min_height_m, 0.0, 100.0, true);
  if (c.error().empty() && wind.shear.model == "log" &&
      wind.shear.min_height_m <= wind.shear.roughness_length_m) {
    c.fail("sim.wind.shear.min_height_m: must exceed wind.shear.roughness_length_m");
  }
  if (c.error().empty() && wind.shear.model == "log" &&
      wind.shear.reference_height_m <= wind.shear.roughness_length_m) {
    c.fail("sim.wind.shear.reference_height_m: must exceed wind.shear.roughness_length_m");
  }
  c.range("wind.gusts.mean_interval_s", wind.gusts.mean_interval_s, 0.0, 1e5, true);
  c.range("wind.gusts.amplitude_mps", wind.gusts.amplitude_mps, 0.0, 20.0);
  c.range("wind.gusts.duration_s", wind.gusts.duration_s, 0.1, 120.0);
  c.range("wind.turbulence.intensity", wind.turbulence.intensity, 0.0, 0.5);
  c.range("wind.turbulence.time_constant_s", wind.turbulence.time_constant_s, 0.01, 600.0);
  c.range("wind.turbulence.knot_interval_s", wind.turbulence.knot_interval_s, step_s, 1.0);

  c.range("kite.mass_kg", kite.mass_kg, 0.0, 1000.0, true);
  c.range("kite.area_m2", kite.area_m2, 0.0, 1000.0, true);
  c.range("kite.lift_coefficient", kite.lift_coefficient, 0.0, 3.0);
  c.range("kite.drag_coefficient", kite.drag_coefficient, 0.0, 3.0, true);
  c.range("kite.steering_lever_m", kite.steering_lever_m, 0.1, 1000.0);
  c.range("kite.max_roll_rad", kite.max_roll_rad, 0.0, 1.2, true);
  c.range("kite.steering_drag_factor", kite.steering_drag_factor, 0.0, 5.0);

  c.range("tether.lines", tether.lines, 1, 4);
  c.range("tether.diameter_m", tether.diameter_m, 0.0, 0.05);
  c.range("tether.drag_coefficient", tether.drag_coefficient, 0.0, 2.0);
  c.range("tether.density_kgpm3", tether.density_kgpm3, 0.0, 3000.0);
  c.range("tether.drag_lumping_factor", tether.drag_lumping_factor, 0.0, 1.0);
  c.range("tether.gravity_mass_fraction", tether.gravity_mass_fraction, 0.0, 1.0);
  c.range("tether.inertia_mass_fraction", tether.inertia_mass_fraction, 0.0, 1.0);

  c.range("actuator.dead_time_base_s", actuator.dead_time_base_s, 0.0, 2.0);
  c.range("actuator.wave_speed_mps", actuator.wave_speed_mps, 10.0, 1e6);
  c.range("actuator.lag_time_constant_s", actuator.lag_time_constant_s, 0.005, 2.0);
  c.range("actuator.max_delta_m", actuator.max_delta_m, 0.0, 5.0, true);
  c.range("actuator.max_rate_mps", actuator.max_rate_mps, 0.0, 100.0, true);
  c.range("actuator.command_timeout_s", actuator.command_timeout_s, 0.0, 10.0);

  c.one_of("winch.model", winch.model, "linear", "sqrt");
  c.range("winch.force_offset_n", winch.force_offset_n, 0.0, 1e6);
  c.range("winch.linear_gain_mps_per_n", winch.linear_gain_mps_per_n, 0.0, 1.0);
  c.range("winch.sqrt_gain_mps_per_sqrt_n", winch.sqrt_gain_mps_per_sqrt_n, 0.0, 10.0);
  c.range("winch.max_speed_mps", winch.max_speed_mps, 0.0, 20.0);
  c.range("winch.time_constant_s", winch.time_constant_s, 0.01, 60.0);
  c.range("winch.force_filter_time_constant_s", winch.force_filter_time_constant_s, 0.01, 60.0);
  c.range("winch.max_line_length_m", winch.max_line_length_m, 10.0, 2000.0);

  c.range("sensors.theta_noise_rad", sensors.theta_noise_rad, 0.0, 0.5);
  c.range("sensors.phi_noise_rad", sensors.phi_noise_rad, 0.0, 0.5);
  c.range("sensors.line_length_noise_m", sensors.line_length_noise_m, 0.0, 10.0);
  c.range("sensors.force_noise_n", sensors.force_noise_n, 0.0, 1e4);
  c.range("sensors.reel_speed_noise_mps", sensors.reel_speed_noise_mps, 0.0, 10.0);
  c.range("sensors.angle_counts_per_rev", sensors.angle_counts_per_rev, 16, 1 << 24);
  c.range("sensors.line_length_lsb_m", sensors.line_length_lsb_m, 1e-6, 1.0);
  c.range("sensors.force_lsb_n", sensors.force_lsb_n, 1e-3, 1000.0);
  c.range("sensors.reel_speed_lsb_mps", sensors.reel_speed_lsb_mps, 1e-6, 1.0);

  c.range("initial.theta_rad", initial.theta_rad, 0.0, 1.4, true);
  c.range("initial.phi_rad", initial.phi_rad, -1.5, 1.5);
  c.range("initial.r_m", initial.r_m, 10.0, winch.max_line_length_m);
  c.range("initial.heading_rad", initial.heading_rad, -M_PI, M_PI);
  c.range("initial.speed_mps", initial.speed_mps, 0.0, 100.0);
  c.range("initial.reel_speed_mps", initial.reel_speed_mps, 0.0, winch.max_speed_mps);
  c.range("initial.delta_m", initial.delta_m, -actuator.max_delta_m, actuator.max_delta_m);
  return c.error();
}

}  // namespace kite::sim
