#include "tracking/smith_predictor.hpp"

#include "model/kinematics.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>

namespace kite::tracking {
namespace {

using param::range_error;

int samples(double t, double ts) { return static_cast<int>(std::lround(t / ts)); }

}  // namespace

std::string SmithParams::validate(const SmithSettings& s) const {
  if (!std::isfinite(K) || K == 0.0) return range_error("K", K, "finite, non-zero rad/(s m)");
  if (!std::isfinite(t_d) || t_d < 0.0 || t_d > s.t_d_max) {
    return range_error("t_d", t_d, "[0, t_d_max] s");
  }
  if (!std::isfinite(C0) || C0 * K <= 0.0) {
    return range_error("C0", C0, "finite with the sign of K (C0 K > 0)");
  }
  return {};
}

SmithPredictor::SmithPredictor(const SmithSettings& settings, const SmithParams& params)
    : settings_(settings), params_(params) {
  assert(settings_.validate().empty());
  if (!settings_.validate().empty()) settings_ = SmithSettings{};
  assert(params_.validate(settings_).empty());
  if (!params_.validate(settings_).empty()) params_ = SmithParams{};
  inc_.assign(static_cast<std::size_t>(samples(settings_.t_d_max, settings_.ts)) + 1U, 0.0);
  d_target_ = samples(params_.t_d, settings_.ts);
  d_ = d_target_;
  d_step_ = settings_.delay_slew_rate > 0.0 ? settings_.delay_slew_rate : 1e9;
  c0_ = params_.C0;
}

bool SmithPredictor::set_parameters(const SmithParams& params) noexcept {
  // validate() builds a string only on failure; keep the hot path free of it.
  const bool ok = std::isfinite(params.K) && params.K != 0.0 && std::isfinite(params.t_d) &&
                  params.t_d >= 0.0 && params.t_d <= settings_.t_d_max &&
                  std::isfinite(params.C0) && params.C0 * params.K > 0.0;
  if (!ok) return false;
  const int ramp_steps = static_cast<int>(std::ceil(settings_.gain_ramp_time / settings_.ts));
  c0_step_ = ramp_steps > 0 ? std::abs(params.C0 - c0_) / ramp_steps : 0.0;
  if (ramp_steps == 0) c0_ = params.C0;
  params_ = params;
  d_target_ = std::min(samples(params.t_d, settings_.ts), static_cast<int>(inc_.size()) - 1);
  return true;
}

void SmithPredictor::reset() noexcept {
  std::fill(inc_.begin(), inc_.end(), 0.0);
  head_ = 0;
  d_ = d_target_;
  delta_prev_ = 0.0;
  gamma_hat_ = 0.0;
}

double SmithPredictor::limit(double delta_raw) noexcept {
  double delta = std::clamp(delta_raw, -settings_.delta_max, settings_.delta_max);
  if (settings_.delta_rate_max > 0.0) {
    const double step = settings_.delta_rate_max * settings_.ts;
    delta = std::clamp(delta, delta_prev_ - step, delta_prev_ + step);
  }
  if (delta != delta_raw) ++saturated_;
  return delta;
}

void SmithPredictor::push(double delta) noexcept {
  const int cap = static_cast<int>(inc_.size());
  head_ = (head_ + 1) % cap;
  inc_[static_cast<std::size_t>(head_)] = params_.K * settings_.ts * delta;
  delta_prev_ = delta;
}

double SmithPredictor::apply(double delta_raw) noexcept {
  const double delta = limit(std::isfinite(delta_raw) ? delta_raw : 0.0);
  push(delta);
  return delta;
}

double SmithPredictor::acting_increment(int periods_ago) const noexcept {
  // Pre-push indexing: age 0 is delta_{k-1}; the input acting from k-1-p to k-p with delay
  // d is delta_{k-1-p-d}, age d + p (a fractional d splits it between two inputs).
  const int cap = static_cast<int>(inc_.size());
  const int whole = static_cast<int>(d_);
  const double part = d_ - whole;
  auto at = [&](int age) {
    return age < cap ? inc_[static_cast<std::size_t>((head_ - age + cap) % cap)] : 0.0;
  };
  const int age = whole + periods_ago;
  return (1.0 - part) * at(age) + part * at(age + 1);
}

double SmithPredictor::applied_increment(int age) const noexcept {
  const int cap = static_cast<int>(inc_.size());
  if (age < 0 || age >= cap) return 0.0;
  return inc_[static_cast<std::size_t>((head_ - age + cap) % cap)];
}

double SmithPredictor::acting_increments(int n) const noexcept {
  double sum = 0.0;
  for (int p = 0; p < n; ++p) sum += acting_increment(p);
  return sum;
}

double SmithPredictor::step(double gamma_cmd, double gamma_measured, double offset) noexcept {
  d_ = std::clamp(static_cast<double>(d_target_), d_ - d_step_, d_ + d_step_);
  c0_ = std::clamp(params_.C0, c0_ - c0_step_, c0_ + c0_step_);
  if (!std::isfinite(gamma_cmd) || !std::isfinite(gamma_measured)) {
    ++rejected_;
    const double delta = limit(0.0);
    push(delta);
    return delta;
  }
  // Sum of the increments of the last d applied inputs: G0 (1 - e^{-s t_d}) delta.
  // With a fractional d_eff (while the delay slews) the oldest one counts in part.
  const int cap = static_cast<int>(inc_.size());
  const int whole = static_cast<int>(d_);
  double pending = 0.0;
  for (int i = 0; i < whole; ++i) {
    pending += inc_[static_cast<std::size_t>((head_ - i + cap) % cap)];
  }
  const double part = d_ - whole;
  if (part > 0.0 && whole < cap) {
    pending += part * inc_[static_cast<std::size_t>((head_ - whole + cap) % cap)];
  }
  gamma_hat_ = gamma_measured + pending;
  // wrap_pi: gamma is measured in (-pi, pi]; the error is the short way round.
  const double delta =
      limit(c0_ * model::wrap_pi(gamma_cmd - gamma_hat_) + (std::isfinite(offset) ? offset : 0.0));
  push(delta);
  return delta;
}

}  // namespace kite::tracking
