#include "mpc/path_following_mpc.hpp"

#include "mpc/wrap.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace kite::mpc {

using model::Vec2;

const char* to_string(GuidanceStatus s) {
  switch (s) {
    case GuidanceStatus::kOk:
      return "ok";
    case GuidanceStatus::kSolverFallback:
      return "solver_fallback";
    case GuidanceStatus::kNoReference:
      return "no_reference";
    case GuidanceStatus::kInvalidState:
      return "invalid_state";
    case GuidanceStatus::kNotConfigured:
      return "not_configured";
  }
  return "unknown";
}

namespace {

constexpr double kTwoPi = 2.0 * M_PI;

int delay_steps_for(double t_d, double ts) { return static_cast<int>(std::lround(t_d / ts)); }

}  // namespace

std::string PathFollowingMpc::configure(const MpcSettings& settings, int max_delay_steps,
                                        int max_path_points) {
  configured_ = false;
  if (std::string e = settings.validate(); !e.empty()) return e;
  if (max_delay_steps < 0 || max_delay_steps > kMaxDelaySteps) {
    std::ostringstream os;
    os << "max_delay_steps = " << max_delay_steps << ": must be in [0, " << kMaxDelaySteps << "]";
    return os.str();
  }
  if (max_path_points < settings.horizon + 2) {
    return "max_path_points = " + std::to_string(max_path_points) + ": must be >= horizon + 2";
  }
  settings_ = settings;
  max_delay_ = max_delay_steps;
  const int h = settings.horizon;
  const auto hn = static_cast<std::size_t>(h + 1);

  qp_.resize(h);
  sol_.resize(h);
  u_.assign(hn, 0.0);
  g_hat_.assign(hn + 1, 0.0);
  lq_k_.assign(hn, Vec2::Zero());
  lq_kff_.assign(hn, 0.0);
  pred_buf_.assign(static_cast<std::size_t>(max_delay_steps + 1), Vec2::Zero());
  history_.configure(max_delay_steps + 2);
  history_.reset(0.0);
  xi_ref_.clear();
  gamma_ref_.clear();
  xi_ref_.reserve(static_cast<std::size_t>(max_path_points));
  gamma_ref_.reserve(static_cast<std::size_t>(max_path_points));
  n_ref_ = 0;
  search_.reset();
  have_stamp_ = false;

  // Constant parts of (10).
  for (int i = 0; i <= h; ++i) {
    const auto k = static_cast<std::size_t>(i);
    qp_.Q[k] = i < h ? settings.q : settings.q_terminal();
    qp_.q[k].setZero();
    qp_.R[k].setConstant(settings.r);
    qp_.r[k].setZero();
    qp_.S[k] = i < h ? settings.s() : settings.s_terminal();
    qp_.s[k].setConstant(settings.s_linear);
    qp_.c[k].setZero();
  }

  own_solver_ = make_default_solver(h, settings.ipm);
  solver_ = own_solver_.get();
  params_ = model::ModelParams{};
  d_ = std::clamp(delay_steps_for(params_.t_d, settings.ts), 0, max_delay_);
  out_ = GuidanceOutput{};
  configured_ = true;
  return {};
}

std::string PathFollowingMpc::set_reference(const planner::ReferencePath& path,
                                            std::uint64_t path_id) {
  if (!configured_) return "set_reference: configure() first";
  const int n = path.size();
  if (n < settings_.horizon + 2) {
    return "reference path: " + std::to_string(n) +
           " points, need >= horizon + 2 = " + std::to_string(settings_.horizon + 2);
  }
  if (static_cast<int>(path.gamma.size()) != n) {
    return "reference path: gamma has " + std::to_string(path.gamma.size()) + " entries, xi has " +
           std::to_string(n);
  }
  if (!(std::abs(path.ts - settings_.ts) <= 1e-9 * settings_.ts)) {
    std::ostringstream os;
    os << "reference path: ts = " << path.ts << " s differs from mpc.ts = " << settings_.ts << " s";
    return os.str();
  }
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!path.xi[k].allFinite() || !std::isfinite(path.gamma[k]) ||
        std::abs(path.xi[k](0)) >= M_PI / 2) {
      return "reference path: point " + std::to_string(i) + " is not finite or |theta| >= pi/2";
    }
  }
  xi_ref_.resize(static_cast<std::size_t>(n));
  gamma_ref_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    xi_ref_[k] = Vec2(path.xi[k](0), wrap_angle(path.xi[k](1)));
    gamma_ref_[k] = wrap_angle(path.gamma[k]);
  }
  if (n != n_ref_ || path_id != path_id_) path_changed_ = true;
  n_ref_ = n;
  path_id_ = path_id;
  return {};
}

std::string PathFollowingMpc::set_limits(double l_r, double l_m) {
  if (!std::isfinite(l_r) || l_r <= 0.0) {
    return "l_r = " + std::to_string(l_r) + ": must be > 0 rad/s";
  }
  if (!std::isfinite(l_m) || l_m <= 0.0 || l_m >= M_PI) {
    return "l_m = " + std::to_string(l_m) + ": must be in (0, pi) rad";
  }
  settings_.l_r = l_r;
  settings_.l_m = l_m;
  return {};
}

std::string PathFollowingMpc::set_params(const model::ModelParams& p) {
  if (!configured_) return "set_params: configure() first";
  if (!std::isfinite(p.v) || p.v <= 0.0) {
    return "params.v = " + std::to_string(p.v) + ": must be > 0 m/s";
  }
  if (!std::isfinite(p.r) || p.r <= 0.0) {
    return "params.r = " + std::to_string(p.r) + ": must be > 0 m";
  }
  if (!std::isfinite(p.K)) return "params.K: must be finite";
  const int d = std::isfinite(p.t_d) && p.t_d >= 0.0 ? delay_steps_for(p.t_d, settings_.ts) : -1;
  if (d < 0 || d > max_delay_) {
    std::ostringstream os;
    os << "params.t_d = " << p.t_d << " s: must be in [0, " << max_delay_ * settings_.ts
       << "] s (max_delay_steps at configure)";
    return os.str();
  }
  params_ = p;
  d_ = d;
  return {};
}

void PathFollowingMpc::set_solver(QpSolverInterface* solver) {
  solver_ = solver != nullptr ? solver : own_solver_.get();
}

void PathFollowingMpc::reset_history(double gamma_cmd) {
  history_.reset(std::isfinite(gamma_cmd) ? wrap_angle(gamma_cmd) : 0.0);
  history_loaded_ = true;
}

std::string PathFollowingMpc::set_history(const double* oldest_to_newest, int n) {
  if (!configured_) return "set_history: configure() first";
  if (n < 1 || oldest_to_newest == nullptr) return "set_history: need at least one command";
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(oldest_to_newest[i])) {
      return "set_history: command " + std::to_string(i) + " is not finite";
    }
  }
  history_.reset(wrap_angle(oldest_to_newest[0]));
  for (int i = 1; i < n; ++i) history_.push(wrap_angle(oldest_to_newest[i]));
  history_loaded_ = true;
  return {};
}

void PathFollowingMpc::replace_last_command(double gamma_applied) {
  if (std::isfinite(gamma_applied)) history_.replace_newest(wrap_angle(gamma_applied));
}

void PathFollowingMpc::hold(GuidanceStatus status, double gamma) noexcept {
  out_.status = status;
  out_.gamma_cmd = gamma;
  history_.push(gamma);
}

const GuidanceOutput& PathFollowingMpc::step(double stamp, const Vec2& xi_k) noexcept {
  out_.stamp = stamp;
  out_.delay_prediction.clear();
  out_.mpc_prediction.clear();
  out_.gamma_sequence.clear();
  out_.gamma_rate.clear();
  out_.qp = qp::QpStats{};
  out_.global_search = false;
  out_.prev_command_clamped = false;
  if (!configured_) {
    out_.status = GuidanceStatus::kNotConfigured;
    return out_;
  }

  // Elapsed steps from the stamps. Missed cycles: the tracking loop held the previous
  // command, so it enters the history once per missed step. Same stamp: redo this cycle.
  int elapsed = 1;
  bool time_jump = !have_stamp_;
  if (have_stamp_) {
    const double n = (stamp - last_stamp_) / settings_.ts;
    if (!std::isfinite(n) || n < -0.5 || n > 1e6) {
      time_jump = true;
    } else {
      elapsed = static_cast<int>(std::lround(n));
      if (history_loaded_) {
        // The caller supplied the history of this step.
      } else if (elapsed == 0) {
        history_.pop_newest();
      } else {
        const int missed = std::min(elapsed - 1, history_.capacity());
        for (int j = 0; j < missed; ++j) history_.push(history_.back(0));
      }
    }
  }
  have_stamp_ = true;
  last_stamp_ = stamp;
  history_loaded_ = false;
  out_.elapsed_steps = elapsed;
  const double gamma_prev = history_.back(0);

  if (!xi_k.allFinite() || std::abs(xi_k(0)) >= M_PI / 2 - 1e-6) {
    hold(GuidanceStatus::kInvalidState, gamma_prev);
    return out_;
  }
  if (n_ref_ == 0) {
    hold(GuidanceStatus::kNoReference, gamma_prev);
    return out_;
  }

  // Delay compensation (section 3.1).
  const int d = settings_.delay_compensation ? d_ : 0;
  out_.delay_steps = d;
  const Vec2 xi_hat = predict_delay(xi_k, history_, d, params_, settings_.ts, pred_buf_.data());
  for (int j = 0; j <= d; ++j) {
    out_.delay_prediction.push_back(pred_buf_[static_cast<std::size_t>(j)]);
  }
  out_.xi_hat = xi_hat;

  // Closest reference point on the current lobe. The heading over the last predicted
  // step is gamma_cmd_{k-1}.
  if (path_changed_ || time_jump) {
    search_.reset();
    path_changed_ = false;
  }
  const SearchSettings ss{settings_.search_back, settings_.search_forward,
                          settings_.relock_distance, settings_.heading_weight};
  const SearchResult found = search_.find(xi_hat, gamma_prev, time_jump ? -1 : elapsed,
                                          xi_ref_.data(), gamma_ref_.data(), n_ref_, ss);
  const int l = found.index;
  out_.ref_index = l;
  out_.ref_distance = found.distance;
  out_.global_search = found.global;
  out_.path_id = path_id_;

  linearise(l, xi_hat, gamma_prev);
  if (settings_.constrained) {
    build_bounds();
    if (solver_ != nullptr) {
      // A warm start (IpmSettings::warm_start) shifts the solver's own previous solution
      // by one stage: right only for the next cycle of the same flight, not after a
      // re-localisation (path change, time jump), a redo of a cycle or missed cycles.
      if (found.global || elapsed != 1) solver_->reset_warm_start();
      out_.qp = solver_->solve(qp_, &sol_);
    } else {
      out_.qp.status = qp::QpStatus::kInvalidInput;
    }
    bool ok = out_.qp.status == qp::QpStatus::kSolved;
    for (int i = 0; ok && i < settings_.horizon; ++i) {
      const double ui = sol_.u[static_cast<std::size_t>(i)](0);
      if (!std::isfinite(ui)) ok = false;
      u_[static_cast<std::size_t>(i)] = ui;
    }
    if (ok) {
      out_.status = GuidanceStatus::kOk;
    } else {
      fallback_sequence();
      out_.status = GuidanceStatus::kSolverFallback;
    }
  } else {
    solve_unconstrained();
    out_.status = GuidanceStatus::kOk;
    out_.qp.status = qp::QpStatus::kSolved;
  }
  finish(l, gamma_prev);
  return out_;
}

void PathFollowingMpc::linearise(int l, const Vec2& xi_hat, double gamma_prev) noexcept {
  const int h = settings_.horizon;
  const double ts = settings_.ts;
  // gamma* unwrapped along the horizon: g_hat_[0] = gamma*_{l-1}, g_hat_[i+1] = gamma*_{l+i}.
  g_hat_[0] = gamma_ref_[static_cast<std::size_t>(ref(l - 1))];
  for (int i = 0; i <= h; ++i) {
    const double g = gamma_ref_[static_cast<std::size_t>(ref(l + i))];
    g_hat_[static_cast<std::size_t>(i + 1)] =
        g_hat_[static_cast<std::size_t>(i)] + wrap_angle(g - g_hat_[static_cast<std::size_t>(i)]);
  }
  for (int i = 0; i < h; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int j = ref(l + i);
    const Vec2& xs = xi_ref_[static_cast<std::size_t>(j)];
    const double gs = gamma_ref_[static_cast<std::size_t>(j)];
    qp_.A[k] = model::jacobian_xi(xs, gs, params_, ts);
    qp_.B[k] = model::jacobian_gamma(xs, gs, params_, ts);
    if (settings_.reference_residual) {
      Vec2 c = model::f_d(xs, gs, params_, ts) - xi_ref_[static_cast<std::size_t>(ref(j + 1))];
      c(1) = wrap_angle(c(1));
      qp_.c[k] = c;
    } else {
      qp_.c[k].setZero();
    }
  }
  const Vec2& x_l = xi_ref_[static_cast<std::size_t>(l)];
  qp_.x0 = Vec2(xi_hat(0) - x_l(0), wrap_angle(xi_hat(1) - x_l(1)));

  // The previous command, expressed in the unwrapped frame of g_hat_.
  double anchor = gamma_prev;
  if (settings_.constrained) {
    const double lm = settings_.l_m;
    anchor = std::clamp(gamma_prev, -lm, lm);
    out_.prev_command_clamped = anchor != gamma_prev;
  }
  const double u_prev = wrap_angle(anchor - g_hat_[0]);
  anchor_ = g_hat_[0] + u_prev;
  box_offset_ = kTwoPi * std::round((anchor_ - anchor) / kTwoPi);
  qp_.u_prev(0) = u_prev;
}

void PathFollowingMpc::build_bounds() noexcept {
  const int h = settings_.horizon;
  const double lm = settings_.l_m;
  const double lr_ts = settings_.l_r * settings_.ts;
  for (int i = 0; i <= h; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double g = g_hat_[k + 1];
    if (i < h) {
      // gamma_cmd in [-l_m, l_m] (on the anchor's branch); rate of gamma_cmd in [-l_r, l_r].
      qp_.umin[k](0) = -lm + box_offset_ - g;
      qp_.umax[k](0) = lm + box_offset_ - g;
      const double dg = g - g_hat_[k];
      qp_.dumin[k](0) = -lr_ts - dg;
      qp_.dumax[k](0) = lr_ts - dg;
    }
    if (i >= 1) {
      const Vec2& xs = xi_ref_[static_cast<std::size_t>(ref(out_.ref_index + i))];
      qp_.xmin[k] = Vec2(settings_.theta_min - xs(0), settings_.phi_min - xs(1));
      qp_.xmax[k] = Vec2(settings_.theta_max - xs(0), settings_.phi_max - xs(1));
    }
  }
}

void PathFollowingMpc::solve_unconstrained() noexcept {
  // Time-varying LQ by the Riccati recursion, value V_i(x) = x'P x + 2 p'x + const.
  const int h = settings_.horizon;
  model::Mat2 P = settings_.q_terminal().asDiagonal();
  Vec2 p = Vec2::Zero();
  for (int i = h - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const model::Mat2& A = qp_.A[k];
    const Vec2 B = qp_.B[k];
    const Vec2& c = qp_.c[k];
    const Vec2 PB = P * B;
    const double G = settings_.r + B.dot(PB);
    const Vec2 Kx = A.transpose() * PB / G;  // u = -Kx' x - kff
    const Vec2 w = P * c + p;
    const double kff = B.dot(w) / G;
    lq_k_[k] = Kx;
    lq_kff_[k] = kff;
    const model::Mat2 Acl = A - B * Kx.transpose();
    model::Mat2 Pn = A.transpose() * P * A - G * Kx * Kx.transpose();
    Pn.diagonal() += settings_.q;
    P = 0.5 * (Pn + Pn.transpose());
    p = Acl.transpose() * w;
  }
  Vec2 x = qp_.x0;
  for (int i = 0; i < h; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double ui = -lq_k_[k].dot(x) - lq_kff_[k];
    u_[k] = ui;
    x = qp_.A[k] * x + qp_.B[k] * ui + qp_.c[k];
  }
}

void PathFollowingMpc::fallback_sequence() noexcept {
  // Previous command moved towards gamma* at the rate limit, inside [-l_m, l_m].
  const int h = settings_.horizon;
  const double lm = settings_.l_m;
  const double lr_ts = settings_.l_r * settings_.ts;
  double g = anchor_;
  for (int i = 0; i < h; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double target = g_hat_[k + 1];
    g += std::clamp(target - g, -lr_ts, lr_ts);
    g = std::clamp(g, box_offset_ - lm, box_offset_ + lm);
    u_[k] = g - target;
  }
}

void PathFollowingMpc::finish(int l, double gamma_prev) noexcept {
  const int h = settings_.horizon;
  const double ts = settings_.ts;
  const bool constrained = settings_.constrained;
  const double lm = settings_.l_m;
  const double lr_ts = settings_.l_r * ts;

  // Command sequence in the unwrapped frame, guarded against solver tolerance overshoot.
  double prev_unwrapped = anchor_;
  for (int i = 0; i < h; ++i) {
    const auto k = static_cast<std::size_t>(i);
    double g = u_[k] + g_hat_[k + 1];
    if (constrained) {
      g = std::clamp(g, prev_unwrapped - lr_ts, prev_unwrapped + lr_ts);
      g = std::clamp(g, box_offset_ - lm, box_offset_ + lm);
      u_[k] = g - g_hat_[k + 1];
    }
    prev_unwrapped = g;
    out_.gamma_sequence.push_back(wrap_angle(g));
  }
  double prev = gamma_prev;
  for (int i = 0; i < h; ++i) {
    const double g = out_.gamma_sequence[i];
    out_.gamma_rate.push_back(wrap_angle(g - prev) / ts);
    prev = g;
  }

  // Predicted trajectory xi_hat_{k+d+i} = xi*_{l+i} + chi_i of the linear model.
  Vec2 chi = qp_.x0;
  for (int i = 0; i <= h; ++i) {
    const Vec2& xs = xi_ref_[static_cast<std::size_t>(ref(l + i))];
    out_.mpc_prediction.push_back(Vec2(xs(0) + chi(0), wrap_angle(xs(1) + chi(1))));
    if (i < h) {
      const auto k = static_cast<std::size_t>(i);
      chi = qp_.A[k] * chi + qp_.B[k] * u_[k] + qp_.c[k];
    }
  }

  out_.gamma_cmd = out_.gamma_sequence[0];
  history_.push(out_.gamma_cmd);
}

}  // namespace kite::mpc
