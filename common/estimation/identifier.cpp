#include "estimation/identifier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace kite::estimation {

namespace {
constexpr double kNsToS = 1e-9;
}  // namespace

IdentifierSample make_identifier_sample(const KiteStateEstimate& e, double delta_applied) noexcept {
  IdentifierSample s;
  s.stamp_ns = e.stamp_ns;
  s.seq = e.seq;
  s.theta = e.theta;
  s.phi = e.phi;
  s.r = e.r;
  s.v_theta_phi = e.v_theta_phi;
  s.gamma = e.gamma;
  s.delta = delta_applied;
  s.valid = e.status == EstimateStatus::kOk || e.status == EstimateStatus::kDegraded;
  return s;
}

const char* to_string(RejectReason r) {
  switch (r) {
    case RejectReason::kNone:
      return "none";
    case RejectReason::kTooFewSamples:
      return "too_few_samples";
    case RejectReason::kLowExcitation:
      return "low_excitation";
    case RejectReason::kLowSpeed:
      return "low_speed";
    case RejectReason::kIllConditioned:
      return "ill_conditioned";
    case RejectReason::kPoorFit:
      return "poor_fit";
    case RejectReason::kFlatMinimum:
      return "flat_minimum";
    case RejectReason::kDelayAtBound:
      return "delay_at_bound";
    case RejectReason::kGainOutOfRange:
      return "gain_out_of_range";
    case RejectReason::kGapInWindow:
      return "gap_in_window";
  }
  return "unknown";
}

OnlineIdentifier::OnlineIdentifier(const IdentifierSettings& settings) : settings_(settings) {
  const auto& s = settings_;
  lag_ = std::max(1, static_cast<int>(std::lround(s.increment_horizon_s / s.ts)));
  // Room for one window plus the history the delayed regressors reach back into, with 50 %
  // slack for stamps closer than ts.
  const double span =
      s.window_max_s + s.delay_max + s.increment_horizon_s + (s.chord_half_span + 4) * s.ts + 1.0;
  const auto cap = static_cast<std::size_t>(std::ceil(1.5 * span / s.ts));
  ring_.resize(cap);
  t_.resize(cap);
  d_cum_.resize(cap);
  gam_.resize(cap);
  ok_.resize(cap);
  d_grid_.resize(cap);
  g_grid_.resize(cap);
  x_grid_.resize(cap);
  grid_inv_prefix_.resize(cap + 1);
  grid_gap_prefix_.resize(cap + 1);
  w_grid_.resize(cap);
  y_grid_.resize(cap);
  const auto n_delays =
      static_cast<std::size_t>(std::floor((s.delay_max - s.delay_min) / s.ts + 0.5)) + 1;
  ssr_.resize(n_delays);
  ssr_sorted_.resize(n_delays);
  est_.p = s.initial;
  phi_c_ = s.center_azimuth;
}

void OnlineIdentifier::reset() noexcept {
  head_ = size_ = 0;
  side_ = 0;
  crossings_ = 0;
  crossing_stamp_[0] = crossing_stamp_[1] = 0;
  last_attempt_ns_ = 0;
  last_stamp_ns_ = 0;
}

const OnlineIdentifier::Entry& OnlineIdentifier::at(std::size_t i) const noexcept {
  const std::size_t cap = ring_.size();
  return ring_[(head_ + cap - size_ + i) % cap];
}

IdentifierEvent OnlineIdentifier::update(const IdentifierSample& in) noexcept {
  const auto& s = settings_;
  if (size_ > 0 && in.stamp_ns <= last_stamp_ns_) {
    ++rejected_samples_;
    return IdentifierEvent::kNone;
  }
  Entry e{in.stamp_ns, in.seq,   in.theta, in.phi,   in.r, in.v_theta_phi,
          in.gamma,    in.delta, 0.0,      in.valid, false};
  const bool finite = std::isfinite(in.theta) && std::isfinite(in.phi) && std::isfinite(in.r) &&
                      std::isfinite(in.v_theta_phi) && std::isfinite(in.gamma) &&
                      std::isfinite(in.delta);
  if (!finite) {
    // Keep the time line, but carry the last values so that nothing non-finite enters a sum.
    ++rejected_samples_;
    const Entry prev = size_ > 0 ? at(size_ - 1) : Entry{0, 0, 0, 0, 1, 0, 0, 0, 0, false, false};
    e = prev;
    e.stamp_ns = in.stamp_ns;
    e.seq = in.seq;
    e.valid = false;
  }
  ring_[head_] = e;
  head_ = (head_ + 1) % ring_.size();
  size_ = std::min(size_ + 1, ring_.size());
  // Zero-phase chord heading of the sample m back, eq. (2) on the centred difference of the
  // positions m samples either side of it.
  const auto m = static_cast<std::size_t>(s.chord_half_span);
  if (size_ > 2 * m) {
    const Entry& a = at(size_ - 1 - 2 * m);
    Entry& mid = ring_[(head_ + ring_.size() - 1 - m) % ring_.size()];
    const Entry& c = at(size_ - 1);
    const double north = c.theta - a.theta;
    const double east = std::cos(mid.theta) * (c.phi - a.phi);
    const double dt = static_cast<double>(c.stamp_ns - a.stamp_ns) * kNsToS;
    mid.chord = std::atan2(east, north);
    mid.chord_ok =
        a.valid && mid.valid && c.valid && std::hypot(north, east) >= s.min_chord_rate * dt;
  }
  if (last_attempt_ns_ == 0) last_attempt_ns_ = in.stamp_ns;
  last_stamp_ns_ = in.stamp_ns;

  // Half cycles: the azimuth leaves the hysteresis band around phi_c on the other side.
  bool crossing = false;
  if (e.valid) {
    if (s.center_time_constant_s > 0.0 && size_ > 1) {
      const double dt = static_cast<double>(in.stamp_ns - at(size_ - 2).stamp_ns) * kNsToS;
      phi_c_ += std::min(1.0, dt / s.center_time_constant_s) * (e.phi - phi_c_);
    }
    const double dphi = e.phi - phi_c_;
    const int side =
        dphi > s.crossing_hysteresis ? 1 : (dphi < -s.crossing_hysteresis ? -1 : side_);
    crossing = side_ != 0 && side != side_;
    side_ = side;
  }
  const auto window_ns = static_cast<std::uint64_t>(s.window_max_s * 1e9);
  const std::uint64_t earliest = in.stamp_ns > window_ns ? in.stamp_ns - window_ns : 0;
  if (crossing) {
    ++crossings_;
    const std::uint64_t from = crossings_ >= 3 ? std::max(crossing_stamp_[0], earliest) : earliest;
    crossing_stamp_[0] = crossing_stamp_[1];
    crossing_stamp_[1] = in.stamp_ns;
    last_attempt_ns_ = in.stamp_ns;
    return identify(from);
  }
  if (s.fallback_period_s > 0.0 &&
      static_cast<double>(in.stamp_ns - last_attempt_ns_) * kNsToS > s.fallback_period_s) {
    last_attempt_ns_ = in.stamp_ns;
    const auto fb_ns = static_cast<std::uint64_t>(s.fallback_period_s * 1e9);
    return identify(std::max(earliest, in.stamp_ns > fb_ns ? in.stamp_ns - fb_ns : 0));
  }
  return IdentifierEvent::kNone;
}

IdentifierEvent OnlineIdentifier::identify_now(double window_s) noexcept {
  if (size_ == 0 || !(window_s > 0.0)) return IdentifierEvent::kNone;
  const auto w_ns = static_cast<std::uint64_t>(std::min(window_s, settings_.window_max_s) * 1e9);
  return identify(last_stamp_ns_ > w_ns ? last_stamp_ns_ - w_ns : 0);
}

double OnlineIdentifier::fit_at(double shift, double& k, double& b) const noexcept {
  // x_i = increment of the cumulative input delayed by `shift` grid steps; a fractional shift
  // interpolates linearly, which is exact for the piecewise-linear cumulative input.
  const int s0 = static_cast<int>(std::floor(shift));
  const double f = shift - s0, g = 1.0 - f;
  // Contiguous over the row range with 0/1 weights, so that the loop vectorises.
  const double* xg = x_grid_.data() - s0;
  const double* w = w_grid_.data();
  const double* y = y_grid_.data();
  // Four partial sums break the dependency chain of the additions (fixed order: the result
  // stays bit-for-bit reproducible).
  double sxx[4] = {0, 0, 0, 0}, sx[4] = {0, 0, 0, 0}, sxy[4] = {0, 0, 0, 0};
  int j = row_lo_;
  for (; j + 4 <= row_hi_; j += 4) {
    for (int u = 0; u < 4; ++u) {
      const double x = g * xg[j + u] + f * xg[j + u - 1];
      const double wx = w[j + u] * x;
      sxx[u] += wx * x;
      sx[u] += wx;
      sxy[u] += x * y[j + u];  // y is zero outside the rows
    }
  }
  for (; j < row_hi_; ++j) {
    const double x = g * xg[j] + f * xg[j - 1];
    const double wx = w[j] * x;
    sxx[0] += wx * x;
    sx[0] += wx;
    sxy[0] += x * y[j];
  }
  const double sxx_t = (sxx[0] + sxx[1]) + (sxx[2] + sxx[3]);
  const double sx_t = (sx[0] + sx[1]) + (sx[2] + sx[3]);
  const double sxy_t = (sxy[0] + sxy[1]) + (sxy[2] + sxy[3]);
  const auto nr = static_cast<int>(rows_count_);
  const double n = nr;
  if (settings_.fit_bias) {
    // y = K x + c with the intercept c = b L per increment.
    const double det = n * sxx_t - sx_t * sx_t;
    if (!(det > 1e-9 * n * sxx_t)) {
      k = b = std::numeric_limits<double>::quiet_NaN();
      return std::numeric_limits<double>::infinity();
    }
    k = (n * sxy_t - sx_t * sy_) / det;
    const double c = (sy_ - k * sx_t) / n;
    b = c / (lag_ * settings_.ts);
    return std::max(0.0, syy_ - k * sxy_t - c * sy_);
  }
  if (!(sxx_t > 0.0)) {
    k = b = std::numeric_limits<double>::quiet_NaN();
    return std::numeric_limits<double>::infinity();
  }
  k = sxy_t / sxx_t;
  b = 0.0;
  return std::max(0.0, syy_ - k * sxy_t);
}

IdentifierEvent OnlineIdentifier::identify(std::uint64_t from_stamp_ns) noexcept {
  const auto& s = settings_;
  ++est_.attempt_count;
  est_.last_attempt_accepted = false;
  IdentificationStats st;
  auto reject = [&](RejectReason r) {
    st.reason = r;
    est_.last = st;
    return IdentifierEvent::kRejected;
  };
  if (size_ < 3) return reject(RejectReason::kTooFewSamples);

  // 1. Copy the window and the history its delayed regressors need: sample times, cumulative
  //    input D (exact integral of the zero-order-hold delta) and the unwrapped heading.
  const double back = s.delay_max + s.increment_horizon_s + (s.chord_half_span + 3) * s.ts;
  const auto back_ns = static_cast<std::uint64_t>(back * 1e9);
  const std::uint64_t copy_from = from_stamp_ns > back_ns ? from_stamp_ns - back_ns : 0;
  std::size_t first = 0;
  while (first + 1 < size_ && at(first).stamp_ns < copy_from) ++first;
  n_ = static_cast<int>(size_ - first);
  const std::uint64_t t0_ns = at(first).stamp_ns;
  const int m =
      static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(s.chord_half_span), size_));
  double gam_prev = 0.0, raw_prev = 0.0;
  bool have_prev = false;
  d_cum_[0] = 0.0;
  for (int j = 0; j < n_; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    const Entry& e = at(first + ju);
    t_[ju] = static_cast<double>(e.stamp_ns - t0_ns) * kNsToS;
    if (j > 0) d_cum_[ju] = d_cum_[ju - 1] + at(first + ju - 1).delta * (t_[ju] - t_[ju - 1]);
    // Heading of sample j, eq. (2): zero-phase chord (computed when sample j + m arrived) or
    // the estimate. The newest m samples have no chord yet.
    bool ok = e.valid;
    double raw = e.gamma;
    if (s.heading_source == HeadingSource::kChord) {
      ok = e.chord_ok && j + m < n_;
      raw = e.chord;
    }
    // Unwrapped heading; a sample without heading holds the last one and is marked, so that
    // no increment spans it (the turn across it is unknown, up to 2 pi).
    if (ok) {
      gam_prev = have_prev ? gam_prev + model::wrap_pi(raw - raw_prev) : raw;
      raw_prev = raw;
      have_prev = true;
    }
    gam_[ju] = gam_prev;
    ok_[ju] = ok ? 1 : 0;
  }

  // 2. Resample on a uniform grid of step ts, so that every candidate delay is a shift of one
  //    precomputed regressor sequence X[j] = D(tau_j) - D(tau_j - L). A grid point has a
  //    heading when both neighbouring samples have one and are at most max_bracket apart.
  const double ts = s.ts;
  const double max_bracket = 5.0 * ts;
  const std::size_t cap = x_grid_.size();
  auto n_grid = static_cast<std::size_t>(std::floor(t_[static_cast<std::size_t>(n_ - 1)] / ts)) + 1;
  const double tau0 =
      t_[static_cast<std::size_t>(n_ - 1)] - static_cast<double>(std::min(n_grid, cap) - 1) * ts;
  n_grid = std::min(n_grid, cap);
  {
    int p = 0;
    int inv = 0, gap = 0;
    grid_inv_prefix_[0] = 0;
    grid_gap_prefix_[0] = 0;
    for (std::size_t j = 0; j < n_grid; ++j) {
      const double tau = tau0 + static_cast<double>(j) * ts;
      while (p + 2 < n_ && t_[static_cast<std::size_t>(p) + 1] <= tau) ++p;
      const auto pu = static_cast<std::size_t>(p);
      const double span = t_[pu + 1] - t_[pu];
      const double f = std::clamp((tau - t_[pu]) / span, 0.0, 1.0);
      d_grid_[j] = d_cum_[pu] + f * (d_cum_[pu + 1] - d_cum_[pu]);
      g_grid_[j] = gam_[pu] + f * (gam_[pu + 1] - gam_[pu]);
      const bool ok = ok_[pu] && ok_[pu + 1] && span <= max_bracket;
      inv += ok ? 0 : 1;
      gap += span <= max_bracket ? 0 : 1;
      grid_inv_prefix_[j + 1] = inv;
      grid_gap_prefix_[j + 1] = gap;
    }
  }
  for (std::size_t j = 0; j < n_grid; ++j) {
    x_grid_[j] = j >= static_cast<std::size_t>(lag_)
                     ? d_grid_[j] - d_grid_[j - static_cast<std::size_t>(lag_)]
                     : 0.0;
  }

  // 3. Regression rows: inside the window, a full increment with a heading at every grid
  //    point, and the delayed regressor defined for every candidate delay (+1 for the
  //    sub-step interpolation).
  const int shift_min = static_cast<int>(std::lround(s.delay_min / ts));
  const int n_delays = static_cast<int>(ssr_.size());
  const int shift_max = shift_min + n_delays;  // + 1 spare step
  const double t_from = static_cast<double>(std::max(from_stamp_ns, t0_ns) - t0_ns) * kNsToS;
  {
    // A gap anywhere in the window or in the input history its delays reach back into.
    std::size_t j_from = 0;
    while (j_from < n_grid && tau0 + static_cast<double>(j_from) * ts < t_from) ++j_from;
    const auto back_steps = static_cast<std::size_t>(shift_max + 1 + lag_);
    const std::size_t lo = j_from > back_steps ? j_from - back_steps : 0;
    if (grid_gap_prefix_[n_grid] != grid_gap_prefix_[lo]) {
      return reject(RejectReason::kGapInWindow);
    }
  }
  rows_count_ = 0;
  sy_ = syy_ = 0.0;
  row_lo_ = row_hi_ = 0;
  for (std::size_t j = 0; j < n_grid; ++j) {
    const auto ji = static_cast<int>(j);
    w_grid_[j] = 0.0;
    y_grid_[j] = 0.0;
    if (tau0 + static_cast<double>(j) * ts < t_from) continue;
    if (ji - shift_max - 1 < lag_) continue;
    if (grid_inv_prefix_[j + 1] != grid_inv_prefix_[j - static_cast<std::size_t>(lag_)]) continue;
    // The delayed input increment, for every candidate shift in [shift_min, shift_max + 1],
    // reaches the grid points [j - shift_max - 1 - lag, j - shift_min]: none in a gap.
    if (grid_gap_prefix_[j - static_cast<std::size_t>(shift_min) + 1] !=
        grid_gap_prefix_[j - static_cast<std::size_t>(shift_max + 1 + lag_)]) {
      continue;
    }
    const double y = g_grid_[j] - g_grid_[j - static_cast<std::size_t>(lag_)];
    if (rows_count_ == 0) row_lo_ = ji;
    row_hi_ = ji + 1;
    w_grid_[j] = 1.0;
    y_grid_[j] = y;
    ++rows_count_;
    sy_ += y;
    syy_ += y * y;
  }
  // Statistics of the raw samples over the rows' time span.
  st.rows = static_cast<int>(rows_count_);
  if (rows_count_ > 0) {
    const double ta = tau0 + row_lo_ * ts - s.increment_horizon_s;
    const double tb = tau0 + (row_hi_ - 1) * ts;
    st.window_s = tb - ta;
    double sum_d = 0, sum_d2 = 0, sum_v = 0, sum_r = 0;
    int cnt = 0;
    for (int j = 0; j < n_; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      if (t_[ju] < ta || t_[ju] > tb) continue;
      const Entry& e = at(first + ju);
      sum_d += e.delta;
      sum_d2 += e.delta * e.delta;
      if (e.valid) {
        sum_v += e.v;
        sum_r += e.r;
        ++cnt;
      }
    }
    int total = 0;
    for (int j = 0; j < n_; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      if (t_[ju] >= ta && t_[ju] <= tb) ++total;
    }
    const double nt = std::max(1, total);
    st.excitation = std::sqrt(std::max(0.0, sum_d2 / nt - (sum_d / nt) * (sum_d / nt)));
    st.mean_v = cnt > 0 ? sum_v / cnt : 0.0;
    st.mean_r = cnt > 0 ? sum_r / cnt : 0.0;
  }
  const double syy_c =
      syy_ - (rows_count_ > 0 ? sy_ * sy_ / static_cast<double>(rows_count_) : 0.0);
  if (rows_count_ < 10 || st.window_s < s.window_min_s ||
      static_cast<double>(rows_count_) * ts < 0.5 * s.window_min_s) {
    return reject(RejectReason::kTooFewSamples);
  }
  if (st.mean_v < s.min_speed) return reject(RejectReason::kLowSpeed);
  if (st.excitation < s.min_delta_std) return reject(RejectReason::kLowExcitation);

  // 4. Residual over the delay grid, O(rows) per candidate.
  const auto nd = static_cast<std::size_t>(n_delays);
  st.delays = n_delays;
  std::size_t best = 0;
  double k = 0, b = 0;
  for (std::size_t q = 0; q < nd; ++q) {
    ssr_[q] = fit_at(static_cast<double>(shift_min) + static_cast<double>(q), k, b);
    if (ssr_[q] < ssr_[best]) best = q;
  }
  if (!std::isfinite(ssr_[best])) return reject(RejectReason::kIllConditioned);
  std::copy(ssr_.begin(), ssr_.end(), ssr_sorted_.begin());
  std::nth_element(ssr_sorted_.begin(), ssr_sorted_.begin() + static_cast<long>(nd / 2),
                   ssr_sorted_.end());
  const double median = ssr_sorted_[nd / 2];
  double shift = static_cast<double>(shift_min) + static_cast<double>(best);
  const bool at_bound = best == 0 || best + 1 == nd;
  if (!at_bound) {
    // Parabola through the minimum and its neighbours: sub-step delay.
    const double a = ssr_[best - 1], c = ssr_[best + 1], m0 = ssr_[best];
    const double den = a - 2.0 * m0 + c;
    if (den > 0.0) shift += std::clamp(0.5 * (a - c) / den, -0.5, 0.5);
  }
  const double ssr = fit_at(shift, k, b);
  const double d_best = shift * ts;
  st.K = k;
  st.t_d = d_best;
  st.bias = b;
  st.r2 = syy_c > 0.0 ? 1.0 - ssr / syy_c : 0.0;
  st.sharpness = median > 0.0 ? std::min(1.0, ssr / median) : 1.0;
  st.residual_rms = std::sqrt(ssr / static_cast<double>(rows_count_));
  if (!std::isfinite(ssr) || !std::isfinite(k)) return reject(RejectReason::kIllConditioned);
  if (st.r2 < s.min_r2) return reject(RejectReason::kPoorFit);
  if (st.sharpness > s.max_sharpness) return reject(RejectReason::kFlatMinimum);
  if (at_bound) return reject(RejectReason::kDelayAtBound);
  if (std::abs(k) < s.k_abs_min || std::abs(k) > s.k_abs_max) {
    return reject(RejectReason::kGainOutOfRange);
  }

  const Entry& last = at(size_ - 1);
  est_.p.K = k;
  est_.p.t_d = d_best;
  est_.p.v = st.mean_v;
  est_.p.r = st.mean_r;
  est_.quality = std::clamp(st.r2, 0.0, 1.0) * std::clamp(1.0 - st.sharpness, 0.0, 1.0);
  est_.valid = true;
  ++est_.update_count;
  est_.stamp_ns = last.stamp_ns;
  est_.seq = last.seq;
  est_.last_attempt_accepted = true;
  est_.last = st;
  return IdentifierEvent::kUpdated;
}

}  // namespace kite::estimation
