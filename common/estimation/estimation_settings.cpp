// EstimatorSettings::validate and IdentifierSettings::validate apart from the estimator and
// the identifier, so that a program that only validates settings (the config) does not link
// them.
#include "estimation/identifier.hpp"
#include "estimation/state_estimator.hpp"

#include <cmath>
#include <sstream>

namespace kite::estimation {

std::string EstimatorSettings::validate() const {
  std::ostringstream e;
  auto positive = [&e](const char* name, double v) {
    if (!(std::isfinite(v) && v > 0.0)) e << name << " must be finite and > 0 (got " << v << "); ";
  };
  positive("sigma_theta", sigma_theta);
  positive("sigma_phi", sigma_phi);
  positive("sigma_r", sigma_r);
  positive("q_angle", q_angle);
  positive("q_r", q_r);
  positive("max_gap_s", max_gap_s);
  positive("omega_full", omega_full);
  positive("q_turn", q_turn);
  positive("q_speed", q_speed);
  positive("q_position", q_position);
  positive("turn_nis_limit", turn_nis_limit);
  positive("q_bridge", q_bridge);
  if (!(theta_min < theta_max)) e << "theta_min must be < theta_max; ";
  if (!(phi_min < phi_max)) e << "phi_min must be < phi_max; ";
  if (!(r_min < r_max) || !(r_min > 0.0)) e << "r_min must be in (0, r_max); ";
  if (!(innovation_gate >= 0.0)) e << "innovation_gate must be >= 0 (0 disables); ";
  if (max_consecutive_outliers < 1) e << "max_consecutive_outliers must be >= 1; ";
  if (!(omega_hold >= 0.0 && omega_hold < omega_full)) {
    e << "omega_hold must be in [0, omega_full); ";
  }
  if (converge_samples < 1) e << "converge_samples must be >= 1; ";
  return e.str();
}

std::string IdentifierSettings::validate() const {
  std::ostringstream e;
  auto positive = [&e](const char* name, double v) {
    if (!(std::isfinite(v) && v > 0.0)) e << name << " must be finite and > 0 (got " << v << "); ";
  };
  positive("ts", ts);
  positive("delay_min", delay_min);
  positive("window_min_s", window_min_s);
  positive("increment_horizon_s", increment_horizon_s);
  positive("min_chord_rate", min_chord_rate);
  positive("k_abs_max", k_abs_max);
  if (!(delay_max > delay_min + 2.0 * ts)) {
    e << "delay_max must exceed delay_min by at least 2 ts (got " << delay_max << "); ";
  }
  if (!(window_max_s >= window_min_s && window_max_s <= 600.0)) {
    e << "window_max_s must be in [window_min_s, 600] (got " << window_max_s << "); ";
  }
  if (chord_half_span < 1 || chord_half_span > 100) {
    e << "chord_half_span must be in [1, 100] (got " << chord_half_span << "); ";
  }
  if (!(crossing_hysteresis >= 0.0 && crossing_hysteresis < 0.5)) {
    e << "crossing_hysteresis must be in [0, 0.5) (got " << crossing_hysteresis << "); ";
  }
  if (!std::isfinite(center_azimuth) || std::abs(center_azimuth) > 1.6) {
    e << "center_azimuth must be in [-1.6, 1.6] (got " << center_azimuth << "); ";
  }
  if (!(fallback_period_s >= 0.0)) e << "fallback_period_s must be >= 0 (0 disables); ";
  if (!(min_delta_std >= 0.0)) e << "min_delta_std must be >= 0; ";
  if (!(min_speed >= 0.0)) e << "min_speed must be >= 0; ";
  if (!(min_r2 >= 0.0 && min_r2 <= 1.0)) e << "min_r2 must be in [0, 1]; ";
  if (!(max_sharpness > 0.0 && max_sharpness <= 1.0)) e << "max_sharpness must be in (0, 1]; ";
  if (!(k_abs_min >= 0.0 && k_abs_min < k_abs_max)) e << "k_abs_min must be in [0, k_abs_max); ";
  if (!(initial.t_d > 0.0 && initial.v > 0.0 && initial.r > 0.0 && std::isfinite(initial.K))) {
    e << "initial parameters must have t_d, v, r > 0 and a finite K; ";
  }
  return e.str();
}

}  // namespace kite::estimation
