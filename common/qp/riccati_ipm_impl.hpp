// Implementation of qp/riccati_ipm.hpp (templates). Notation as in docs/qp-solver.md:
// an inequality row k reads g_k(v) = D_k v - d_k >= 0 with slack t_k > 0 and multiplier
// lam_k > 0; rp_k = g_k(v) - t_k; sig_k = lam_k / t_k. Internally the cost is written as
// 1/2 v' H v + g' v with H = 2 diag(Q, R, S) (the contract's cost has no 1/2).
//
// Layout for speed (docs/qp-solver.md, "implementation"): all rows of a stage sit in one
// fixed-size array, rows whose bound is off are kept inert (t = 1, lam = 0, rp = dt =
// dlam = 0, multiplied by on = 0 where a direction enters), and each Mehrotra iteration is
// five passes over the stages: evaluate (forward: the step just taken, residuals, 1/t and
// the barrier weights), factor_and_predict (backward: Riccati factors, predictor
// right-hand side), forward (predictor direction and step), correct (backward: corrector
// right-hand side), forward (corrector direction and step). 1/t and 1/lam are formed once
// per row and iteration (evaluate); the forward passes' ratio test multiplies by them.
#pragma once

#include "qp/riccati_ipm.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace kite::qp {

namespace detail {
inline double amax(double a, double b) { return a > b ? a : b; }
// Two doubles in one 128-bit register (GCC/Clang vector extension; SSE2 on x86-64).
using V2 = double __attribute__((vector_size(16)));
inline V2 load2(const double* p) {
  V2 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store2(double* p, V2 v) { std::memcpy(p, &v, sizeof v); }
// Element-wise max (a > b ? a : b, as amax; maxpd on x86-64).
inline V2 vmax(V2 a, V2 b) {
#if defined(__SSE2__)
  return _mm_max_pd(a, b);
#else
  V2 m;
  m[0] = a[0] > b[0] ? a[0] : b[0];
  m[1] = a[1] > b[1] ? a[1] : b[1];
  return m;
#endif
}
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
  for (auto* v :
       {&x_,   &e_,    &pi_,  &x_old_, &e_old_,   &pi_old_, &x_best_, &e_best_, &pi_best_, &rdx_,
        &rde_, &rdyn_, &qxx_, &hxe_,   &hee_inv_, &rte_,    &rtx_,    &dx_,     &de_,      &dpi_}) {
    v->assign(n, VecX::Zero());
  }
  for (auto* v : {&u_, &u_old_, &u_best_, &rdu_, &rtu_, &rtw_, &du_, &k_}) {
    v->assign(n, VecU::Zero());
  }
  // Row arrays padded to an even length (two rows per 128-bit vector in forward); the pad
  // row is off like every row whose bound does not exist.
  const auto nr0 = n * static_cast<std::size_t>(NB);
  const auto nr = nr0 + (nr0 & 1U);
  for (auto* v : {&on_, &bnd_, &g_, &lam_, &rp_, &sig_, &beta_, &w_, &beta_c_, &dd_, &dt_, &dlam_,
                  &dt_aff_, &dlam_aff_, &lam_old_, &lam_best_}) {
    v->assign(nr, 0.0);
  }
  for (auto* v : {&t_, &inv_t_, &inv_lam_, &off_, &t_old_, &t_best_}) v->assign(nr, 1.0);
  P_.assign(n, MatZ::Zero());
  p_.assign(n, VecZ::Zero());
  K_.assign(n, MatUZ::Zero());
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
  if (data_plausible(qp)) return nullptr;
  // Something is wrong: find the first culprit (stage order, field order as below).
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

// One pass over the data without early exits: true iff every check of validate_qp's stage
// loop holds. 0 * v is 0 for finite v and NaN for inf or NaN, so the sum `fin` stays 0
// exactly when every value that must be finite is; a comparison with a NaN is false.
template <int NX, int NU>
bool RiccatiIpm<NX, NU>::data_plausible(const Qp& qp) const {
  const int H = horizon_;
  double fin = 0.0;
  bool ok = true;
  for (int i = 0; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < NX; ++j) {
      fin += 0.0 * qp.Q[k][j] + 0.0 * qp.q[k][j];
      ok &= qp.Q[k][j] >= 0.0;
    }
    if (i < H) {
      for (int j = 0; j < NX * NX; ++j) fin += 0.0 * qp.A[k].data()[j];
      for (int j = 0; j < NX * NU; ++j) fin += 0.0 * qp.B[k].data()[j];
      for (int j = 0; j < NX; ++j) fin += 0.0 * qp.c[k][j];
      for (int j = 0; j < NU; ++j) {
        fin += 0.0 * qp.R[k][j] + 0.0 * qp.r[k][j];
        ok &= qp.R[k][j] > 0.0;
        ok &= qp.umin[k][j] <= qp.umax[k][j];  // false if either is NaN
        ok &= qp.dumin[k][j] <= qp.dumax[k][j];
      }
    }
    if (i >= 1) {
      for (int j = 0; j < NX; ++j) {
        fin += 0.0 * qp.S[k][j] + 0.0 * qp.s[k][j];
        ok &= qp.S[k][j] > 0.0;
        ok &= qp.xmin[k][j] <= qp.xmax[k][j];
      }
    }
  }
  return ok && fin == 0.0;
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
  // One pass without branches on the data: per row on (1/0), off = 1 - on, the bound (0
  // when off), the row count m_, and the constant terms of the scale of the dual test,
  // max(1, |r|, |q|, |s| of existing slacks) (evaluate adds the iterate's).
  const int H = horizon_;
  int m = 0;
  double ds = 1.0;
  for (int i = 0; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    double* on = on_.data() + k * NB;
    double* off = off_.data() + k * NB;
    double* b = bnd_.data() + k * NB;
    auto set = [&](int r, bool exists, double v) {
      const bool ok = exists && Qp::is_bound(v);
      on[r] = ok ? 1.0 : 0.0;
      off[r] = ok ? 0.0 : 1.0;
      b[r] = ok ? v : 0.0;
      m += ok ? 1 : 0;
    };
    const bool has_u = i < H, has_x = i >= 1;
    for (int j = 0; j < NU; ++j) {
      set(kUmin + j, has_u, qp.umin[k][j]);
      set(kUmax + j, has_u, qp.umax[k][j]);
      set(kDumin + j, has_u, qp.dumin[k][j]);
      set(kDumax + j, has_u, qp.dumax[k][j]);
      if (has_u) ds = std::max(ds, std::abs(qp.r[k][j]));
    }
    for (int j = 0; j < NX; ++j) {
      set(kXmin + j, has_x, qp.xmin[k][j]);
      set(kXmax + j, has_x, qp.xmax[k][j]);
      const bool e = on[kXmin + j] != 0.0 || on[kXmax + j] != 0.0;
      set(kEsl + j, e, 0.0);
      if (has_x) ds = std::max(ds, std::abs(qp.q[k][j]));
      if (e) ds = std::max(ds, std::abs(qp.s[k][j]));
    }
  }
  m_ = m;
  data_scale_ = ds;
}

// g(v) of every row; rows that cannot exist at a stage (inputs at H, states at 0) stay 0,
// and off rows have bound value 0, so every value is finite and `on` cancels it.
template <int NX, int NU>
void RiccatiIpm<NX, NU>::row_values(const Qp& qp) {
  const int H = horizon_;
  double* g = g_.data();
  const double* b = bnd_.data();
  for (int i = 0; i < H; ++i, g += NB, b += NB) {
    const auto k = static_cast<std::size_t>(i);
    const VecU& w = i == 0 ? qp.u_prev : u_[k - 1];
    const VecU& uk = u_[k];
    for (int j = 0; j < NU; ++j) {
      const double u = uk[j];
      const double du = u - w[j];
      g[kUmin + j] = u - b[kUmin + j];
      g[kUmax + j] = b[kUmax + j] - u;
      g[kDumin + j] = du - b[kDumin + j];
      g[kDumax + j] = b[kDumax + j] - du;
    }
  }
  g = g_.data() + NB;
  b = bnd_.data() + NB;
  for (int i = 1; i <= H; ++i, g += NB, b += NB) {
    const auto k = static_cast<std::size_t>(i);
    const VecX& xk = x_[k];
    const VecX& ek = e_[k];
    for (int j = 0; j < NX; ++j) {
      const double x = xk[j];
      const double e = ek[j];
      g[kXmin + j] = x - b[kXmin + j] + e;
      g[kXmax + j] = b[kXmax + j] - x + e;
      g[kEsl + j] = e;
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
    const double* on = on_.data() + k * NB;
    const double* b = bnd_.data() + k * NB;
    for (int j = 0; j < NU; ++j) {
      double lo = -1e300, hi = 1e300;
      if (on[kUmin + j] != 0.0) lo = b[kUmin + j];
      if (on[kUmax + j] != 0.0) hi = b[kUmax + j];
      double lo2 = lo, hi2 = hi;
      if (on[kDumin + j] != 0.0) lo2 = std::max(lo2, prev[j] + b[kDumin + j]);
      if (on[kDumax + j] != 0.0) hi2 = std::min(hi2, prev[j] + b[kDumax + j]);
      if (lo2 <= hi2) {
        lo = lo2;
        hi = hi2;
      }
      u_[k][j] = std::min(std::max(0.0, lo), hi);
    }
    prev = u_[k];
    x_[k + 1] = qp.A[k] * x_[k] + qp.B[k] * u_[k] + qp.c[k];
  }
  u_[static_cast<std::size_t>(H)].setZero();
  pi_[0].setZero();
  e_[0].setZero();
  for (int i = 1; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double* on = on_.data() + k * NB;
    const double* b = bnd_.data() + k * NB;
    pi_[k].setZero();
    for (int j = 0; j < NX; ++j) {
      double v = 0.0;
      if (on[kXmin + j] != 0.0) v = std::max(v, b[kXmin + j] - x_[k][j]);
      if (on[kXmax + j] != 0.0) v = std::max(v, x_[k][j] - b[kXmax + j]);
      e_[k][j] = on[kEsl + j] != 0.0 ? v : 0.0;
    }
  }
  // Slacks and multipliers on one complementarity level mu0 = init_slack * lam0 (rows
  // with g(v0) < init_slack; with init_centred every row: lam = mu0 / t). The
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
  row_values(qp);
  const std::size_t nr = on_.size();
  for (std::size_t r = 0; r < nr; ++r) {
    if (on_[r] != 0.0) {
      t_[r] = std::max(g_[r], mu0 / l0);
      lam_[r] = settings_.init_centred ? mu0 / t_[r] : l0;
    } else {
      t_[r] = 1.0;
      lam_[r] = 0.0;
    }
  }
  for (int i = 1; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double* on = on_.data() + k * NB;
    const double* b = bnd_.data() + k * NB;
    double* t = t_.data() + k * NB;
    double* lam = lam_.data() + k * NB;
    for (int j = 0; j < NX; ++j) {
      if (on[kEsl + j] == 0.0 || e_[k][j] <= 0.0) continue;
      const double l = std::max(l0, 2.0 * qp.S[k][j] * e_[k][j] + qp.s[k][j]);
      if (on[kXmin + j] != 0.0 && x_[k][j] < b[kXmin + j]) {
        lam[kXmin + j] = l;
        t[kXmin + j] = mu0 / l;
      }
      if (on[kXmax + j] != 0.0 && x_[k][j] > b[kXmax + j]) {
        lam[kXmax + j] = l;
        t[kXmax + j] = mu0 / l;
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
  // Input rows of stages 0..H-2 and state rows of stages 1..H-1 take the next stage's:
  // rows [d0, d1) take rows [d0 + NB, d1 + NB), three blocks in increasing order (the same
  // forward copy as stage by stage; the state rows of stage 0 and the input rows of stage
  // H-1 stay).
  auto move_rows = [&](std::size_t d0, std::size_t d1) {
    const auto s0 = static_cast<std::ptrdiff_t>(d0 + NB), s1 = static_cast<std::ptrdiff_t>(d1 + NB);
    std::copy(t_.begin() + s0, t_.begin() + s1, t_.begin() + static_cast<std::ptrdiff_t>(d0));
    std::copy(lam_.begin() + s0, lam_.begin() + s1, lam_.begin() + static_cast<std::ptrdiff_t>(d0));
  };
  if (H >= 2) {
    const auto nb = static_cast<std::size_t>(NB);
    const auto last = static_cast<std::size_t>(H - 1) * nb;
    move_rows(0, kXmin);
    move_rows(nb, last);
    move_rows(last + kXmin, last + nb);
  }
  const double fl = settings_.warm_floor;
  const double wmu = settings_.warm_mu;
  const std::size_t nr = on_.size();
  for (std::size_t r = 0; r < nr; ++r) {
    if (on_[r] == 0.0) {
      t_[r] = 1.0;
      lam_[r] = 0.0;
    } else if (wmu <= 0.0) {
      t_[r] = std::max(t_[r], fl);
      lam_[r] = std::max(lam_[r], fl);
    } else if (lam_[r] >= t_[r]) {
      lam_[r] = std::max(lam_[r], fl);
      t_[r] = wmu / lam_[r];
    } else {
      t_[r] = std::max(t_[r], fl);
      lam_[r] = wmu / t_[r];
    }
  }
  e_[0].setZero();
  for (int i = 1; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < NX; ++j) {
      if (on_[k * NB + kEsl + j] == 0.0) e_[k][j] = 0.0;
    }
  }
}

// One pass over the stages: (after a step) the updated iterate, then per row the residual
// rp = g - t, the complementarity, 1/t, 1/lam, sig = lam/t and the predictor's
// beta = (t lam + lam rp)/t = sig (t + rp); per stage the dynamics residual and the
// Lagrangian gradient in x, u, e with their norms and the scale of the dual test.
template <int NX, int NU>
template <bool kStep>
void RiccatiIpm<NX, NU>::evaluate(const Qp& qp, double alpha) {
  using detail::amax;
  using detail::inf_norm;
  const int H = horizon_;
  if constexpr (kStep) {
    // The new point goes into the *_old_ buffers, which are then swapped with the current
    // ones: the point before the step stays available to the safeguard without a copy.
    for (int i = 0; i <= H; ++i) {
      const auto k = static_cast<std::size_t>(i);
      u_old_[k] = i < H ? VecU(u_[k] + alpha * du_[k]) : u_[k];
      if (i >= 1) {
        x_old_[k] = x_[k] + alpha * dx_[k];
        e_old_[k] = e_[k] + alpha * de_[k];
        pi_old_[k] = pi_[k] + alpha * dpi_[k];
      } else {
        x_old_[k] = x_[k];
        e_old_[k] = e_[k];
        pi_old_[k] = pi_[k];
      }
    }
    std::swap(x_, x_old_);
    std::swap(u_, u_old_);
    std::swap(e_, e_old_);
    std::swap(pi_, pi_old_);
  }
  double rp = 0.0, rd = 0.0, scale = data_scale_, comp = 0.0, lam_max = 0.0;
  detail::V2 rp2 = {0.0, 0.0}, comp2 = {0.0, 0.0}, lmax2 = {0.0, 0.0};
  for (int i = 0; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const std::size_t o = k * NB;
    const double* on = on_.data() + o;
    const double* b = bnd_.data() + o;
    // With kStep the rows' new slack and multiplier are written to the *_old_ buffers
    // (swapped in at the end); t and lam point to where the current values are.
    const double* t_now = t_.data() + o;
    const double* lam_now = lam_.data() + o;
    double* t = (kStep ? t_old_ : t_).data() + o;
    double* lam = (kStep ? lam_old_ : lam_).data() + o;
    double g[NB] = {};
    if (i < H) {
      const VecU& w = i == 0 ? qp.u_prev : u_[k - 1];
      for (int j = 0; j < NU; ++j) {
        const double u = u_[k][j];
        const double du = u - w[j];
        g[kUmin + j] = u - b[kUmin + j];
        g[kUmax + j] = b[kUmax + j] - u;
        g[kDumin + j] = du - b[kDumin + j];
        g[kDumax + j] = b[kDumax + j] - du;
      }
    }
    if (i >= 1) {
      for (int j = 0; j < NX; ++j) {
        const double x = x_[k][j];
        const double e = e_[k][j];
        g[kXmin + j] = x - b[kXmin + j] + e;
        g[kXmax + j] = b[kXmax + j] - x + e;
        g[kEsl + j] = e;
      }
    }
    {
      // Element-wise, two rows per step in 128-bit vectors (GCC/Clang vector extension,
      // SSE2 on x86-64 without -march: two divisions per instruction), with the norm of
      // rp, the complementarity sum and the largest multiplier (for the dual scale)
      // accumulated per vector lane; an odd last row of a stage goes to the scalars.
      using detail::V2;
      const double* dt = dt_.data() + o;
      const double* dl = dlam_.data() + o;
      const double* off = off_.data() + o;
      double* rpv = rp_.data() + o;
      double* it = inv_t_.data() + o;
      double* il = inv_lam_.data() + o;
      double* sig = sig_.data() + o;
      double* beta = beta_.data() + o;
      int r = 0;
      for (; r + 1 < NB; r += 2) {
        V2 tr = detail::load2(t_now + r), lr = detail::load2(lam_now + r);
        if constexpr (kStep) {
          tr += alpha * detail::load2(dt + r);
          lr += alpha * detail::load2(dl + r);
          detail::store2(t + r, tr);
          detail::store2(lam + r, lr);
        }
        const V2 v = detail::load2(on + r) * (detail::load2(g + r) - tr);
        detail::store2(rpv + r, v);
        const V2 inv = 1.0 / tr;
        const V2 sg = lr * inv;
        detail::store2(it + r, inv);
        detail::store2(il + r, 1.0 / (lr + detail::load2(off + r)));
        detail::store2(sig + r, sg);
        detail::store2(beta + r, sg * (tr + v));
        rp2 = detail::vmax(rp2, detail::vmax(v, -v));
        comp2 += tr * lr;
        lmax2 = detail::vmax(lmax2, lr);
      }
      for (; r < NB; ++r) {
        double tr = t_now[r], lr = lam_now[r];
        if constexpr (kStep) {
          tr += alpha * dt[r];
          lr += alpha * dl[r];
          t[r] = tr;
          lam[r] = lr;
        }
        const double v = on[r] * (g[r] - tr);
        rpv[r] = v;
        const double inv = 1.0 / tr;
        const double sg = lr * inv;
        it[r] = inv;
        il[r] = 1.0 / (lr + off[r]);
        sig[r] = sg;
        beta[r] = sg * (tr + v);
        rp = amax(rp, std::abs(v));
        comp += tr * lr;
        lam_max = amax(lam_max, lr);
      }
    }
    if (i < H) {
      rdyn_[k] = qp.A[k] * x_[k] + qp.B[k] * u_[k] + qp.c[k] - x_[k + 1];
      rp = amax(rp, inf_norm(rdyn_[k]));
    }
    if (i >= 1) {
      // Stationarity in u_{i-1}: the rate rows of stage i contain -u_{i-1} (stage H has
      // none); formed here, when the multipliers of both stages are up to date.
      const auto km = k - 1;
      const double* lm = lam - NB;
      const VecU hu = 2.0 * qp.R[km].cwiseProduct(u_[km]);
      const VecU bp = qp.B[km].transpose() * pi_[k];
      for (int j = 0; j < NU; ++j) {
        const double r = hu[j] + qp.r[km][j] + bp[j] - lm[kUmin + j] + lm[kUmax + j] -
                         lm[kDumin + j] + lm[kDumax + j] + lam[kDumin + j] - lam[kDumax + j];
        rdu_[km][j] = r;
        rd = amax(rd, std::abs(r));
        scale = amax(scale, amax(std::abs(hu[j]), std::abs(bp[j])));
      }
      const VecX hx = 2.0 * qp.Q[k].cwiseProduct(x_[k]);
      VecX ap = VecX::Zero();
      if (i < H) ap = qp.A[k].transpose() * pi_[k + 1];
      scale = amax(scale, amax(inf_norm(hx), amax(inf_norm(pi_[k]), inf_norm(ap))));
      for (int j = 0; j < NX; ++j) {
        const double lmin = lam[kXmin + j], lmax = lam[kXmax + j], le = lam[kEsl + j];
        const double r = hx[j] + qp.q[k][j] - pi_[k][j] - lmin + lmax + ap[j];
        rdx_[k][j] = r;
        rd = amax(rd, std::abs(r));
        const double on_e = on[kEsl + j];
        const double he = 2.0 * qp.S[k][j] * e_[k][j];
        const double re = on_e * (he + qp.s[k][j] - lmin - lmax - le);
        rde_[k][j] = re;
        rd = amax(rd, std::abs(re));
        scale = amax(scale, std::abs(he));
      }
    }
  }
  if constexpr (kStep) {
    std::swap(t_, t_old_);
    std::swap(lam_, lam_old_);
  }
  // The multipliers of all rows enter the scale of the dual test (off rows are 0).
  res_primal_ = amax(rp, amax(rp2[0], rp2[1]));
  res_dual_ = rd;
  dual_scale_ = amax(scale, amax(lam_max, amax(lmax2[0], lmax2[1])));
  comp += comp2[0] + comp2[1];
  comp_ = comp;
  mu_ = m_ > 0 ? comp / m_ : 0.0;
}

// Reduced right-hand side of stage i, r~ = r_d + D' beta, then the slack elimination on x.
template <int NX, int NU>
void RiccatiIpm<NX, NU>::stage_rhs(int i, const double* beta) {
  const auto k = static_cast<std::size_t>(i);
  if (i >= 1) {
    for (int j = 0; j < NX; ++j) {
      const double bmin = beta[kXmin + j], bmax = beta[kXmax + j];
      const double rte = rde_[k][j] + bmin + bmax + beta[kEsl + j];
      rte_[k][j] = rte;
      rtx_[k][j] = rdx_[k][j] + bmin - bmax - hxe_[k][j] * hee_inv_[k][j] * rte;
    }
  }
  if (i < horizon_) {
    for (int j = 0; j < NU; ++j) {
      const double bdmin = beta[kDumin + j], bdmax = beta[kDumax + j];
      rtu_[k][j] = rdu_[k][j] + beta[kUmin + j] - beta[kUmax + j] + bdmin - bdmax;
      rtw_[k][j] = bdmax - bdmin;
    }
  }
}

// Affine part of the value function at stage i (needs the factors of stage i and p_{i+1}).
template <int NX, int NU>
void RiccatiIpm<NX, NU>::vector_stage(const Qp& qp, int i) {
  const auto k = static_cast<std::size_t>(i);
  if (i == horizon_) {
    p_[k].setZero();
    p_[k].template head<NX>() = rtx_[k];
    return;
  }
  const VecZ pe = P_[k + 1].template leftCols<NX>() * rdyn_[k] + p_[k + 1];
  const VecU rue = rtu_[k] + qp.B[k].transpose() * pe.template head<NX>() + pe.template tail<NU>();
  k_[k] = -Rinv_[k] * rue;
  if (i > 0) {
    p_[k].template head<NX>() = rtx_[k] + qp.A[k].transpose() * pe.template head<NX>() +
                                K_[k].template leftCols<NX>().transpose() * rue;
    p_[k].template tail<NU>() = rtw_[k] + K_[k].template rightCols<NU>().transpose() * rue;
  }
}

template <int NX, int NU>
bool RiccatiIpm<NX, NU>::factor_and_predict(const Qp& qp) {
  const int H = horizon_;
  // 1/t, sig and the predictor's beta per row come from evaluate().
  for (int i = H; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const double* sig = sig_.data() + k * NB;
    const double* on = on_.data() + k * NB;
    // Slack elimination per component (docs/qp-solver.md, "soft bounds"):
    //   [s1+s2, s2-s1; s2-s1, h+s1+s2+s3] with s1 = sig_xmax, s2 = sig_xmin, s3 = sig_e,
    // h = 2 S. Its Schur complement on x is written without the cancelling difference.
    if (i >= 1) {
      for (int j = 0; j < NX; ++j) {
        double q = 2.0 * qp.Q[k][j];
        if (on[kEsl + j] != 0.0) {
          const double s1 = sig[kXmax + j], s2 = sig[kXmin + j], s3 = sig[kEsl + j];
          const double h = 2.0 * qp.S[k][j];
          const double dinv = 1.0 / (h + s1 + s2 + s3);
          hee_inv_[k][j] = dinv;
          hxe_[k][j] = s2 - s1;
          q += ((s1 + s2) * (h + s3) + 4.0 * s1 * s2) * dinv;
        } else {
          hee_inv_[k][j] = 1.0;
          hxe_[k][j] = 0.0;
        }
        qxx_[k][j] = q;
      }
    }
    stage_rhs(i, beta_.data() + k * NB);
    if (i == H) {
      P_[k].setZero();
      P_[k].template topLeftCorner<NX, NX>() = qxx_[k].asDiagonal();
      vector_stage(qp, i);
      continue;
    }
    // Riccati step on z = [x; w], Abar = [A 0; 0 0], Bbar = [B; I], stage Hessian
    // [diag(qxx, ww), M; M', diag(ruu)] with M = [0; -diag(ww)].
    VecU ww, ru;
    for (int j = 0; j < NU; ++j) {
      ww[j] = sig[kDumin + j] + sig[kDumax + j];
      ru[j] = 2.0 * qp.R[k][j] + sig[kUmin + j] + sig[kUmax + j];
    }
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
    if constexpr (NU > 1) R0 = 0.5 * (R0 + R0.transpose()).eval();
    R0.diagonal() += ru;
    MatU Re = R0;
    Re.diagonal() += ww;
    MatUZ Se;
    Se.template leftCols<NX>() =
        B.transpose() * PA.template topRows<NX>() + PA.template bottomRows<NU>();
    Se.template rightCols<NU>() = -MatU(ww.asDiagonal());
    if constexpr (NU == 1) {
      // Re is 1x1 for the kite: positivity check and reciprocal instead of a Cholesky.
      double re = Re(0, 0);
      if (!(re > 0.0)) {
        // Rounding made R0 indefinite: retry once with a tiny shift of the diagonal.
        re += 1e-12 * (1.0 + std::abs(re));
        if (!(re > 0.0)) return false;
      }
      Rinv_[k](0, 0) = 1.0 / re;
    } else {
      Eigen::LLT<MatU> llt(Re);
      if (llt.info() != Eigen::Success) {
        Re.diagonal().array() += 1e-12 * (1.0 + Re.diagonal().cwiseAbs().maxCoeff());
        llt.compute(Re);
        if (llt.info() != Eigen::Success) return false;
      }
      // Closed-form inverse (Eigen, sizes <= 4): cheaper than triangular solves here.
      Rinv_[k] = Re.inverse();
    }
    K_[k] = -Rinv_[k] * Se;
    if (i > 0) {
      const auto Sx = Se.template leftCols<NX>();
      const auto Kx = K_[k].template leftCols<NX>();
      MatZ& Pn = P_[k];
      Eigen::Matrix<double, NX, NX> pxx =
          A.transpose() * PA.template topRows<NX>() + Sx.transpose() * Kx;
      pxx.diagonal() += qxx_[k];
      Pn.template topLeftCorner<NX, NX>() = 0.5 * (pxx + pxx.transpose());
      // x-w block: Sx' K_w with K_w = Re^-1 W.
      const Eigen::Matrix<double, NX, NU> pxw = Sx.transpose() * K_[k].template rightCols<NU>();
      Pn.template topRightCorner<NX, NU>() = pxw;
      Pn.template bottomLeftCorner<NU, NX>() = pxw.transpose();
      // w-w block: W Re^-1 R0.
      const MatU pww = ww.asDiagonal() * (Rinv_[k] * R0);
      if constexpr (NU == 1) {
        Pn.template bottomRightCorner<NU, NU>() = pww;
      } else {
        Pn.template bottomRightCorner<NU, NU>() = 0.5 * (pww + pww.transpose());
      }
    }
    vector_stage(qp, i);
  }
  return true;
}

// Corrector: rc = t lam + dt_aff dlam_aff - sigma mu, so beta and dlam differ from the
// predictor's by w = (dt_aff dlam_aff - sigma mu)/t; only the vector recursion is redone.
template <int NX, int NU>
void RiccatiIpm<NX, NU>::correct(const Qp& qp, double sigma_mu) {
  for (int i = horizon_; i >= 0; --i) {
    const std::size_t o = static_cast<std::size_t>(i) * NB;
    const double* on = on_.data() + o;
    const double* it = inv_t_.data() + o;
    const double* dta = dt_aff_.data() + o;
    const double* dla = dlam_aff_.data() + o;
    const double* beta = beta_.data() + o;
    double* w = w_.data() + o;
    double bc[NB];
    int r = 0;
    for (; r + 1 < NB; r += 2) {  // two rows per 128-bit vector, as in evaluate
      const detail::V2 v =
          (detail::load2(dta + r) * detail::load2(dla + r) - detail::load2(on + r) * sigma_mu) *
          detail::load2(it + r);
      detail::store2(w + r, v);
      detail::store2(bc + r, detail::load2(beta + r) + v);
    }
    for (; r < NB; ++r) {
      const double v = (dta[r] * dla[r] - on[r] * sigma_mu) * it[r];
      w[r] = v;
      bc[r] = beta[r] + v;
    }
    stage_rhs(i, bc);
    vector_stage(qp, i);
  }
}

template <int NX, int NU>
template <bool kAffine>
double RiccatiIpm<NX, NU>::forward(const Qp& qp, double* s1, double* s2) {
  const int H = horizon_;
  // Stage recursion: dz_0 = [dx_0; du_{-1}] = 0 because x_0 and u_{-1} are data. dd_ gets
  // D dv per row. The affine pass only needs the row directions: it keeps the primal
  // direction in dz and leaves du_, dx_, de_, dpi_ (the step's) to the corrector pass.
  VecZ dz = VecZ::Zero();
  for (int i = 0; i < H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const VecU du = K_[k] * dz + k_[k];
    double* ddu = dd_.data() + k * NB;
    for (int j = 0; j < NU; ++j) {
      const double d = du[j];
      const double dd = d - dz[NX + j];
      ddu[kUmin + j] = d;
      ddu[kUmax + j] = -d;
      ddu[kDumin + j] = dd;
      ddu[kDumax + j] = -dd;
    }
    const VecX dx = qp.A[k] * dz.template head<NX>() + qp.B[k] * du + rdyn_[k];
    dz.template head<NX>() = dx;
    dz.template tail<NU>() = du;
    if constexpr (!kAffine) {
      du_[k] = du;
      dx_[k + 1] = dx;
      dpi_[k + 1] = P_[k + 1].template topRows<NX>() * dz + p_[k + 1].template head<NX>();
    }
    double* ddx = dd_.data() + (k + 1) * NB;
    for (int j = 0; j < NX; ++j) {
      const double de = -(rte_[k + 1][j] + hxe_[k + 1][j] * dx[j]) * hee_inv_[k + 1][j];
      if constexpr (!kAffine) de_[k + 1][j] = de;
      ddx[kXmin + j] = dx[j] + de;
      ddx[kXmax + j] = -dx[j] + de;
      ddx[kEsl + j] = de;
    }
  }
  if constexpr (!kAffine) {
    dx_[0].setZero();
    du_[static_cast<std::size_t>(H)].setZero();
  }
  // Rows, two per step in 128-bit vectors (the row arrays have even length): dt = D dv +
  // rp, dlam = -(rc + lam dt)/t = -lam - sig dt (- w in the corrector). Ratio test without
  // a division or a branch per row: t + a dt >= 0 and lam + a dlam >= 0 for all rows iff
  // a <= 1/m with m = max(-dt/t, -dlam/lam) = max(-dt (1/t), -dlam (1/lam)), the
  // reciprocals from evaluate (off rows: dt = dlam = 0).
  using detail::V2;
  const std::size_t nr = on_.size();
  const double* on = on_.data();
  const double* ddv = dd_.data();
  const double* rp = rp_.data();
  const double* t = t_.data();
  const double* lam = lam_.data();
  const double* sig = sig_.data();
  const double* it = inv_t_.data();
  const double* il = inv_lam_.data();
  const double* w = w_.data();
  double* dtv = dt_.data();
  double* dlv = dlam_.data();
  double* dta = dt_aff_.data();
  double* dla = dlam_aff_.data();
  V2 m2 = {0.0, 0.0}, sum1 = {0.0, 0.0}, sum2 = {0.0, 0.0};
  for (std::size_t r = 0; r < nr; r += 2) {
    const V2 dt = detail::load2(on + r) * detail::load2(ddv + r) + detail::load2(rp + r);
    const V2 lr = detail::load2(lam + r);
    V2 dl = -lr - detail::load2(sig + r) * dt;
    if constexpr (!kAffine) {
      dl -= detail::load2(w + r);
      detail::store2(dtv + r, dt);
      detail::store2(dlv + r, dl);
    } else {
      // The affine direction is only needed by the corrector (its step is not taken).
      detail::store2(dta + r, dt);
      detail::store2(dla + r, dl);
      sum1 += detail::load2(t + r) * dl + lr * dt;
      sum2 += dt * dl;
    }
    m2 = detail::vmax(m2, detail::vmax(-dt * detail::load2(it + r), -dl * detail::load2(il + r)));
  }
  *s1 = sum1[0] + sum1[1];
  *s2 = sum2[0] + sum2[1];
  const double m = detail::amax(m2[0], m2[1]);
  return m > 1.0 ? 1.0 / m : 1.0;
}

template <int NX, int NU>
void RiccatiIpm<NX, NU>::step(const Qp& qp, double alpha, Best* best) {
  evaluate<true>(qp, alpha);
  if (*best == Best::kCurrent) *best = Best::kOld;
}

// Copies between vectors of equal size reuse their storage: no allocation.
template <int NX, int NU>
void RiccatiIpm<NX, NU>::save_old_as_best() {
  x_best_ = x_old_;
  u_best_ = u_old_;
  e_best_ = e_old_;
  pi_best_ = pi_old_;
  t_best_ = t_old_;
  lam_best_ = lam_old_;
}

// Makes the best iterate the current one (swaps, no copy; kCurrent: nothing to do).
template <int NX, int NU>
void RiccatiIpm<NX, NU>::restore(Best best) {
  auto swap_in = [this](std::vector<VecX>& x, std::vector<VecU>& u, std::vector<VecX>& e,
                        std::vector<VecX>& pi, std::vector<double>& t, std::vector<double>& lam) {
    std::swap(x_, x);
    std::swap(u_, u);
    std::swap(e_, e);
    std::swap(pi_, pi);
    std::swap(t_, t);
    std::swap(lam_, lam);
  };
  if (best == Best::kOld) swap_in(x_old_, u_old_, e_old_, pi_old_, t_old_, lam_old_);
  if (best == Best::kSaved) swap_in(x_best_, u_best_, e_best_, pi_best_, t_best_, lam_best_);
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
        if (on_[k * NB + kEsl + j] != 0.0) {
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
    const double* lam = lam_.data() + k * NB;
    sol->x[k] = x_[k];
    sol->u[k] = i < H ? u_[k] : VecU::Zero();
    sol->e[k] = i >= 1 ? e_[k] : VecX::Zero();
    sol->pi[k] = i >= 1 ? pi_[k] : VecX::Zero();
    for (int j = 0; j < NU; ++j) {
      sol->lam_umin[k][j] = lam[kUmin + j];
      sol->lam_umax[k][j] = lam[kUmax + j];
      sol->lam_dumin[k][j] = lam[kDumin + j];
      sol->lam_dumax[k][j] = lam[kDumax + j];
    }
    for (int j = 0; j < NX; ++j) {
      sol->lam_xmin[k][j] = lam[kXmin + j];
      sol->lam_xmax[k][j] = lam[kXmax + j];
      sol->lam_e[k][j] = lam[kEsl + j];
    }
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
  if (warm) {
    iterate(qp, std::min(settings_.max_iterations, settings_.warm_max_iterations),
            settings_.warm_min_step, &st);
  } else {
    iterate(qp, settings_.max_iterations, 0.0, &st);
  }
  if (warm && st.status != QpStatus::kSolved) {
    // An interior-point warm start can fail when the problem changed a lot since the
    // last cycle (it stalls or reaches its cap): fall back to a cold start (bounded cost:
    // warm_max_iterations + max_iterations).
    const int warm_its = st.iterations;
    cold_start(qp);
    iterate(qp, settings_.max_iterations, 0.0, &st);
    st.iterations += warm_its;
  }
  st.objective = objective(qp);
  write_solution(sol);
  have_warm_ = st.status == QpStatus::kSolved;
  return st;
}

template <int NX, int NU>
void RiccatiIpm<NX, NU>::iterate(const Qp& qp, int max_iterations, double min_step, QpStats* stp) {
  QpStats& st = *stp;
  st.message = "";

  // Safeguard: the best iterate by the normalised residual merit is kept. At extreme
  // accuracy requests the barrier weights reach 1e20 and a late Newton step can be
  // inaccurate; the solver then stops and returns the best point instead of diverging.
  st.status = QpStatus::kMaxIterations;
  int it = 0;
  double best_merit = std::numeric_limits<double>::infinity();
  Best best = Best::kNone;
  auto merit = [&]() {
    return std::max({res_primal_ / settings_.tol_primal,
                     res_dual_ / (settings_.tol_dual * dual_scale_), mu_ / settings_.tol_gap});
  };
  double s1 = 0.0, s2 = 0.0;
  evaluate<false>(qp, 0.0);
  for (;; ++it) {
    const double mrt = merit();
    if (!std::isfinite(mrt)) {
      st.status = QpStatus::kNumericalError;
      st.message = "non-finite iterate";
      break;
    }
    if (mrt <= 1.0) {
      // Solved: the current point is the answer (no copy into the best-point storage).
      best_merit = std::min(best_merit, mrt);
      st.status = QpStatus::kSolved;
      break;
    }
    if (mrt < best_merit) {
      best_merit = mrt;
      best = Best::kCurrent;
    } else if (best == Best::kOld) {
      save_old_as_best();  // the merit rose: keep the point before the step
      best = Best::kSaved;
    }
    if (mrt > 1e6 * best_merit) {
      st.status = QpStatus::kNumericalError;
      st.message = "iterates diverged from the best point (ill-conditioned step)";
      break;
    }
    if (it >= max_iterations) {
      st.message = "iteration limit reached";
      break;
    }
    if (!factor_and_predict(qp)) {
      st.status = QpStatus::kNumericalError;
      st.message = "Riccati factorisation failed (input Hessian not positive)";
      break;
    }
    if (m_ == 0) {
      // No rows: one Newton step, the pass of the step's direction with no corrector term
      // (w = 0: an earlier solve may have left values in the rows that are off now; with
      // w = 0 their directions are 0).
      std::fill(w_.begin(), w_.end(), 0.0);
      forward<false>(qp, &s1, &s2);
      step(qp, 1.0, &best);
      continue;
    }
    // Predictor (affine scaling) step. Its complementarity sum(t + a dt)(lam + a dlam)
    // is expanded into sums the forward pass accumulated (no extra pass over the rows).
    const double a_aff = forward<true>(qp, &s1, &s2);
    const double comp_aff = std::max(0.0, comp_ + a_aff * s1 + a_aff * a_aff * s2);
    const double mu_aff = comp_aff / m_;
    double sigma = mu_ > 0.0 ? mu_aff / mu_ : 0.0;
    sigma = std::min(1.0, sigma * sigma * sigma);
    // Corrector-centring step on the same factorisation.
    correct(qp, sigma * mu_);
    const double a = std::min(1.0, settings_.step_fraction * forward<false>(qp, &s1, &s2));
    if (a < min_step) {
      ++it;  // this iteration's work is done; its step is not taken
      st.message = "step below warm_min_step (stalled warm start)";
      break;
    }
    step(qp, a, &best);  // the step, then the residuals at the new point
  }
  if (st.status != QpStatus::kSolved && best != Best::kNone) {
    if (best != Best::kCurrent) {
      restore(best);
      evaluate<false>(qp, 0.0);
    }
    if (best_merit <= 1.0) st.status = QpStatus::kSolved;
  }
  st.primal_residual = res_primal_;
  st.dual_residual = res_dual_;
  st.duality_gap = mu_;
  if (st.status == QpStatus::kSolved) st.message = "";
  st.iterations = it;
}

}  // namespace kite::qp
