// Implementation of qp/riccati_ipm.hpp (templates). Notation as in docs/qp-solver.md:
// an inequality row k reads g_k(v) = D_k v - d_k >= 0 with slack t_k > 0 and multiplier
// lam_k > 0; rp_k = g_k(v) - t_k; sig_k = lam_k / t_k. Internally the cost is written as
// 1/2 v' H v + g' v with H = 2 diag(Q, R, S) (the contract's cost has no 1/2).
#pragma once

#include "qp/riccati_ipm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kite::qp {

namespace detail {
inline double amax(double a, double b) { return a > b ? a : b; }
template <typename M>
double inf_norm(const M& m) {
  return m.cwiseAbs().maxCoeff();
}
}  // namespace detail

template <int NX, int NU>
RiccatiIpm<NX, NU>::RiccatiIpm(int horizon, IpmSettings settings)
    : horizon_(horizon), settings_(settings) {
  settings_error_ = settings_.validate();
  if (horizon_ < 1) {
    settings_error_ = "horizon must be >= 1";
    horizon_ = 0;
    return;
  }
  const auto n = static_cast<std::size_t>(horizon_ + 1);
  for (auto* v : {&x_, &e_, &pi_, &x_best_, &e_best_, &pi_best_, &rdx_, &rde_, &rdyn_, &qxx_, &hxe_,
                  &hee_, &rte_, &rtx_, &dx_, &de_, &dpi_}) {
    v->assign(n, VecX::Zero());
  }
  for (auto* v : {&u_, &u_best_, &rdu_, &ww_, &ruu_, &rtu_, &rtw_, &du_, &k_}) {
    v->assign(n, VecU::Zero());
  }
  e_on_.assign(n, std::array<bool, NX>{});
  umin_.resize(n);
  umax_.resize(n);
  dumin_.resize(n);
  dumax_.resize(n);
  xmin_.resize(n);
  xmax_.resize(n);
  esl_.resize(n);
  P_.assign(n, MatZ::Zero());
  p_.assign(n, VecZ::Zero());
  K_.assign(n, MatUZ::Zero());
  llt_.assign(n, Eigen::LLT<MatU>(MatU::Identity()));
  Rinv_.assign(n, MatU::Identity());
}

template <int NX, int NU>
const char* RiccatiIpm<NX, NU>::validate_qp(const Qp& qp, const Solution* sol, int* stage) const {
  *stage = -1;
  if (sol == nullptr) return "solution pointer is null";
  if (qp.H != horizon_) return "qp.H does not match the solver horizon";
  const auto n = static_cast<std::size_t>(horizon_ + 1);
  if (qp.A.size() < n || qp.B.size() < n || qp.c.size() < n || qp.Q.size() < n || qp.q.size() < n ||
      qp.R.size() < n || qp.r.size() < n || qp.S.size() < n || qp.s.size() < n ||
      qp.xmin.size() < n || qp.xmax.size() < n || qp.umin.size() < n || qp.umax.size() < n ||
      qp.dumin.size() < n || qp.dumax.size() < n) {
    return "qp arrays are shorter than H+1 (use LtvQp::resize)";
  }
  if (sol->x.size() < n || sol->u.size() < n || sol->e.size() < n || sol->pi.size() < n ||
      sol->lam_umin.size() < n || sol->lam_umax.size() < n || sol->lam_dumin.size() < n ||
      sol->lam_dumax.size() < n || sol->lam_xmin.size() < n || sol->lam_xmax.size() < n ||
      sol->lam_e.size() < n) {
    return "solution arrays are shorter than H+1 (use LtvQpSolution::resize)";
  }
  if (!qp.x0.allFinite()) return "x0 is not finite";
  if (!qp.u_prev.allFinite()) return "u_prev is not finite";
  const int H = horizon_;
  for (int i = 0; i <= H; ++i) {
    *stage = i;
    const auto k = static_cast<std::size_t>(i);
    if (!qp.Q[k].allFinite() || (qp.Q[k].array() < 0.0).any()) return "Q must be finite, >= 0";
    if (!qp.q[k].allFinite()) return "q is not finite";
    if (i < H) {
      if (!qp.A[k].allFinite()) return "A is not finite";
      if (!qp.B[k].allFinite()) return "B is not finite";
      if (!qp.c[k].allFinite()) return "c is not finite";
      if (!qp.R[k].allFinite() || (qp.R[k].array() <= 0.0).any()) return "R must be finite, > 0";
      if (!qp.r[k].allFinite()) return "r is not finite";
      if (qp.umin[k].hasNaN() || qp.umax[k].hasNaN()) return "umin/umax is NaN";
      if (qp.dumin[k].hasNaN() || qp.dumax[k].hasNaN()) return "dumin/dumax is NaN";
      if ((qp.umin[k].array() > qp.umax[k].array()).any()) return "umin > umax";
      if ((qp.dumin[k].array() > qp.dumax[k].array()).any()) return "dumin > dumax";
    }
    if (i >= 1) {
      if (!qp.S[k].allFinite() || (qp.S[k].array() <= 0.0).any()) return "S must be finite, > 0";
      if (!qp.s[k].allFinite()) return "s is not finite";
      if (qp.xmin[k].hasNaN() || qp.xmax[k].hasNaN()) return "xmin/xmax is NaN";
      if ((qp.xmin[k].array() > qp.xmax[k].array()).any()) return "xmin > xmax";
    }
  }
  *stage = -1;
  return nullptr;
}

// The hard constraints only involve u: the reachable interval of u_i under the input and
// rate bounds is propagated forward; an empty interval means no input sequence exists.
template <int NX, int NU>
const char* RiccatiIpm<NX, NU>::check_hard_feasibility(const Qp& qp, int* stage) const {
  constexpr double kInfD = std::numeric_limits<double>::infinity();
  for (int j = 0; j < NU; ++j) {
    double lo_prev = qp.u_prev[j];
    double hi_prev = qp.u_prev[j];
    for (int i = 0; i < horizon_; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double umin = Qp::is_bound(qp.umin[k][j]) ? qp.umin[k][j] : -kInfD;
      const double umax = Qp::is_bound(qp.umax[k][j]) ? qp.umax[k][j] : kInfD;
      const double dlo = Qp::is_bound(qp.dumin[k][j]) ? qp.dumin[k][j] : -kInfD;
      const double dhi = Qp::is_bound(qp.dumax[k][j]) ? qp.dumax[k][j] : kInfD;
      const double lo = std::max(umin, lo_prev + dlo);
      const double hi = std::min(umax, hi_prev + dhi);
      if (lo > hi + 1e-12 * (1.0 + std::abs(lo))) {
        *stage = i;
        return "input bounds and rate bounds cannot both hold (from u_prev)";
      }
      lo_prev = lo;
      hi_prev = std::max(lo, hi);
    }
  }
  return nullptr;
}

template <int NX, int NU>
void RiccatiIpm<NX, NU>::setup_masks(const Qp& qp) {
  const int H = horizon_;
  m_ = 0;
  for (int i = 0; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < NU; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const bool st = i < H;
      umin_.on[k][jj] = st && Qp::is_bound(qp.umin[k][j]);
      umax_.on[k][jj] = st && Qp::is_bound(qp.umax[k][j]);
      dumin_.on[k][jj] = st && Qp::is_bound(qp.dumin[k][j]);
      dumax_.on[k][jj] = st && Qp::is_bound(qp.dumax[k][j]);
      m_ += umin_.on[k][jj] + umax_.on[k][jj] + dumin_.on[k][jj] + dumax_.on[k][jj];
    }
    for (int j = 0; j < NX; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const bool st = i >= 1;
      xmin_.on[k][jj] = st && Qp::is_bound(qp.xmin[k][j]);
      xmax_.on[k][jj] = st && Qp::is_bound(qp.xmax[k][j]);
      e_on_[k][jj] = xmin_.on[k][jj] || xmax_.on[k][jj];
      esl_.on[k][jj] = e_on_[k][jj];
      m_ += xmin_.on[k][jj] + xmax_.on[k][jj] + esl_.on[k][jj];
    }
  }
}

template <int NX, int NU>
void RiccatiIpm<NX, NU>::cold_start(const Qp& qp) {
  const int H = horizon_;
  // Primal: the input closest to zero that keeps the input and rate bounds (greedy
  // forward pass, exact when they are feasible), the states of the dynamics, and the
  // smallest slacks that satisfy the soft bounds.
  x_[0] = qp.x0;
  VecU prev = qp.u_prev;
  for (int i = 0; i < H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < NU; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      double lo = -1e300, hi = 1e300;
      if (umin_.on[k][jj]) lo = qp.umin[k][j];
      if (umax_.on[k][jj]) hi = qp.umax[k][j];
      double lo2 = lo, hi2 = hi;
      if (dumin_.on[k][jj]) lo2 = std::max(lo2, prev[j] + qp.dumin[k][j]);
      if (dumax_.on[k][jj]) hi2 = std::min(hi2, prev[j] + qp.dumax[k][j]);
      if (lo2 <= hi2) {
        lo = lo2;
        hi = hi2;
      }
      u_[k][j] = std::min(std::max(0.0, lo), hi);
    }
    prev = u_[k];
    x_[k + 1] = qp.A[k] * x_[k] + qp.B[k] * u_[k] + qp.c[k];
  }
  for (int i = 1; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    pi_[k].setZero();
    for (int j = 0; j < NX; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      double v = 0.0;
      if (xmin_.on[k][jj]) v = std::max(v, qp.xmin[k][j] - x_[k][j]);
      if (xmax_.on[k][jj]) v = std::max(v, x_[k][j] - qp.xmax[k][j]);
      e_[k][j] = e_on_[k][jj] ? v : 0.0;
    }
  }
  constraint_values(qp);
  // Slacks and multipliers on one complementarity level mu0 = init_slack * lam0. The
  // multipliers start at the scale of the cost gradient at v0, lam0 = init_dual *
  // max(1, |grad J(v0)|_inf): with S = 1e5 Q a violated soft bound gives gradients of
  // 1e4..1e5 and every bound that holds the plan against it needs a multiplier of that
  // size; starting at 1 costs about 10 extra, blocked iterations (docs/qp-solver.md).
  // A violated soft bound's own multiplier starts at its slack's marginal cost 2 S e + s.
  double gs = 1.0;
  for (int i = 0; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (i >= 1) {
      gs = std::max(gs, (2.0 * qp.Q[k].cwiseProduct(x_[k]) + qp.q[k]).cwiseAbs().maxCoeff());
      gs = std::max(gs, (2.0 * qp.S[k].cwiseProduct(e_[k]) + qp.s[k]).cwiseAbs().maxCoeff());
    }
    if (i < H) {
      gs = std::max(gs, (2.0 * qp.R[k].cwiseProduct(u_[k]) + qp.r[k]).cwiseAbs().maxCoeff());
    }
  }
  const double l0 = settings_.init_dual * gs;
  const double mu0 = settings_.init_slack * l0;
  auto init = [&](auto& b) {
    for (std::size_t k = 0; k < b.on.size(); ++k) {
      for (std::size_t j = 0; j < b.on[k].size(); ++j) {
        const int jj = static_cast<int>(j);
        if (b.on[k][j]) {
          // rp currently holds g(v) - t with the old t: recover g(v).
          const double g = b.rp[k][jj] + b.t[k][jj];
          b.lam[k][jj] = l0;
          b.t[k][jj] = std::max(g, mu0 / l0);
        } else {
          b.t[k][jj] = 0.0;
          b.lam[k][jj] = 0.0;
        }
      }
    }
  };
  init(umin_);
  init(umax_);
  init(dumin_);
  init(dumax_);
  init(xmin_);
  init(xmax_);
  init(esl_);
  for (int i = 1; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < NX; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      if (!e_on_[k][jj] || e_[k][j] <= 0.0) continue;
      const double l = std::max(l0, 2.0 * qp.S[k][j] * e_[k][j] + qp.s[k][j]);
      if (xmin_.on[k][jj] && x_[k][j] < qp.xmin[k][j]) {
        xmin_.lam[k][j] = l;
        xmin_.t[k][j] = mu0 / l;
      }
      if (xmax_.on[k][jj] && x_[k][j] > qp.xmax[k][j]) {
        xmax_.lam[k][j] = l;
        xmax_.t[k][j] = mu0 / l;
      }
    }
  }
}

template <int NX, int NU>
void RiccatiIpm<NX, NU>::warm_start(const Qp& qp) {
  const int H = horizon_;
  auto shift = [&](auto& v, int first, int last) {
    for (int i = first; i < last; ++i) {
      v[static_cast<std::size_t>(i)] = v[static_cast<std::size_t>(i + 1)];
    }
  };
  shift(u_, 0, H - 1);
  shift(x_, 1, H);
  shift(e_, 1, H);
  shift(pi_, 1, H);
  x_[0] = qp.x0;
  const double fl = settings_.warm_floor;
  auto prep = [&](auto& b, int first, int last) {
    shift(b.t, first, last);
    shift(b.lam, first, last);
    for (std::size_t k = 0; k < b.on.size(); ++k) {
      for (std::size_t j = 0; j < b.on[k].size(); ++j) {
        const int jj = static_cast<int>(j);
        if (b.on[k][j]) {
          b.t[k][jj] = std::max(b.t[k][jj], fl);
          b.lam[k][jj] = std::max(b.lam[k][jj], fl);
        } else {
          b.t[k][jj] = 0.0;
          b.lam[k][jj] = 0.0;
        }
      }
    }
  };
  prep(umin_, 0, H - 1);
  prep(umax_, 0, H - 1);
  prep(dumin_, 0, H - 1);
  prep(dumax_, 0, H - 1);
  prep(xmin_, 1, H);
  prep(xmax_, 1, H);
  prep(esl_, 1, H);
  for (int i = 1; i <= H; ++i) {
    for (int j = 0; j < NX; ++j) {
      if (!e_on_[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]) {
        e_[static_cast<std::size_t>(i)][j] = 0.0;
      }
    }
  }
}

template <int NX, int NU>
void RiccatiIpm<NX, NU>::constraint_values(const Qp& qp) {
  const int H = horizon_;
  for (int i = 0; i < H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const VecU& w = i == 0 ? qp.u_prev : u_[k - 1];
    for (int j = 0; j < NU; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const double u = u_[k][j];
      const double du = u - w[j];
      if (umin_.on[k][jj]) umin_.rp[k][j] = u - qp.umin[k][j] - umin_.t[k][j];
      if (umax_.on[k][jj]) umax_.rp[k][j] = qp.umax[k][j] - u - umax_.t[k][j];
      if (dumin_.on[k][jj]) dumin_.rp[k][j] = du - qp.dumin[k][j] - dumin_.t[k][j];
      if (dumax_.on[k][jj]) dumax_.rp[k][j] = qp.dumax[k][j] - du - dumax_.t[k][j];
    }
  }
  for (int i = 1; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < NX; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      if (!e_on_[k][jj]) continue;
      const double x = x_[k][j];
      const double e = e_[k][j];
      if (xmin_.on[k][jj]) xmin_.rp[k][j] = x - qp.xmin[k][j] + e - xmin_.t[k][j];
      if (xmax_.on[k][jj]) xmax_.rp[k][j] = qp.xmax[k][j] - x + e - xmax_.t[k][j];
      esl_.rp[k][j] = e - esl_.t[k][j];
    }
  }
}

template <int NX, int NU>
void RiccatiIpm<NX, NU>::residuals(const Qp& qp) {
  using detail::amax;
  using detail::inf_norm;
  const int H = horizon_;
  double rp = 0.0, rd = 0.0, scale = 1.0, comp = 0.0;
  for (int i = 0; i < H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    rdyn_[k] = qp.A[k] * x_[k] + qp.B[k] * u_[k] + qp.c[k] - x_[k + 1];
    rp = amax(rp, inf_norm(rdyn_[k]));
  }
  for (int i = 1; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const VecX hx = 2.0 * qp.Q[k].cwiseProduct(x_[k]);
    VecX r = hx + qp.q[k] - pi_[k] - xmin_.lam[k] + xmax_.lam[k];
    scale = amax(scale, amax(inf_norm(hx), inf_norm(qp.q[k])));
    scale =
        amax(scale, amax(inf_norm(pi_[k]), amax(inf_norm(xmin_.lam[k]), inf_norm(xmax_.lam[k]))));
    if (i < H) {
      const VecX ap = qp.A[k].transpose() * pi_[k + 1];
      r += ap;
      scale = amax(scale, inf_norm(ap));
    }
    rdx_[k] = r;
    rd = amax(rd, inf_norm(r));
    for (int j = 0; j < NX; ++j) {
      if (!e_on_[k][static_cast<std::size_t>(j)]) {
        rde_[k][j] = 0.0;
        continue;
      }
      const double he = 2.0 * qp.S[k][j] * e_[k][j];
      rde_[k][j] = he + qp.s[k][j] - xmin_.lam[k][j] - xmax_.lam[k][j] - esl_.lam[k][j];
      scale = amax(scale, amax(std::abs(he), std::abs(qp.s[k][j])));
      scale = amax(scale, esl_.lam[k][j]);
      rd = amax(rd, std::abs(rde_[k][j]));
    }
  }
  for (int i = 0; i < H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const VecU hu = 2.0 * qp.R[k].cwiseProduct(u_[k]);
    const VecU bp = qp.B[k].transpose() * pi_[k + 1];
    VecU r = hu + qp.r[k] + bp - umin_.lam[k] + umax_.lam[k] - dumin_.lam[k] + dumax_.lam[k];
    scale = amax(scale, amax(amax(inf_norm(hu), inf_norm(qp.r[k])), inf_norm(bp)));
    scale = amax(scale, amax(inf_norm(umin_.lam[k]), inf_norm(umax_.lam[k])));
    scale = amax(scale, amax(inf_norm(dumin_.lam[k]), inf_norm(dumax_.lam[k])));
    if (i + 1 < H) r += dumin_.lam[k + 1] - dumax_.lam[k + 1];
    rdu_[k] = r;
    rd = amax(rd, inf_norm(r));
  }
  auto acc = [&](const auto& b) {
    for (std::size_t k = 0; k < b.on.size(); ++k) {
      for (std::size_t j = 0; j < b.on[k].size(); ++j) {
        if (b.on[k][j]) {
          const int jj = static_cast<int>(j);
          rp = amax(rp, std::abs(b.rp[k][jj]));
          comp += b.t[k][jj] * b.lam[k][jj];
        }
      }
    }
  };
  acc(umin_);
  acc(umax_);
  acc(dumin_);
  acc(dumax_);
  acc(xmin_);
  acc(xmax_);
  acc(esl_);
  res_primal_ = rp;
  res_dual_ = rd;
  dual_scale_ = scale;
  mu_ = m_ > 0 ? comp / m_ : 0.0;
}

template <int NX, int NU>
bool RiccatiIpm<NX, NU>::factor(const Qp& qp) {
  const int H = horizon_;
  auto sig = [](auto& b) {
    for (std::size_t k = 0; k < b.on.size(); ++k) {
      for (std::size_t j = 0; j < b.on[k].size(); ++j) {
        const int jj = static_cast<int>(j);
        b.sig[k][jj] = b.on[k][j] ? b.lam[k][jj] / b.t[k][jj] : 0.0;
      }
    }
  };
  sig(umin_);
  sig(umax_);
  sig(dumin_);
  sig(dumax_);
  sig(xmin_);
  sig(xmax_);
  sig(esl_);
  // Slack elimination per stage and component (docs/qp-solver.md, "soft bounds"):
  //   [s1+s2, s2-s1; s2-s1, h+s1+s2+s3] with s1 = sig_xmax, s2 = sig_xmin, s3 = sig_e,
  // h = 2 S. Its Schur complement on x is written without the cancelling difference.
  for (int i = 1; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < NX; ++j) {
      double q = 2.0 * qp.Q[k][j];
      if (e_on_[k][static_cast<std::size_t>(j)]) {
        const double s1 = xmax_.sig[k][j], s2 = xmin_.sig[k][j], s3 = esl_.sig[k][j];
        const double h = 2.0 * qp.S[k][j];
        const double d = h + s1 + s2 + s3;
        hee_[k][j] = d;
        hxe_[k][j] = s2 - s1;
        q += ((s1 + s2) * (h + s3) + 4.0 * s1 * s2) / d;
      } else {
        hee_[k][j] = 1.0;
        hxe_[k][j] = 0.0;
      }
      qxx_[k][j] = q;
    }
  }
  for (int i = 0; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (i < H) {
      ww_[k] = dumin_.sig[k] + dumax_.sig[k];
      ruu_[k] = 2.0 * qp.R[k] + umin_.sig[k] + umax_.sig[k] + ww_[k];
    } else {
      ww_[k].setZero();
      ruu_[k].setZero();
    }
  }
  // Backward Riccati recursion on z = [x; w], Abar = [A 0; 0 0], Bbar = [B; I],
  // stage Hessian [diag(qxx, ww), M; M', diag(ruu)] with M = [0; -diag(ww)].
  P_[static_cast<std::size_t>(H)].setZero();
  P_[static_cast<std::size_t>(H)].template topLeftCorner<NX, NX>() =
      qxx_[static_cast<std::size_t>(H)].asDiagonal();
  for (int i = H - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const MatZ& P = P_[k + 1];
    const auto& A = qp.A[k];
    const auto& B = qp.B[k];
    const Eigen::Matrix<double, NZ, NX> PA = P.template leftCols<NX>() * A;
    const Eigen::Matrix<double, NZ, NU> PB =
        P.template leftCols<NX>() * B + P.template rightCols<NU>();
    // Re = R0 + W with W = diag(ww) the rate-bound weight; R0 is kept apart so that the
    // w-w block of the new P is formed as W Re^-1 R0 instead of W - W Re^-1 W, which
    // cancels catastrophically when a rate bound is active (W ~ 1e10 near the end).
    MatU R0 = B.transpose() * PB.template topRows<NX>() + PB.template bottomRows<NU>();
    R0 = 0.5 * (R0 + R0.transpose()).eval();
    R0.diagonal() += 2.0 * qp.R[k] + umin_.sig[k] + umax_.sig[k];
    MatU Re = R0;
    Re.diagonal() += ww_[k];
    MatUZ Se;
    Se.template leftCols<NX>() =
        B.transpose() * PA.template topRows<NX>() + PA.template bottomRows<NU>();
    Se.template rightCols<NU>() = -MatU(ww_[k].asDiagonal());
    llt_[k].compute(Re);
    if (llt_[k].info() != Eigen::Success) {
      // Rounding made R0 indefinite: retry once with a tiny shift of the diagonal.
      Re.diagonal().array() += 1e-12 * (1.0 + Re.diagonal().cwiseAbs().maxCoeff());
      llt_[k].compute(Re);
      if (llt_[k].info() != Eigen::Success) return false;
    }
    // Re is NU x NU (1x1 for the kite): its closed-form inverse (Eigen, sizes <= 4) is much
    // cheaper than the generic triangular solves; the Cholesky above checks positivity.
    Rinv_[k] = Re.inverse();
    K_[k] = -Rinv_[k] * Se;
    if (i > 0) {
      const auto Sx = Se.template leftCols<NX>();
      const auto Kx = K_[k].template leftCols<NX>();
      MatZ& Pn = P_[k];
      Eigen::Matrix<double, NX, NX> pxx =
          A.transpose() * PA.template topRows<NX>() + Sx.transpose() * Kx;
      pxx.diagonal() += qxx_[k];
      Pn.template topLeftCorner<NX, NX>() = 0.5 * (pxx + pxx.transpose());
      // x-w block: -Sx' Re^-1 (-W) = -Kx' W ... written via K: Sx' K_w with K_w = Re^-1 W.
      const Eigen::Matrix<double, NX, NU> pxw = Sx.transpose() * K_[k].template rightCols<NU>();
      Pn.template topRightCorner<NX, NU>() = pxw;
      Pn.template bottomLeftCorner<NU, NX>() = pxw.transpose();
      // w-w block: W Re^-1 R0 = W (-K_w)' ... formed as W * solve(R0).
      const MatU pww = ww_[k].asDiagonal() * (Rinv_[k] * R0);
      Pn.template bottomRightCorner<NU, NU>() = 0.5 * (pww + pww.transpose());
    }
  }
  return true;
}

template <int NX, int NU>
void RiccatiIpm<NX, NU>::solve_step(const Qp& qp, bool corrector, double sigma_mu) {
  const int H = horizon_;
  auto beta = [&](auto& b) {
    for (std::size_t k = 0; k < b.on.size(); ++k) {
      for (std::size_t j = 0; j < b.on[k].size(); ++j) {
        const int jj = static_cast<int>(j);
        if (!b.on[k][j]) {
          b.beta[k][jj] = 0.0;
          continue;
        }
        double rc = b.t[k][jj] * b.lam[k][jj];
        if (corrector) rc += b.dt_aff[k][jj] * b.dlam_aff[k][jj] - sigma_mu;
        b.beta[k][jj] = (rc + b.lam[k][jj] * b.rp[k][jj]) / b.t[k][jj];
      }
    }
  };
  beta(umin_);
  beta(umax_);
  beta(dumin_);
  beta(dumax_);
  beta(xmin_);
  beta(xmax_);
  beta(esl_);
  // Reduced gradients r~ = r_d + D' beta, then slack elimination on x.
  for (int i = 1; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    rte_[k] = rde_[k] + xmin_.beta[k] + xmax_.beta[k] + esl_.beta[k];
    rtx_[k] = rdx_[k] + xmin_.beta[k] - xmax_.beta[k];
    for (int j = 0; j < NX; ++j) {
      if (e_on_[k][static_cast<std::size_t>(j)]) rtx_[k][j] -= hxe_[k][j] / hee_[k][j] * rte_[k][j];
    }
  }
  for (int i = 0; i < H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    rtu_[k] = rdu_[k] + umin_.beta[k] - umax_.beta[k] + dumin_.beta[k] - dumax_.beta[k];
    rtw_[k] = dumax_.beta[k] - dumin_.beta[k];
  }
  // Backward pass for the affine part of the value function.
  p_[static_cast<std::size_t>(H)].setZero();
  p_[static_cast<std::size_t>(H)].template head<NX>() = rtx_[static_cast<std::size_t>(H)];
  for (int i = H - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const VecZ pe = P_[k + 1].template leftCols<NX>() * rdyn_[k] + p_[k + 1];
    const VecU rue =
        rtu_[k] + qp.B[k].transpose() * pe.template head<NX>() + pe.template tail<NU>();
    k_[k] = -Rinv_[k] * rue;
    if (i > 0) {
      VecZ qe;
      qe.template head<NX>() = rtx_[k] + qp.A[k].transpose() * pe.template head<NX>();
      qe.template tail<NU>() = rtw_[k];
      p_[k] = qe + K_[k].transpose() * rue;
    }
  }
  // Forward pass: dz_0 = 0 because x_0 and u_{-1} are data.
  VecZ dz = VecZ::Zero();
  dx_[0].setZero();
  for (int i = 0; i < H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    du_[k] = K_[k] * dz + k_[k];
    dx_[k + 1] = qp.A[k] * dx_[k] + qp.B[k] * du_[k] + rdyn_[k];
    dz.template head<NX>() = dx_[k + 1];
    dz.template tail<NU>() = du_[k];
    dpi_[k + 1] = (P_[k + 1] * dz + p_[k + 1]).template head<NX>();
  }
  du_[static_cast<std::size_t>(H)].setZero();
  for (int i = 1; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < NX; ++j) {
      de_[k][j] = e_on_[k][static_cast<std::size_t>(j)]
                      ? -(rte_[k][j] + hxe_[k][j] * dx_[k][j]) / hee_[k][j]
                      : 0.0;
    }
  }
  // Bound slack and multiplier directions: dt = D dv + rp, dlam = -(rc + lam dt) / t.
  auto rec = [&](auto& b, std::size_t k, int j, double ddv) {
    const auto jj = static_cast<std::size_t>(j);
    if (!b.on[k][jj]) {
      b.dt[k][j] = 0.0;
      b.dlam[k][j] = 0.0;
      return;
    }
    double rc = b.t[k][j] * b.lam[k][j];
    if (corrector) rc += b.dt_aff[k][j] * b.dlam_aff[k][j] - sigma_mu;
    const double dt = ddv + b.rp[k][j];
    b.dt[k][j] = dt;
    b.dlam[k][j] = -(rc + b.lam[k][j] * dt) / b.t[k][j];
    if (!corrector) {
      b.dt_aff[k][j] = dt;
      b.dlam_aff[k][j] = b.dlam[k][j];
    }
  };
  for (int i = 0; i < H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < NU; ++j) {
      const double du = du_[k][j];
      const double ddu = du - (i == 0 ? 0.0 : du_[k - 1][j]);
      rec(umin_, k, j, du);
      rec(umax_, k, j, -du);
      rec(dumin_, k, j, ddu);
      rec(dumax_, k, j, -ddu);
    }
  }
  for (int i = 1; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < NX; ++j) {
      const double dx = dx_[k][j];
      const double de = de_[k][j];
      rec(xmin_, k, j, dx + de);
      rec(xmax_, k, j, -dx + de);
      rec(esl_, k, j, de);
    }
  }
}

template <int NX, int NU>
double RiccatiIpm<NX, NU>::max_step(bool affine) const {
  double a = 1.0;
  auto scan = [&](const auto& b) {
    const auto& dt = affine ? b.dt_aff : b.dt;
    const auto& dl = affine ? b.dlam_aff : b.dlam;
    for (std::size_t k = 0; k < b.on.size(); ++k) {
      for (std::size_t j = 0; j < b.on[k].size(); ++j) {
        if (!b.on[k][j]) continue;
        const int jj = static_cast<int>(j);
        if (dt[k][jj] < 0.0) a = std::min(a, -b.t[k][jj] / dt[k][jj]);
        if (dl[k][jj] < 0.0) a = std::min(a, -b.lam[k][jj] / dl[k][jj]);
      }
    }
  };
  scan(umin_);
  scan(umax_);
  scan(dumin_);
  scan(dumax_);
  scan(xmin_);
  scan(xmax_);
  scan(esl_);
  return a;
}

template <int NX, int NU>
void RiccatiIpm<NX, NU>::take_step(double alpha) {
  const int H = horizon_;
  for (int i = 0; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (i < H) u_[k] += alpha * du_[k];
    if (i >= 1) {
      x_[k] += alpha * dx_[k];
      e_[k] += alpha * de_[k];
      pi_[k] += alpha * dpi_[k];
    }
  }
  auto upd = [&](auto& b) {
    for (std::size_t k = 0; k < b.on.size(); ++k) {
      for (std::size_t j = 0; j < b.on[k].size(); ++j) {
        if (!b.on[k][j]) continue;
        const int jj = static_cast<int>(j);
        b.t[k][jj] += alpha * b.dt[k][jj];
        b.lam[k][jj] += alpha * b.dlam[k][jj];
      }
    }
  };
  upd(umin_);
  upd(umax_);
  upd(dumin_);
  upd(dumax_);
  upd(xmin_);
  upd(xmax_);
  upd(esl_);
}

// Copies between vectors of equal size reuse their storage: no allocation.
template <int NX, int NU>
void RiccatiIpm<NX, NU>::save_best() {
  x_best_ = x_;
  u_best_ = u_;
  e_best_ = e_;
  pi_best_ = pi_;
  for (auto* b : {&umin_, &umax_, &dumin_, &dumax_}) {
    b->t_best = b->t;
    b->lam_best = b->lam;
  }
  for (auto* b : {&xmin_, &xmax_, &esl_}) {
    b->t_best = b->t;
    b->lam_best = b->lam;
  }
}

template <int NX, int NU>
void RiccatiIpm<NX, NU>::restore_best() {
  x_ = x_best_;
  u_ = u_best_;
  e_ = e_best_;
  pi_ = pi_best_;
  for (auto* b : {&umin_, &umax_, &dumin_, &dumax_}) {
    b->t = b->t_best;
    b->lam = b->lam_best;
  }
  for (auto* b : {&xmin_, &xmax_, &esl_}) {
    b->t = b->t_best;
    b->lam = b->lam_best;
  }
}

template <int NX, int NU>
double RiccatiIpm<NX, NU>::objective(const Qp& qp) const {
  double f = 0.0;
  const int H = horizon_;
  for (int i = 0; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    f += x_[k].dot(qp.Q[k].cwiseProduct(x_[k])) + qp.q[k].dot(x_[k]);
    if (i < H) f += u_[k].dot(qp.R[k].cwiseProduct(u_[k])) + qp.r[k].dot(u_[k]);
    if (i >= 1) {
      for (int j = 0; j < NX; ++j) {
        if (e_on_[k][static_cast<std::size_t>(j)]) {
          f += qp.S[k][j] * e_[k][j] * e_[k][j] + qp.s[k][j] * e_[k][j];
        }
      }
    }
  }
  return f;
}

template <int NX, int NU>
void RiccatiIpm<NX, NU>::write_solution(Solution* sol) const {
  const int H = horizon_;
  for (int i = 0; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    sol->x[k] = x_[k];
    sol->u[k] = i < H ? u_[k] : VecU::Zero();
    sol->e[k] = i >= 1 ? e_[k] : VecX::Zero();
    sol->pi[k] = i >= 1 ? pi_[k] : VecX::Zero();
    sol->lam_umin[k] = umin_.lam[k];
    sol->lam_umax[k] = umax_.lam[k];
    sol->lam_dumin[k] = dumin_.lam[k];
    sol->lam_dumax[k] = dumax_.lam[k];
    sol->lam_xmin[k] = xmin_.lam[k];
    sol->lam_xmax[k] = xmax_.lam[k];
    sol->lam_e[k] = esl_.lam[k];
  }
}

template <int NX, int NU>
QpStats RiccatiIpm<NX, NU>::solve(const Qp& qp, Solution* sol) noexcept {
  QpStats st;
  if (!settings_error_.empty()) {
    st.status = QpStatus::kInvalidInput;
    st.message = settings_error_.c_str();
    return st;
  }
  int stage = -1;
  if (const char* msg = validate_qp(qp, sol, &stage)) {
    st.status = QpStatus::kInvalidInput;
    st.message = msg;
    st.stage = stage;
    return st;
  }
  if (const char* msg = check_hard_feasibility(qp, &stage)) {
    st.status = QpStatus::kInfeasible;
    st.message = msg;
    st.stage = stage;
    have_warm_ = false;
    return st;
  }
  setup_masks(qp);
  const bool warm = settings_.warm_start && have_warm_;
  if (warm) {
    warm_start(qp);
  } else {
    cold_start(qp);
  }
  iterate(qp, &st);
  if (warm && st.status != QpStatus::kSolved) {
    // An interior-point warm start can fail when the problem changed a lot since the
    // last cycle: fall back to a cold start (bounded cost: 2 x max_iterations).
    const int warm_its = st.iterations;
    cold_start(qp);
    iterate(qp, &st);
    st.iterations += warm_its;
  }
  st.objective = objective(qp);
  write_solution(sol);
  have_warm_ = st.status == QpStatus::kSolved;
  return st;
}

template <int NX, int NU>
void RiccatiIpm<NX, NU>::iterate(const Qp& qp, QpStats* stp) {
  QpStats& st = *stp;
  st.message = "";

  // Safeguard: the best iterate by the normalised residual merit is kept. At extreme
  // accuracy requests the barrier weights reach 1e20 and a late Newton step can be
  // inaccurate; the solver then stops and returns the best point instead of diverging.
  st.status = QpStatus::kMaxIterations;
  int it = 0;
  double best_merit = std::numeric_limits<double>::infinity();
  auto merit = [&]() {
    return std::max({res_primal_ / settings_.tol_primal,
                     res_dual_ / (settings_.tol_dual * dual_scale_), mu_ / settings_.tol_gap});
  };
  for (;; ++it) {
    constraint_values(qp);
    residuals(qp);
    const double mrt = merit();
    if (!std::isfinite(mrt)) {
      st.status = QpStatus::kNumericalError;
      st.message = "non-finite iterate";
      break;
    }
    if (mrt < best_merit) {
      best_merit = mrt;
      save_best();
    }
    if (mrt <= 1.0) {
      st.status = QpStatus::kSolved;
      break;
    }
    if (mrt > 1e6 * best_merit) {
      st.status = QpStatus::kNumericalError;
      st.message = "iterates diverged from the best point (ill-conditioned step)";
      break;
    }
    if (it >= settings_.max_iterations) {
      st.message = "iteration limit reached";
      break;
    }
    if (!factor(qp)) {
      st.status = QpStatus::kNumericalError;
      st.message = "Riccati factorisation failed (input Hessian not positive)";
      break;
    }
    if (m_ == 0) {
      solve_step(qp, false, 0.0);
      take_step(1.0);
      continue;
    }
    // Predictor (affine scaling) step.
    solve_step(qp, false, 0.0);
    const double a_aff = max_step(true);
    double comp_aff = 0.0;
    auto acc = [&](const auto& b) {
      for (std::size_t k = 0; k < b.on.size(); ++k) {
        for (std::size_t j = 0; j < b.on[k].size(); ++j) {
          if (b.on[k][j]) {
            const int jj = static_cast<int>(j);
            comp_aff +=
                (b.t[k][jj] + a_aff * b.dt_aff[k][jj]) * (b.lam[k][jj] + a_aff * b.dlam_aff[k][jj]);
          }
        }
      }
    };
    acc(umin_);
    acc(umax_);
    acc(dumin_);
    acc(dumax_);
    acc(xmin_);
    acc(xmax_);
    acc(esl_);
    const double mu_aff = comp_aff / m_;
    double sigma = mu_ > 0.0 ? mu_aff / mu_ : 0.0;
    sigma = std::min(1.0, sigma * sigma * sigma);
    // Corrector-centring step on the same factorisation.
    solve_step(qp, true, sigma * mu_);
    const double a = std::min(1.0, settings_.step_fraction * max_step(false));
    take_step(a);
  }
  if (st.status != QpStatus::kSolved && best_merit < std::numeric_limits<double>::infinity()) {
    restore_best();
    constraint_values(qp);
    residuals(qp);
    if (best_merit <= 1.0) st.status = QpStatus::kSolved;
  }
  st.primal_residual = res_primal_;
  st.dual_residual = res_dual_;
  st.duality_gap = mu_;
  if (st.status == QpStatus::kSolved) st.message = "";
  st.iterations = it;
}

}  // namespace kite::qp
