#include "cascade/tracking_core.hpp"

#include <algorithm>
#include <cmath>

namespace kite::cascade {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxPropagateSteps = 100000;  // bound of one propagation (1000 s at 10 ms)

double age_s(std::uint64_t now_ns, std::uint64_t stamp_ns) {
  return now_ns >= stamp_ns ? static_cast<double>(now_ns - stamp_ns) * 1e-9
                            : -static_cast<double>(stamp_ns - now_ns) * 1e-9;
}

bool finite_state(const KiteStateMsg& s) {
  return std::isfinite(s.theta) && std::isfinite(s.phi) && std::isfinite(s.r) &&
         std::isfinite(s.theta_dot) && std::isfinite(s.phi_dot) && std::isfinite(s.r_dot) &&
         std::isfinite(s.gamma) && std::isfinite(s.v_theta_phi) && std::isfinite(s.quality);
}

// Physical ranges of a kite on a tether (the sphere of the wind window, eq. 1).
bool state_in_range(const KiteStateMsg& s) {
  return std::fabs(s.theta) <= kPi / 2 && std::fabs(s.phi) <= kPi && std::fabs(s.gamma) <= kPi &&
         s.r > 0.0 && s.r <= 1e4 && s.v_theta_phi >= 0.0 && s.v_theta_phi <= 300.0 &&
         std::fabs(s.theta_dot) <= 100.0 && std::fabs(s.phi_dot) <= 100.0 &&
         std::fabs(s.r_dot) <= 100.0;
}

}  // namespace

const char* steering_mode_name(std::uint8_t mode) noexcept {
  switch (mode) {
    case kSteeringNormal:
      return "NORMAL";
    case kSteeringFallback:
      return "FALLBACK";
    case kSteeringStarting:
      return "STARTING";
    default:
      return "FAULT";
  }
}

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
  params_identified_ = params.valid;
  return {};
}

bool TrackingCore::accept_state(std::uint64_t now_ns, const KiteStateMsg& s, bool count) noexcept {
  std::uint64_t* reason = nullptr;
  if (!finite_state(s)) {
    reason = &counters_.state_nonfinite;
  } else if (!state_in_range(s)) {
    reason = &counters_.state_range;
  } else if (s.header.stamp_ns > now_ns) {
    reason = &counters_.state_future;
  }
  if (reason != nullptr && count) ++*reason;
  return reason == nullptr;
}

bool TrackingCore::accept_command(std::uint64_t now_ns, const HeadingCommandMsg& c) noexcept {
  if (!c.valid || c.plan.size() == 0) {
    ++counters_.command_invalid;
    return false;
  }
  for (int i = 0; i < c.plan.size(); ++i) {
    if (!std::isfinite(c.plan[i])) {
      ++counters_.command_nonfinite;
      return false;
    }
  }
  if (age_s(now_ns, c.header.stamp_ns) < -cascade_.command_future_s) {
    ++counters_.command_future;
    return false;
  }
  return true;
}

void TrackingCore::propagate(PredictedState* p, std::uint64_t to_ns) const noexcept {
  if (to_ns <= p->stamp_ns) return;
  const double ts = cascade_.ts;
  const auto ts_ns = static_cast<std::uint64_t>(std::llround(ts * 1e9));
  // Whole periods (a stamp off the grid by up to Ts/10 counts as on it): the prediction is
  // never ahead of the clock by more than that.
  const std::uint64_t n64 = (to_ns - p->stamp_ns + ts_ns / 10) / ts_ns;
  const int n = static_cast<int>(std::min<std::uint64_t>(n64, kMaxPropagateSteps));
  if (n == 0) return;
  // Heading: the predictor's own model, eq. (3a) with the applied inputs, plus the fitted
  // turn of gravity; (theta, phi): f_d (eq. 3b, 3c), step by step.
  model::ModelParams mp;
  mp.K = params_.K;
  mp.t_d = params_.t_d;
  mp.v = anchor_v_;
  mp.r = anchor_r_;
  model::Vec2 xi(p->theta, p->phi);
  double gamma = p->gamma;
  for (int j = 0; j < n && j < 1000; ++j) {
    const double g0 = gamma;
    gamma +=
        smith_.acting_increment(n - 1 - j) + c_gravity_ * std::cos(xi(0)) * std::sin(gamma) * ts;
    xi = model::f_d(xi, 0.5 * (g0 + gamma), mp, ts);
    xi(0) = std::clamp(xi(0), -kPi / 2 + 1e-3, kPi / 2 - 1e-3);  // keep 1/cos(theta) finite
  }
  p->theta = xi(0);
  p->phi = model::wrap_pi(xi(1));
  p->gamma = model::wrap_pi(gamma);
  p->stamp_ns += static_cast<std::uint64_t>(n) * ts_ns;
}

bool TrackingCore::hold_plan(tracking::HoldPlan* out) const noexcept {
  if (!have_anchor_) {
    out->points = 0;
    return false;
  }
  tracking::HoldPlanStart start;
  start.gamma = gamma_used_;
  start.gravity_turn = c_gravity_ * std::cos(pred_.theta);
  start.safe_heading = cascade_.safe_heading_rad;
  return tracking::compute_hold_plan(smith_, start, out);
}

double predicted_lowest_elevation(double theta, double gamma, double gamma_start, double v_over_r,
                                  double wait, double w_up) noexcept {
  constexpr double kHalfPi = 1.5707963267948966;
  const double a = std::fabs(model::wrap_pi(gamma_start));
  const double sink = std::max(0.0, -std::cos(gamma)) + std::max(0.0, -std::cos(a));
  double loss = 0.5 * sink * std::max(wait, 0.0);
  if (a > kHalfPi) loss += (1.0 - std::sin(a)) / w_up;
  return theta - v_over_r * loss;
}

const SteeringCommandMsg& TrackingCore::step(std::uint64_t now_ns, const KiteStateMsg* state,
                                             const HeadingCommandMsg* command) noexcept {
  const double ts = cascade_.ts;
  out_.header.stamp_ns = now_ns;
  // A clock that went back (a new epoch of the stamps, TrackingWatchdog): start over from
  // the next usable state, without blending across the epochs.
  const auto ts_ns = static_cast<std::uint64_t>(std::llround(ts * 1e9));
  if (have_anchor_ && now_ns + ts_ns < pred_.stamp_ns) {
    have_anchor_ = false;
    predicting_ = false;
    blend_ = 0.0;
    seen_state_ = false;
  }
  // The prediction carried to now (the rungs below use it when no newer state came).
  if (have_anchor_) propagate(&pred_, now_ns);
  // A new state sample: judged once; usable and newer -> the new anchor.
  if (state != nullptr) {
    const bool new_sample = !seen_state_ || state->header.stamp_ns != seen_state_stamp_ ||
                            state->header.seq != seen_state_seq_;
    seen_state_ = true;
    seen_state_stamp_ = state->header.stamp_ns;
    seen_state_seq_ = state->header.seq;
    if (accept_state(now_ns, *state, new_sample) && state->usable() &&
        (!have_anchor_ || state->header.stamp_ns > anchor_stamp_)) {
      if (have_anchor_ && cascade_.gravity_turn_tau_s > 0.0 &&
          state->header.stamp_ns == anchor_stamp_ + ts_ns && !predicting_) {
        // Consecutive states: the heading residual of eq. (3a) over one period against
        // x = cos(theta) sin(gamma), an exponentially weighted least-squares fit of c_g.
        const double resid =
            model::wrap_pi(state->gamma - anchor_gamma_) - smith_.acting_increment(0);
        const double x = std::cos(anchor_theta_) * std::sin(anchor_gamma_);
        const double lambda = 1.0 - ts / cascade_.gravity_turn_tau_s;
        sxx_ = lambda * sxx_ + x * x;
        sxy_ = lambda * sxy_ + x * resid / ts;
        c_gravity_ = sxx_ > 1.0 ? std::clamp(sxy_ / sxx_, 0.0, 3.0) : 0.0;
      }
      anchor_gamma_ = state->gamma;
      anchor_theta_ = state->theta;
      PredictedState a;
      a.stamp_ns = state->header.stamp_ns;
      a.theta = state->theta;
      a.phi = state->phi;
      a.gamma = state->gamma;
      anchor_v_ = state->v_theta_phi;
      anchor_r_ = state->r;
      propagate(&a, now_ns);
      const bool was_on_prediction =
          have_anchor_ && predicting_ && age_s(now_ns, anchor_stamp_) <= cascade_.state_fault_s;
      if (was_on_prediction) {
        // Bumpless resume: steer on what was steered on, the difference decays to 0.
        ++counters_.resumed;
        blend_ =
            cascade_.resume_blend_s > 0.0 ? model::wrap_pi(pred_.gamma + blend_ - a.gamma) : 0.0;
        blend_step_ = std::fabs(blend_) * ts / std::max(cascade_.resume_blend_s, ts);
      } else if (!have_anchor_) {
        blend_ = 0.0;
      }
      pred_ = a;
      anchor_stamp_ = state->header.stamp_ns;
      have_anchor_ = true;
      out_.header.seq = state->header.seq;
    }
  }
  if (!have_anchor_) {
    // Nothing usable yet: STARTING while the first estimate converges, else FAULT; the
    // steering ramps to neutral (it is neutral already at start-up).
    const bool converging = state != nullptr && state->status == kEstimateInitializing &&
                            age_s(now_ns, state->header.stamp_ns) <= cascade_.state_timeout_s;
    if (converging) out_.header = state->header;
    out_.header.stamp_ns = now_ns;
    out_.mode = converging ? kSteeringStarting : kSteeringFault;
    if (!converging) ++counters_.fault;
    out_.delta = smith_.apply(0.0);
    out_.gamma_predicted = state != nullptr && std::isfinite(state->gamma) ? state->gamma : 0.0;
    out_.gamma_cmd = out_.gamma_predicted;
    last_gamma_cmd_ = out_.gamma_cmd;
    fallback_turning_ = false;
    return out_;
  }
  const double age = age_s(now_ns, anchor_stamp_);
  pred_.age_s = age;
  // On the state itself (its stamp is this cycle's), else on the prediction.
  const bool real = age < 0.5 * ts;
  predicting_ = !real;
  const double gamma_used = model::wrap_pi(pred_.gamma + blend_);
  gamma_used_ = gamma_used;
  blend_ = blend_ > 0.0 ? std::max(0.0, blend_ - blend_step_) : std::min(0.0, blend_ + blend_step_);
  if (age > cascade_.state_fault_s) {
    // Sustained outage: the safe mode, neutral steering reached at the rate bound.
    ++counters_.fault;
    out_.mode = kSteeringFault;
    out_.delta = smith_.apply(0.0);
    out_.gamma_predicted = gamma_used;
    out_.gamma_cmd = gamma_used;
    last_gamma_cmd_ = gamma_used;
    fallback_turning_ = false;
    return out_;
  }
  const bool bridged = !real && age <= cascade_.state_bridge_s;
  // Command: the plan sample for now.
  // A new command sample is judged once; a rejected one counts as missing (the last good
  // plan goes on, then the guidance fallback).
  if (command != nullptr && (!seen_cmd_ || command->header.stamp_ns != seen_cmd_stamp_)) {
    seen_cmd_ = true;
    seen_cmd_stamp_ = command->header.stamp_ns;
    if (accept_command(now_ns, *command)) {
      good_cmd_ = *command;  // fixed capacity: no allocation
      have_good_cmd_ = true;
    }
  }
  double gamma_cmd = last_gamma_cmd_;
  std::uint8_t mode = kSteeringFallback;
  bool from_plan = false;
  if (have_good_cmd_) {
    const double cage = age_s(now_ns, good_cmd_.header.stamp_ns);
    const int j = static_cast<int>(std::lround(std::max(cage, 0.0) / ts));
    if (j < good_cmd_.plan.size()) {
      gamma_cmd = good_cmd_.plan[j];
      from_plan = true;
      if (cage <= cascade_.guidance_timeout_s && (real || bridged)) mode = kSteeringNormal;
    }
  }
  if (from_plan) {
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
  // Ground protection: priority over the command (header).
  if (cascade_.min_elevation_rad > 0.0) {
    const double vr = anchor_r_ > 0.0 ? std::max(anchor_v_, 0.0) / anchor_r_ : 0.0;
    // The gain of the turn up: the model's; under the cautious start, before the first
    // accepted identification, the weakest of the plausible range if that is weaker.
    const double k_up =
        cascade_.cautious_start && !params_identified_
            ? std::min(std::fabs(params_.K), std::fabs(cautious_model(cascade_).K_weakest))
            : std::fabs(params_.K);
    const double w_up =
        std::max(cascade_.ground_turn_authority * k_up * smith_settings_.delta_max, 1e-3);
    // The heading once the inputs sent have acted (the sum the Smith predictor adds, eq. 5).
    double pending = 0.0;
    for (int i = 0; i < smith_.delay_samples(); ++i) pending += smith_.applied_increment(i);
    // The actuator's ramp to the full turn up (delta of the sign that turns gamma towards
    // 0: K delta gamma < 0), the last input acting meanwhile.
    const double last = smith_.last_delta();
    const double d_up = -std::copysign(smith_settings_.delta_max, params_.K * gamma_used);
    const double ramp = smith_settings_.delta_rate_max > 0.0
                            ? std::fabs(d_up - last) / smith_settings_.delta_rate_max
                            : 0.0;
    const double g_start = gamma_used + pending + 0.5 * params_.K * last * ramp;
    const double lowest =
        predicted_lowest_elevation(pred_.theta, gamma_used, g_start, vr, params_.t_d + ramp, w_up);
    const double zenith = cascade_.safe_heading_rad;
    if (lowest < cascade_.min_elevation_rad) {
      if (!ground_protecting_) {
        // The direction of the turn up is latched: the short way from the heading the turn
        // begins with (a kite heading straight down would otherwise flip between the two).
        ground_turn_dir_ = model::wrap_pi(zenith - g_start) >= 0.0 ? 1.0 : -1.0;
      }
      ground_protecting_ = true;
    } else if (lowest > cascade_.min_elevation_rad + cascade_.ground_release_rad) {
      ground_protecting_ = false;
    }
    if (ground_protecting_) {
      ++counters_.ground_protect;
      // Towards the zenith from the Smith prediction (the error the predictor sees stays
      // below pi: never the long way): the short way when it agrees with the latched
      // direction or is small, else on in the latched direction.
      const double g_hat = gamma_used + pending;
      const double e = model::wrap_pi(zenith - g_hat);
      const double step = (e * ground_turn_dir_ >= 0.0 || std::fabs(e) < 1.0)
                              ? std::clamp(e, -2.0, 2.0)
                              : 2.0 * ground_turn_dir_;
      gamma_cmd = model::wrap_pi(g_hat + step);
      fallback_turning_ = false;
    }
  }
  if (bridged) ++counters_.bridged;
  if (!real && !bridged) ++counters_.predicted_fallback;
  out_.mode = mode;
  out_.gamma_cmd = gamma_cmd;
  const double dither = real || bridged ? excitation(cascade_, now_ns) : 0.0;
  out_.delta = smith_.step(gamma_cmd, gamma_used, dither);
  out_.gamma_predicted = smith_.prediction();
  last_gamma_cmd_ = gamma_cmd;
  return out_;
}

}  // namespace kite::cascade
