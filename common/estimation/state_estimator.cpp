#include "estimation/state_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "model/kinematics.hpp"

namespace kite::estimation {

namespace {

constexpr double kNsToS = 1e-9;
constexpr double kMinCosTheta = 0.05;  // theta within 2.9 deg of the zenith

bool finite_in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

// Constant-acceleration transition and white-jerk process noise over dt (Bar-Shalom,
// "Estimation with Applications to Tracking and Navigation", sec. 6.2.3).
template <class Vec, class Mat>
void predict_ca(Vec& x, Mat& p, double dt, double q) {
  Mat f = Mat::Identity();
  f(0, 1) = dt;
  f(0, 2) = 0.5 * dt * dt;
  f(1, 2) = dt;
  const double dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt, dt5 = dt4 * dt;
  Mat qm;
  qm << dt5 / 20.0, dt4 / 8.0, dt3 / 6.0,  //
      dt4 / 8.0, dt3 / 3.0, dt2 / 2.0,     //
      dt3 / 6.0, dt2 / 2.0, dt;
  x = f * x;
  p = f * p * f.transpose() + q * qm;
}

// Constant-velocity transition and white-acceleration process noise over dt.
template <class Vec, class Mat>
void predict_cv(Vec& x, Mat& p, double dt, double q) {
  Mat f = Mat::Identity();
  f(0, 1) = dt;
  Mat qm;
  qm << dt * dt * dt / 3.0, dt * dt / 2.0, dt * dt / 2.0, dt;
  x = f * x;
  p = f * p * f.transpose() + q * qm;
}

// Innovation z - x0 and its variance p00 + sigma^2.
template <class Vec, class Mat>
double innovation_ratio2(const Vec& x, const Mat& p, double z, double sigma) {
  const double nu = z - x(0);
  return nu * nu / (p(0, 0) + sigma * sigma);
}

// Scalar position measurement: H = [1 0 ...].
template <class Vec, class Mat>
void correct_scalar(Vec& x, Mat& p, double z, double sigma) {
  const double s = p(0, 0) + sigma * sigma;
  const Vec k = p.col(0) / s;
  x += k * (z - x(0));
  p -= k * k.transpose() * s;
  p = 0.5 * (p + p.transpose()).eval();
}

}  // namespace

const char* to_string(EstimateStatus s) {
  switch (s) {
    case EstimateStatus::kInitializing:
      return "initializing";
    case EstimateStatus::kOk:
      return "ok";
    case EstimateStatus::kDegraded:
      return "degraded";
    case EstimateStatus::kInvalid:
      return "invalid";
  }
  return "unknown";
}

StateEstimator::StateEstimator(const EstimatorSettings& settings) : settings_(settings) {}

void StateEstimator::reset() noexcept {
  const EstimatorCounters c = est_.counters;
  started_ = false;
  samples_since_start_ = 0;
  consecutive_outliers_ = 0;
  gamma_held_ = 0.0;
  est_ = KiteStateEstimate{};
  est_.counters = c;
}

void StateEstimator::start(const MeasurementSample& m) noexcept {
  const auto& s = settings_;
  // Rates are unknown at start: wide priors that the first ~0.2 s of samples overwrite.
  x_theta_ << m.theta, 0.0, 0.0;
  x_phi_ << m.phi, 0.0, 0.0;
  x_r_ << m.r, 0.0;
  p_theta_ = Vec3(s.sigma_theta * s.sigma_theta, 1.0, 4.0).asDiagonal();
  p_phi_ = Vec3(s.sigma_phi * s.sigma_phi, 1.0, 4.0).asDiagonal();
  p_r_ = Vec2(s.sigma_r * s.sigma_r, 25.0).asDiagonal();
  started_ = true;
  turn_active_ = false;
  last_stamp_ns_ = m.stamp_ns;
  samples_since_start_ = 1;
  consecutive_outliers_ = 0;
}

void StateEstimator::predict(double dt) noexcept {
  predict_ca(x_theta_, p_theta_, dt, settings_.q_angle);
  predict_ca(x_phi_, p_phi_, dt, settings_.q_angle);
  predict_cv(x_r_, p_r_, dt, settings_.q_r);
  if (turn_active_) turn_predict(dt, settings_.q_turn);
}

void StateEstimator::set_steering_model(double K, double t_d) noexcept {
  if (std::isfinite(K) && std::isfinite(t_d) && t_d >= 0.0) {
    steer_K_ = K;
    steer_td_ = t_d;
  }
}

double StateEstimator::delta_at(std::int64_t t_ns) const noexcept {
  // The entry whose interval (previous stamp, its stamp] holds t; beyond the newest the newest
  // is held, before the oldest the oldest.
  if (delta_n_ == 0) return 0.0;
  double d = 0.0;
  for (int i = 0; i < delta_n_; ++i) {  // newest to oldest
    const int j = (delta_head_ - 1 - i + kDeltaHistory) % kDeltaHistory;
    if (static_cast<std::int64_t>(delta_stamp_[j]) < t_ns) return i == 0 ? delta_[j] : d;
    d = delta_[j];
  }
  return d;
}

void StateEstimator::propagate(std::uint64_t to_ns) noexcept {
  const double dt = static_cast<double>(to_ns - last_stamp_ns_) * kNsToS;
  if (dt <= kBridgeFromS) {
    predict(dt);
    return;
  }
  ++est_.counters.bridged;
  after_bridge_ = true;
  if (!turn_active_) {
    // Constant rate: a turn's angular acceleration does not persist over seconds.
    x_theta_(2) = 0.0;
    x_phi_(2) = 0.0;
    predict(dt);
    return;
  }
  // Per-axis covariance over the gap; their means are re-centred on the turn model below.
  predict_ca(x_theta_, p_theta_, dt, settings_.q_angle);
  predict_ca(x_phi_, p_phi_, dt, settings_.q_angle);
  predict_cv(x_r_, p_r_, dt, settings_.q_r);
  // Turn model with eq. (3a): gamma_dot = K delta(t - t_d). Without a steering model (K = 0)
  // the turn rate at the gap's start is held.
  const auto t0 = static_cast<std::int64_t>(last_stamp_ns_);
  const auto td_ns = static_cast<std::int64_t>(std::llround(steer_td_ * 1e9));
  const double b0 = steer_K_ == 0.0 ? x_turn_(3) : 0.0;
  const int n = static_cast<int>(std::ceil(dt / kBridgeStepS - 1e-9));
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const auto tm = t0 + static_cast<std::int64_t>(std::llround((i + 0.5) * h * 1e9));
    x_turn_(3) = steer_K_ * delta_at(tm - td_ns) + b0;
    x_turn_(4) = 0.0;
    // The turn rate comes from the input: its error is a random walk of density q_bridge.
    turn_predict(h, 0.0);
    p_turn_(3, 3) += settings_.q_bridge * h;
  }
  // Re-centre the per-axis filters on the turn-model prediction (eq. 3b, 3c).
  const double th = x_turn_(0), g = x_turn_(2), gd = x_turn_(3), w = x_turn_(5);
  const double ct = std::max(std::cos(th), kMinCosTheta), cg = std::cos(g), sg = std::sin(g);
  const double th_dot = w * cg, ph_dot = w * sg / ct;
  x_theta_ << th, th_dot, -w * sg * gd;
  x_phi_ << x_turn_(1), ph_dot, (w * cg * gd + ph_dot * std::sin(th) * th_dot) / ct;
}

void StateEstimator::turn_start() noexcept {
  // Initial turn state from the per-axis filter, eq. (2) and the rate magnitude.
  const double ct = std::cos(x_theta_(0)), st = std::sin(x_theta_(0));
  const double north = x_theta_(1), east = ct * x_phi_(1);
  const double omega2 = north * north + east * east;
  const double east_dot = ct * x_phi_(2) - st * north * x_phi_(1);
  x_turn_ << x_theta_(0), x_phi_(0), std::atan2(east, north),
      (north * east_dot - east * x_theta_(2)) / omega2, 0.0, std::sqrt(omega2);
  const double var_rate = std::max(p_theta_(1, 1), p_phi_(1, 1));
  p_turn_.setZero();
  p_turn_(0, 0) = p_theta_(0, 0);
  p_turn_(1, 1) = p_phi_(0, 0);
  p_turn_(2, 2) = var_rate / omega2;
  p_turn_(3, 3) = 1.0;
  p_turn_(4, 4) = 4.0;
  p_turn_(5, 5) = var_rate;
  turn_active_ = true;
  turn_nis_mean_ = 2.0;
  ++est_.counters.turn_model_starts;
}

void StateEstimator::turn_predict(double dt, double q_jerk) noexcept {
  // Eq. (3b), (3c) with omega = v/r, heading at the midpoint of the step; the heading itself
  // follows a constant-turn-acceleration model.
  const auto& s = settings_;
  const double th = x_turn_(0), g = x_turn_(2), gd = x_turn_(3), gdd = x_turn_(4), w = x_turn_(5);
  const double dt2 = dt * dt;
  const double gm = g + 0.5 * dt * gd + 0.125 * dt2 * gdd;
  // cos(theta) bounded away from 0: the azimuth rate of (3c) is singular at the zenith.
  const double cg = std::cos(gm), sg = std::sin(gm), ct = std::max(std::cos(th), kMinCosTheta);
  Mat6 f = Mat6::Identity();
  f(0, 2) = -dt * w * sg;
  f(0, 3) = 0.5 * dt * f(0, 2);
  f(0, 4) = 0.125 * dt2 * f(0, 2);
  f(0, 5) = dt * cg;
  f(1, 0) = dt * w * sg * std::sin(th) / (ct * ct);
  f(1, 2) = dt * w * cg / ct;
  f(1, 3) = 0.5 * dt * f(1, 2);
  f(1, 4) = 0.125 * dt2 * f(1, 2);
  f(1, 5) = dt * sg / ct;
  f(2, 3) = dt;
  f(2, 4) = 0.5 * dt2;
  f(3, 4) = dt;
  x_turn_(0) += dt * w * cg;
  x_turn_(1) += dt * w * sg / ct;
  x_turn_(2) = model::wrap_pi(g + dt * gd + 0.5 * dt2 * gdd);
  x_turn_(3) += dt * gdd;
  const double dt3 = dt2 * dt, dt4 = dt3 * dt, dt5 = dt4 * dt;
  Mat6 q = Mat6::Zero();
  q(0, 0) = q(1, 1) = s.q_position * dt;
  Mat3 qg;
  qg << dt5 / 20.0, dt4 / 8.0, dt3 / 6.0,  //
      dt4 / 8.0, dt3 / 3.0, dt2 / 2.0,     //
      dt3 / 6.0, dt2 / 2.0, dt;
  q.block<3, 3>(2, 2) = q_jerk * qg;
  q(5, 5) = s.q_speed * dt;
  p_turn_ = f * p_turn_ * f.transpose() + q;
}

void StateEstimator::turn_correct(const MeasurementSample& m) noexcept {
  const double z[2] = {m.theta, m.phi};
  const double r[2] = {settings_.sigma_theta * settings_.sigma_theta,
                       settings_.sigma_phi * settings_.sigma_phi};
  double nis = 0.0;
  for (int i = 0; i < 2; ++i) {
    const double sv = p_turn_(i, i) + r[i];
    const double nu = z[i] - x_turn_(i);
    nis += nu * nu / sv;
    const Vec6 k = p_turn_.col(i) / sv;
    x_turn_ += k * nu;
    p_turn_ -= k * k.transpose() * sv;
  }
  p_turn_ = 0.5 * (p_turn_ + p_turn_.transpose()).eval();
  x_turn_(2) = model::wrap_pi(x_turn_(2));
  if (x_turn_(5) < 0.0) {
    // (gamma, -omega) and (gamma + pi, omega) are the same motion: keep omega >= 0.
    x_turn_(5) = -x_turn_(5);
    x_turn_(2) = model::wrap_pi(x_turn_(2) + M_PI);
    p_turn_.row(5) *= -1.0;
    p_turn_.col(5) *= -1.0;
  }
  constexpr double kNisAlpha = 0.02;  // running mean over ~0.5 s at 100 Hz
  turn_nis_mean_ += kNisAlpha * (nis - turn_nis_mean_);
}

void StateEstimator::turn_supervise() noexcept {
  const auto& s = settings_;
  if (!s.use_turn_model) return;
  if (turn_active_) {
    if (x_turn_(5) < s.omega_hold || turn_nis_mean_ > s.turn_nis_limit || !x_turn_.allFinite() ||
        !p_turn_.allFinite()) {
      turn_active_ = false;
      ++est_.counters.turn_model_drops;
    }
    return;
  }
  const double omega = std::hypot(x_theta_(1), std::cos(x_theta_(0)) * x_phi_(1));
  if (samples_since_start_ >= s.converge_samples && omega > s.omega_full) turn_start();
}

bool StateEstimator::gate(const MeasurementSample& m) const noexcept {
  const double g = settings_.innovation_gate;
  if (g <= 0.0) return true;
  const double g2 = g * g;
  return innovation_ratio2(x_theta_, p_theta_, m.theta, settings_.sigma_theta) <= g2 &&
         innovation_ratio2(x_phi_, p_phi_, m.phi, settings_.sigma_phi) <= g2 &&
         innovation_ratio2(x_r_, p_r_, m.r, settings_.sigma_r) <= g2;
}

void StateEstimator::correct(const MeasurementSample& m) noexcept {
  correct_scalar(x_theta_, p_theta_, m.theta, settings_.sigma_theta);
  correct_scalar(x_phi_, p_phi_, m.phi, settings_.sigma_phi);
  correct_scalar(x_r_, p_r_, m.r, settings_.sigma_r);
  if (turn_active_) turn_correct(m);
}

const KiteStateEstimate& StateEstimator::update(const MeasurementSample& m, double delta) noexcept {
  auto& c = est_.counters;
  const auto& s = settings_;

  // Steering history (for the dead time of the prediction over gaps), in stamp order.
  const int newest = (delta_head_ - 1 + kDeltaHistory) % kDeltaHistory;
  if (delta_n_ == 0 || m.stamp_ns > delta_stamp_[newest]) {
    delta_stamp_[delta_head_] = m.stamp_ns;
    delta_[delta_head_] = std::isfinite(delta) ? delta : 0.0;
    delta_head_ = (delta_head_ + 1) % kDeltaHistory;
    delta_n_ = std::min(delta_n_ + 1, kDeltaHistory);
  }

  // Sequence gaps are counted whatever the sample's content.
  if (seen_seq_ && m.seq > last_seq_ + 1) c.missing += m.seq - last_seq_ - 1;
  if (!seen_seq_ || m.seq > last_seq_) last_seq_ = m.seq;
  seen_seq_ = true;

  if (started_ && m.stamp_ns <= last_stamp_ns_) {
    ++c.rejected_stamp;
    publish(m, false);
    return est_;
  }
  const bool finite = m.theta_valid && m.phi_valid && m.r_valid && std::isfinite(m.theta) &&
                      std::isfinite(m.phi) && std::isfinite(m.r);
  const bool in_range = finite_in(m.theta, s.theta_min, s.theta_max) &&
                        finite_in(m.phi, s.phi_min, s.phi_max) && finite_in(m.r, s.r_min, s.r_max);
  if (!finite || !in_range) {
    ++(finite ? c.rejected_range : c.rejected_nan);
    // The output is the prediction to this stamp, but the filter's time line stays at the
    // last accepted stamp: the next good sample predicts over the whole interval, and a bad
    // sample with a wrong stamp cannot make good ones stale.
    if (started_) {
      const double dt = static_cast<double>(m.stamp_ns - last_stamp_ns_) * kNsToS;
      if (dt <= s.max_gap_s) {
        const Vec3 xt = x_theta_, xp = x_phi_;
        const Mat3 pt = p_theta_, pp = p_phi_;
        const Vec2 xr = x_r_;
        const Mat2 pr = p_r_;
        const Vec6 xu = x_turn_;
        const Mat6 pu = p_turn_;
        const double gh = gamma_held_;
        const std::uint64_t last = last_stamp_ns_, bridged = c.bridged;
        const bool after_bridge = after_bridge_;
        propagate(m.stamp_ns);
        last_stamp_ns_ = m.stamp_ns;
        publish(m, false);
        c.bridged = bridged;
        after_bridge_ = after_bridge;
        x_theta_ = xt;
        x_phi_ = xp;
        p_theta_ = pt;
        p_phi_ = pp;
        x_r_ = xr;
        p_r_ = pr;
        x_turn_ = xu;
        p_turn_ = pu;
        gamma_held_ = gh;
        last_stamp_ns_ = last;
        return est_;
      }
    }
    publish(m, false);
    if (started_) {
      // Beyond max_gap_s: the held estimate, referred to this (plausible) stamp.
      est_.stamp_ns = m.stamp_ns;
      est_.seq = m.seq;
    }
    return est_;
  }

  if (!started_) {
    start(m);
    publish(m, true);
    return est_;
  }
  const double dt = static_cast<double>(m.stamp_ns - last_stamp_ns_) * kNsToS;
  if (dt > s.max_gap_s) {
    ++c.resets;
    start(m);
    publish(m, true);
    return est_;
  }
  propagate(m.stamp_ns);
  last_stamp_ns_ = m.stamp_ns;
  const bool first_after_bridge = after_bridge_;
  after_bridge_ = false;
  if (!gate(m)) {
    if (first_after_bridge) {
      // The covariance was grown over the gap and the sample still does not fit: the
      // prediction is lost. Restart at the sample.
      ++c.lost;
      ++c.resets;
      start(m);
      publish(m, true);
      return est_;
    }
    ++c.rejected_outlier;
    if (++consecutive_outliers_ >= s.max_consecutive_outliers) {
      // The measurements moved away for good (e.g. a sensor re-zeroed): follow them.
      ++c.resets;
      start(m);
      publish(m, true);
      return est_;
    }
    publish(m, false);
    return est_;
  }
  consecutive_outliers_ = 0;
  correct(m);
  ++samples_since_start_;
  turn_supervise();
  publish(m, true);
  return est_;
}

void StateEstimator::publish(const MeasurementSample& m, bool accepted) noexcept {
  const auto& s = settings_;
  est_.last_sample_accepted = accepted;
  if (accepted) ++est_.counters.accepted;
  if (!started_) {
    est_.status = EstimateStatus::kInvalid;
    est_.quality = 0.0F;
    return;
  }
  // A sample with a bad stamp says nothing about time: keep the last stamp.
  if (m.stamp_ns == last_stamp_ns_) {
    est_.stamp_ns = m.stamp_ns;
    est_.seq = m.seq;
  }
  est_.theta = x_theta_(0);
  est_.theta_dot = x_theta_(1);
  est_.theta_ddot = x_theta_(2);
  est_.phi = x_phi_(0);
  est_.phi_dot = x_phi_(1);
  est_.phi_ddot = x_phi_(2);
  est_.r = x_r_(0);
  est_.r_dot = x_r_(1);

  // Heading, eq. (2). The direction of the velocity is undefined at rest: below omega_hold the
  // last heading is held, up to omega_full the new direction is blended in, so neither noise
  // at low speed nor the return to speed makes the heading jump.
  const double ct = std::cos(est_.theta), st = std::sin(est_.theta);
  est_.turn_model_active = turn_active_;
  if (turn_active_) {
    const double omega = x_turn_(5);
    const double w = std::clamp((omega - s.omega_hold) / (s.omega_full - s.omega_hold), 0.0, 1.0);
    const double gamma = model::wrap_pi(gamma_held_ + w * model::wrap_pi(x_turn_(2) - gamma_held_));
    gamma_held_ = gamma;
    est_.gamma = gamma;
    est_.heading_weight = w;
    est_.theta_dot = omega * std::cos(x_turn_(2));
    est_.phi_dot = omega * std::sin(x_turn_(2)) / std::max(ct, kMinCosTheta);
    est_.gamma_dot = w * x_turn_(3);
    est_.v_theta_phi = est_.r * omega;
    est_.gamma_std = w > 0.0 ? std::min(std::sqrt(p_turn_(2, 2)), M_PI) : M_PI;
  } else {
    heading_from_rates(ct, st);
  }
  const double q = est_.heading_weight * std::max(0.0, 1.0 - est_.gamma_std / 0.3);

  if (samples_since_start_ < s.converge_samples) {
    est_.status = EstimateStatus::kInitializing;
    est_.quality = 0.0F;
  } else {
    est_.status =
        (accepted && est_.heading_weight >= 1.0) ? EstimateStatus::kOk : EstimateStatus::kDegraded;
    est_.quality = static_cast<float>(accepted ? q : 0.5 * q);
  }
}

void StateEstimator::heading_from_rates(double ct, double st) noexcept {
  const auto& s = settings_;
  const double east = ct * est_.phi_dot;  // [rad/s] eastward angular rate on the sphere
  const double north = est_.theta_dot;
  const double omega2 = east * east + north * north;
  const double omega = std::sqrt(omega2);
  const double w = std::clamp((omega - s.omega_hold) / (s.omega_full - s.omega_hold), 0.0, 1.0);
  const double gamma_raw = model::heading(est_.theta, north, est_.phi_dot, gamma_held_, 1e-12);
  const double gamma = model::wrap_pi(gamma_held_ + w * model::wrap_pi(gamma_raw - gamma_held_));
  gamma_held_ = gamma;
  est_.gamma = gamma;
  est_.heading_weight = w;
  est_.v_theta_phi = est_.r * omega;
  if (w > 0.0) {
    // d/dt atan2(east, north) with d(east)/dt = cos(theta) phi_ddot - sin(theta) theta_dot phi_dot.
    const double east_dot = ct * est_.phi_ddot - st * north * est_.phi_dot;
    est_.gamma_dot = w * (north * east_dot - east * est_.theta_ddot) / omega2;
    const double var =
        (east * east * p_theta_(1, 1) + ct * ct * north * north * p_phi_(1, 1)) / (omega2 * omega2);
    est_.gamma_std = std::min(std::sqrt(var), M_PI);
  } else {
    est_.gamma_dot = 0.0;
    est_.gamma_std = M_PI;
  }
}

}  // namespace kite::estimation
