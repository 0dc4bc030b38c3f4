#include "tracking/hold_plan.hpp"

#include "model/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace kite::tracking {

bool compute_hold_plan(const SmithPredictor& smith, const HoldPlanStart& start,
                       HoldPlan* out) noexcept {
  out->points = 0;
  out->period_s = kHoldPlanPeriodS;
  const SmithSettings& s = smith.settings();
  const double ts = s.ts;
  const int d = smith.delay_samples();
  const int per_point = std::max(1, static_cast<int>(std::lround(kHoldPlanPeriodS / ts)));
  if (!std::isfinite(start.gamma) || !std::isfinite(start.gravity_turn) ||
      !std::isfinite(start.safe_heading) || d < 0 || d > kHoldPlanMaxDelay) {
    return false;
  }
  out->period_s = per_point * ts;
  const double k_ts = smith.parameters().K * ts;
  const double c0 = smith.gain_in_use();
  const double rate_step = s.delta_rate_max > 0.0 ? s.delta_rate_max * ts : 1e300;
  // q(j): the model heading increment over period j from now (k to k+1 is period 0), the
  // input delta_{k+j-d}: for j <= d already sent (age d - j), later ones chosen here.
  constexpr int kRing = kHoldPlanMaxDelay + 2;
  std::array<double, kRing> q{};
  for (int j = 0; j <= d; ++j) q[static_cast<std::size_t>(j)] = smith.applied_increment(d - j);
  auto at = [&](int j) -> double& { return q[static_cast<std::size_t>(j % kRing)]; };
  double pending = 0.0;  // sum of q(m .. m+d-1), for m = 1
  for (int j = 1; j <= d; ++j) pending += at(j);
  double gamma = start.gamma;
  double delta = smith.last_delta();
  out->delta[0] = delta;
  const int steps = (kHoldPlanPoints - 1) * per_point;
  for (int m = 1; m <= steps; ++m) {
    gamma += at(m - 1) + start.gravity_turn * std::sin(gamma) * ts;  // heading at k+m
    // eq. (5), plus the turn of gravity over the delay (to first order), so that the loop
    // settles on the safe heading itself and not beside it.
    const double gamma_hat = gamma + pending + start.gravity_turn * std::sin(gamma) * d * ts;
    double u =
        std::clamp(c0 * model::wrap_pi(start.safe_heading - gamma_hat), -s.delta_max, s.delta_max);
    u = std::clamp(u, delta - rate_step, delta + rate_step);
    delta = u;
    at(m + d) = k_ts * delta;
    pending += at(m + d) - at(m);
    if (m % per_point == 0) out->delta[static_cast<std::size_t>(m / per_point)] = delta;
  }
  out->gamma_start = start.gamma;
  out->gamma_end = model::wrap_pi(gamma);
  out->points = kHoldPlanPoints;
  return true;
}

}  // namespace kite::tracking
