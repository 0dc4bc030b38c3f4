// Test helper: an independent dense primal-dual interior-point solver (Mehrotra
// predictor-corrector) for the LtvQp, by condensing the states. Slow and allocating: tests only.
#pragma once

#include "mpc/path_following_mpc.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace kite::mpc::testing {

// Cost of (10) for an input sequence u (slacks at their optimal value for that u), and
// the largest violation of the hard input and rate bounds.
inline double ltv_cost(const MpcQp& qp, const std::vector<double>& u, double* hard_violation) {
  Eigen::Vector2d x = qp.x0;
  double j = 0.0, viol = 0.0, prev = qp.u_prev(0);
  for (int i = 0; i <= qp.H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    j += x.dot(qp.Q[k].cwiseProduct(x)) + qp.q[k].dot(x);
    if (i >= 1) {
      for (int c = 0; c < 2; ++c) {
        double v = 0.0;
        if (MpcQp::is_bound(qp.xmax[k](c))) v = std::max(v, x(c) - qp.xmax[k](c));
        if (MpcQp::is_bound(qp.xmin[k](c))) v = std::max(v, qp.xmin[k](c) - x(c));
        // min_e S e^2 + s e over e >= v.
        const double e = std::max(v, -qp.s[k](c) / (2.0 * qp.S[k](c)));
        const double ee = std::max(e, 0.0);
        j += qp.S[k](c) * ee * ee + qp.s[k](c) * ee;
      }
    }
    if (i == qp.H) break;
    const double ui = u[k];
    j += qp.R[k](0) * ui * ui + qp.r[k](0) * ui;
    if (MpcQp::is_bound(qp.umax[k](0))) viol = std::max(viol, ui - qp.umax[k](0));
    if (MpcQp::is_bound(qp.umin[k](0))) viol = std::max(viol, qp.umin[k](0) - ui);
    if (MpcQp::is_bound(qp.dumax[k](0))) viol = std::max(viol, ui - prev - qp.dumax[k](0));
    if (MpcQp::is_bound(qp.dumin[k](0))) viol = std::max(viol, qp.dumin[k](0) - ui + prev);
    prev = ui;
    x = qp.A[k] * x + qp.B[k] * ui + qp.c[k];
  }
  if (hard_violation != nullptr) *hard_violation = viol;
  return j;
}

class DenseQpSolver final : public QpSolverInterface {
 public:
  qp::QpStats solve(const MpcQp& qp, MpcQpSolution* sol) override {
    using Eigen::MatrixXd;
    using Eigen::VectorXd;
    const int H = qp.H;
    const int nu = H, ne = 2 * H, n = nu + ne;
    // States x_i = Mx_i u + mx_i.
    std::vector<MatrixXd> Mx(static_cast<std::size_t>(H + 1), MatrixXd::Zero(2, nu));
    std::vector<Eigen::Vector2d> mx(static_cast<std::size_t>(H + 1));
    mx[0] = qp.x0;
    for (int i = 0; i < H; ++i) {
      const auto k = static_cast<std::size_t>(i);
      Mx[k + 1] = qp.A[k] * Mx[k];
      Mx[k + 1].col(i) += qp.B[k];
      mx[k + 1] = qp.A[k] * mx[k] + qp.c[k];
    }
    MatrixXd P = MatrixXd::Zero(n, n);
    VectorXd p = VectorXd::Zero(n);
    for (int i = 0; i <= H; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const Eigen::Matrix2d Qd = qp.Q[k].asDiagonal();
      P.topLeftCorner(nu, nu) += 2.0 * Mx[k].transpose() * Qd * Mx[k];
      p.head(nu) += Mx[k].transpose() * (2.0 * Qd * mx[k] + qp.q[k]);
      if (i < H) {
        P(i, i) += 2.0 * qp.R[k](0);
        p(i) += qp.r[k](0);
      }
      if (i >= 1) {
        for (int c = 0; c < 2; ++c) {
          const int ie = nu + 2 * (i - 1) + c;
          P(ie, ie) += 2.0 * qp.S[k](c);
          p(ie) += qp.s[k](c);
        }
      }
    }
    // Inequalities G z <= h.
    std::vector<VectorXd> rows;
    std::vector<double> rhs;
    auto add = [&](const VectorXd& g, double h) {
      rows.push_back(g);
      rhs.push_back(h);
    };
    for (int i = 0; i < H; ++i) {
      const auto k = static_cast<std::size_t>(i);
      VectorXd g = VectorXd::Zero(n);
      g(i) = 1.0;
      if (MpcQp::is_bound(qp.umax[k](0))) add(g, qp.umax[k](0));
      if (MpcQp::is_bound(qp.umin[k](0))) add(-g, -qp.umin[k](0));
      VectorXd gd = g;
      double off = 0.0;
      if (i > 0) {
        gd(i - 1) = -1.0;
      } else {
        off = qp.u_prev(0);
      }
      if (MpcQp::is_bound(qp.dumax[k](0))) add(gd, qp.dumax[k](0) + off);
      if (MpcQp::is_bound(qp.dumin[k](0))) add(-gd, -qp.dumin[k](0) - off);
    }
    for (int i = 1; i <= H; ++i) {
      const auto k = static_cast<std::size_t>(i);
      for (int c = 0; c < 2; ++c) {
        const int ie = nu + 2 * (i - 1) + c;
        VectorXd g = VectorXd::Zero(n);
        g.head(nu) = Mx[k].row(c).transpose();
        g(ie) = -1.0;
        if (MpcQp::is_bound(qp.xmax[k](c))) add(g, qp.xmax[k](c) - mx[k](c));
        VectorXd gm = -g;
        gm(ie) = -1.0;
        if (MpcQp::is_bound(qp.xmin[k](c))) add(gm, -qp.xmin[k](c) + mx[k](c));
        VectorXd ge = VectorXd::Zero(n);
        ge(ie) = -1.0;
        add(ge, 0.0);
      }
    }
    const int m = static_cast<int>(rows.size());
    MatrixXd G(m, n);
    VectorXd h(m);
    for (int j = 0; j < m; ++j) {
      G.row(j) = rows[static_cast<std::size_t>(j)].transpose();
      h(j) = rhs[static_cast<std::size_t>(j)];
    }

    VectorXd z = VectorXd::Zero(n);
    VectorXd s = (h - G * z).cwiseMax(1.0);
    VectorXd lam = VectorXd::Ones(m);
    qp::QpStats st;
    st.status = qp::QpStatus::kMaxIterations;
    for (int it = 0; it < 100; ++it) {
      const VectorXd rd = P * z + p + G.transpose() * lam;
      const VectorXd rp = G * z + s - h;
      const double mu = m > 0 ? s.dot(lam) / m : 0.0;
      st.iterations = it;
      st.primal_residual = m > 0 ? rp.lpNorm<Eigen::Infinity>() : 0.0;
      st.dual_residual = rd.lpNorm<Eigen::Infinity>();
      st.duality_gap = mu;
      if (st.primal_residual < 1e-11 && st.dual_residual < 1e-9 && mu < 1e-13) {
        st.status = qp::QpStatus::kSolved;
        break;
      }
      const VectorXd w = lam.cwiseQuotient(s);
      const MatrixXd K = P + G.transpose() * w.asDiagonal() * G;
      const Eigen::LLT<MatrixXd> llt(K);
      auto direction = [&](const VectorXd& rc, VectorXd* dz, VectorXd* ds, VectorXd* dl) {
        const VectorXd rhs_z = -rd + G.transpose() * (rc - lam.cwiseProduct(rp)).cwiseQuotient(s);
        *dz = llt.solve(rhs_z);
        *ds = -rp - G * *dz;
        *dl = (-rc - lam.cwiseProduct(*ds)).cwiseQuotient(s);
      };
      auto max_step = [&](const VectorXd& ds, const VectorXd& dl) {
        double a = 1.0;
        for (int j = 0; j < m; ++j) {
          if (ds(j) < 0) a = std::min(a, -s(j) / ds(j));
          if (dl(j) < 0) a = std::min(a, -lam(j) / dl(j));
        }
        return a;
      };
      VectorXd dz, ds, dl;
      direction(s.cwiseProduct(lam), &dz, &ds, &dl);
      const double aa = max_step(ds, dl);
      const double mu_aff = m > 0 ? (s + aa * ds).dot(lam + aa * dl) / m : 0.0;
      const double sigma = mu > 0 ? std::pow(mu_aff / mu, 3) : 0.0;
      const VectorXd rc =
          s.cwiseProduct(lam) + ds.cwiseProduct(dl) - VectorXd::Constant(m, sigma * mu);
      direction(rc, &dz, &ds, &dl);
      const double alpha = std::min(1.0, 0.99 * max_step(ds, dl));
      z += alpha * dz;
      s += alpha * ds;
      lam += alpha * dl;
    }
    sol->x[0] = qp.x0;
    for (int i = 0; i <= H; ++i) {
      const auto k = static_cast<std::size_t>(i);
      sol->x[k] = Mx[k] * z.head(nu) + mx[k];
      if (i < H) sol->u[k](0) = z(i);
      if (i >= 1) sol->e[k] = z.segment(nu + 2 * (i - 1), 2);
    }
    st.objective = 0.5 * z.dot(P * z) + p.dot(z);
    return st;
  }
};

}  // namespace kite::mpc::testing
