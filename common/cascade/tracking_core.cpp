#include "cascade/tracking_core.hpp"

#include <algorithm>
#include <cmath>

namespace kite::cascade {

TrackingCore::TrackingCore(const tracking::SmithSettings& smith, const CascadeSettings& cascade)
    : cascade_(cascade), smith_settings_(smith), smith_(smith, tracking::SmithParams{}) {
  params_ = smith_.parameters();
}

std::string TrackingCore::set_limits(const TrackingLimitsMsg& limits) {
  if (!limits.valid) return "limits not valid";
  tracking::SmithParams p = params_;
  p.C0 = limits.c0;
  // A C0 of the other sign than the current K would be refused; take K along if the
  // parameters message has not arrived yet (both derive from the same identification).
  std::string e = p.validate(smith_settings_);
  if (!e.empty()) return e;
  if (!smith_.set_parameters(p)) return "Smith predictor refused C0";
  params_ = p;
  return {};
}

std::string TrackingCore::set_params(const ModelParametersMsg& params) {
  tracking::SmithParams p = params_;
  p.K = params.params.K;
  p.t_d = params.params.t_d;
  if (p.C0 * p.K <= 0.0) p.C0 = -p.C0;  // keep C0 K > 0 until the limits follow
  std::string e = p.validate(smith_settings_);
  if (!e.empty()) return e;
  if (!smith_.set_parameters(p)) return "Smith predictor refused K, t_d";
  params_ = p;
  return {};
}

const SteeringCommandMsg& TrackingCore::step(std::uint64_t now_ns, const KiteStateMsg* state,
                                             const HeadingCommandMsg* command) noexcept {
  const double ts = cascade_.ts;
  auto age_s = [now_ns](std::uint64_t stamp) {
    return now_ns >= stamp ? static_cast<double>(now_ns - stamp) * 1e-9
                           : -static_cast<double>(stamp - now_ns) * 1e-9;
  };
  out_.header.stamp_ns = now_ns;
  // State: STARTING when fresh but not converged yet, FAULT when missing, stale or unusable.
  const bool state_fresh =
      state != nullptr && age_s(state->header.stamp_ns) <= cascade_.state_timeout_s;
  const bool state_ok = state_fresh && state->usable() && std::isfinite(state->gamma);
  if (!state_ok) {
    if (!in_fault_) smith_.reset();
    in_fault_ = true;
    fallback_turning_ = false;
    const bool converging = state_fresh && state->status == kEstimateInitializing;
    if (converging) out_.header = state->header;
    out_.mode = converging ? kSteeringStarting : kSteeringFault;
    out_.delta = 0.0;
    out_.gamma_predicted = state != nullptr ? state->gamma : 0.0;
    out_.gamma_cmd = out_.gamma_predicted;
    last_gamma_cmd_ = out_.gamma_cmd;
    return out_;
  }
  out_.header = state->header;
  if (in_fault_) {
    smith_.reset();
    in_fault_ = false;
    last_gamma_cmd_ = state->gamma;
  }
  // Command: the plan sample for now.
  double gamma_cmd = last_gamma_cmd_;
  std::uint8_t mode = kSteeringFallback;
  bool from_plan = false;
  if (command != nullptr && command->valid && command->plan.size() > 0) {
    const double age = age_s(command->header.stamp_ns);
    const int j = static_cast<int>(std::lround(std::max(age, 0.0) / ts));
    if (j < command->plan.size()) {
      gamma_cmd = command->plan[j];
      from_plan = true;
      if (age <= cascade_.guidance_timeout_s) mode = kSteeringNormal;
    }
  }
  if (mode == kSteeringNormal || from_plan) {
    fallback_turning_ = false;
  } else {
    // Plan exhausted: turn towards the safe heading at a bounded rate, then hold it.
    if (!fallback_turning_) {
      gamma_fallback_ = last_gamma_cmd_;
      fallback_turning_ = true;
    }
    const double e = model::wrap_pi(cascade_.safe_heading_rad - gamma_fallback_);
    const double step = cascade_.safe_heading_rate * ts;
    gamma_fallback_ = model::wrap_pi(gamma_fallback_ + std::clamp(e, -step, step));
    gamma_cmd = gamma_fallback_;
  }
  out_.mode = mode;
  out_.gamma_cmd = gamma_cmd;
  out_.delta = smith_.step(gamma_cmd, state->gamma) + excitation(cascade_, state->header.stamp_ns);
  out_.gamma_predicted = smith_.prediction();
  last_gamma_cmd_ = gamma_cmd;
  return out_;
}

}  // namespace kite::cascade
