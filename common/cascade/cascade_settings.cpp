#include "cascade/cascade_settings.hpp"

#include "cascade/input_checks.hpp"

#include <cmath>
#include <sstream>

namespace kite::cascade {
namespace {

std::string range_error(const char* field, double v, const char* range) {
  std::ostringstream os;
  os << field << " = " << v << ": must be " << range;
  return os.str();
}

}  // namespace

const char* to_string(C0Policy p) {
  switch (p) {
    case C0Policy::kRobustStabilityMax:
      return "robust_stability_max";
    case C0Policy::kMaximiseLr:
      return "maximise_lr";
  }
  return "?";
}

std::string CascadeSettings::validate() const {
  auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(ts) || ts <= 0.0 || ts > 1.0) return range_error("ts", ts, "in (0, 1] s");
  if (auto e = model_params_error(initial, "initial."); !e.empty()) return e;
  if (!finite(plausible_K_min) || !finite(plausible_K_max) || plausible_K_min >= plausible_K_max ||
      plausible_K_min * plausible_K_max <= 0.0 || std::fabs(plausible_K_min) > 100.0 ||
      std::fabs(plausible_K_max) > 100.0) {
    return range_error("plausible_K_min", plausible_K_min,
                       "below plausible_K_max, both of one sign, |K| <= 100 rad/(s m)");
  }
  if (!finite(plausible_t_d_min) || !finite(plausible_t_d_max) || plausible_t_d_min <= 0.0 ||
      plausible_t_d_min >= plausible_t_d_max || plausible_t_d_max > 5.0) {
    return range_error("plausible_t_d_min", plausible_t_d_min,
                       "in (0, plausible_t_d_max), plausible_t_d_max <= 5 s");
  }
  if (!finite(c0_margin) || c0_margin <= 0.0 || c0_margin > 1.0) {
    return range_error("c0_margin", c0_margin, "in (0, 1]");
  }
  if (!finite(l_r_max) || l_r_max <= 0.0 || l_r_max > 100.0) {
    return range_error("l_r_max", l_r_max, "in (0, 100] rad/s");
  }
  if (!finite(l_r_min) || l_r_min <= 0.0 || l_r_min >= l_r_max) {
    return range_error("l_r_min", l_r_min, "in (0, l_r_max) rad/s");
  }
  if (!finite(path_rate_fraction) || path_rate_fraction <= 0.0 || path_rate_fraction > 1.0) {
    return range_error("path_rate_fraction", path_rate_fraction, "in (0, 1]");
  }
  if (!finite(path_width_rad) || path_width_rad < 0.0 || path_width_rad > 3.0) {
    return range_error("path_width_rad", path_width_rad, "in [0, 3] rad (0: planner.omega)");
  }
  if (!finite(path_lift_margin_rad) || path_lift_margin_rad < 0.0 || path_lift_margin_rad > 0.5) {
    return range_error("path_lift_margin_rad", path_lift_margin_rad, "in [0, 0.5] rad");
  }
  if (!finite(min_quality) || min_quality < 0.0 || min_quality > 1.0) {
    return range_error("min_quality", min_quality, "in [0, 1]");
  }
  if (!finite(guidance_timeout_s) || guidance_timeout_s <= ts || guidance_timeout_s > 10.0) {
    return range_error("guidance_timeout_s", guidance_timeout_s, "in (ts, 10] s");
  }
  if (!finite(state_timeout_s) || state_timeout_s <= ts || state_timeout_s > 10.0) {
    return range_error("state_timeout_s", state_timeout_s, "in (ts, 10] s");
  }
  if (!finite(state_bridge_s) || state_bridge_s < state_timeout_s || state_bridge_s > 1.0) {
    return range_error("state_bridge_s", state_bridge_s, "in [state_timeout_s, 1] s");
  }
  if (!finite(state_fault_s) || state_fault_s < state_bridge_s || state_fault_s > 30.0) {
    return range_error("state_fault_s", state_fault_s, "in [state_bridge_s, 30] s");
  }
  if (!finite(resume_blend_s) || resume_blend_s < 0.0 || resume_blend_s > 5.0) {
    return range_error("resume_blend_s", resume_blend_s, "in [0, 5] s (0: no blend)");
  }
  if (!finite(gravity_turn_tau_s) || gravity_turn_tau_s < 0.0 || gravity_turn_tau_s > 60.0) {
    return range_error("gravity_turn_tau_s", gravity_turn_tau_s, "in [0, 60] s (0: off)");
  }
  if (!finite(command_future_s) || command_future_s < ts || command_future_s > 10.0) {
    return range_error("command_future_s", command_future_s, "in [ts, 10] s");
  }
  if (!finite(stamp_future_s) || stamp_future_s < 2.0 * ts || stamp_future_s > 60.0) {
    return range_error("stamp_future_s", stamp_future_s, "in [2 ts, 60] s");
  }
  if (stamp_resync_samples < 2 || stamp_resync_samples > 1000) {
    return range_error("stamp_resync_samples", stamp_resync_samples, "in [2, 1000]");
  }
  if (!finite(safe_heading_rad) || std::fabs(safe_heading_rad) > 1.5) {
    return range_error("safe_heading_rad", safe_heading_rad, "in [-1.5, 1.5] rad (upwards)");
  }
  if (!finite(min_elevation_rad) || min_elevation_rad < 0.0 || min_elevation_rad > 1.0) {
    return range_error("min_elevation_rad", min_elevation_rad, "in [0, 1] rad (0: off)");
  }
  if (!finite(ground_release_rad) || ground_release_rad < 0.0 || ground_release_rad > 0.5) {
    return range_error("ground_release_rad", ground_release_rad, "in [0, 0.5] rad");
  }
  if (!finite(ground_turn_authority) || ground_turn_authority <= 0.0 ||
      ground_turn_authority > 1.0) {
    return range_error("ground_turn_authority", ground_turn_authority, "in (0, 1]");
  }
  if (!finite(safe_heading_rate) || safe_heading_rate <= 0.0 || safe_heading_rate > 10.0) {
    return range_error("safe_heading_rate", safe_heading_rate, "in (0, 10] rad/s");
  }
  if (!finite(excitation_m) || excitation_m < 0.0 || excitation_m > 0.2) {
    return range_error("excitation_m", excitation_m, "in [0, 0.2] m");
  }
  if (!finite(excitation_bit_s) || excitation_bit_s < ts || excitation_bit_s > 10.0) {
    return range_error("excitation_bit_s", excitation_bit_s, "in [ts, 10] s");
  }
  return {};
}

CautiousModel cautious_model(const CascadeSettings& s) noexcept {
  CautiousModel m;
  m.K = 0.5 * (s.plausible_K_min + s.plausible_K_max);
  m.t_d = 0.5 * (s.plausible_t_d_min + s.plausible_t_d_max);
  m.dK_rel = m.K != 0.0 ? 0.5 * (s.plausible_K_max - s.plausible_K_min) / std::fabs(m.K) : 0.0;
  m.dtd_rel = m.t_d > 0.0 ? 0.5 * (s.plausible_t_d_max - s.plausible_t_d_min) / m.t_d : 0.0;
  m.K_weakest = std::fabs(s.plausible_K_min) < std::fabs(s.plausible_K_max) ? s.plausible_K_min
                                                                            : s.plausible_K_max;
  return m;
}

model::ModelParams start_parameters(const CascadeSettings& s) noexcept {
  model::ModelParams p = s.initial;
  if (s.cautious_start) {
    const CautiousModel m = cautious_model(s);
    p.K = m.K;
    p.t_d = m.t_d;
  }
  return p;
}

double excitation(const CascadeSettings& s, std::uint64_t stamp_ns) noexcept {
  if (s.excitation_m <= 0.0) return 0.0;
  const auto bit_ns = static_cast<std::uint64_t>(std::llround(s.excitation_bit_s * 1e9));
  std::uint64_t x = stamp_ns / (bit_ns > 0 ? bit_ns : 1);
  // splitmix64 finaliser: a stateless hash of the bit index.
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  x ^= x >> 31;
  return (x & 1U) ? s.excitation_m : -s.excitation_m;
}

}  // namespace kite::cascade
