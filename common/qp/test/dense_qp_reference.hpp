// Independent dense reference solver for LtvQp, used only by the tests.
//
// Deliberately different from the Riccati solver: the states are condensed out
// (x = Gamma u + f by simulation of the dynamics), the decision vector is y = [u; e] with e
// only where a soft bound exists, and all inequalities are written as rows of one dense
// matrix, G y <= h. A textbook Mehrotra interior-point method then factors the dense normal
// matrix H + G' diag(lam/s) G with Eigen's Cholesky. It runs to tighter tolerances than the
// solver under test and is slow (milliseconds), which is fine for a reference.
#pragma once

#include "qp/ltv_qp.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace kite::qp::testing {

template <int NX, int NU>
struct DenseReferenceResult {
  bool converged = false;
  int iterations = 0;
  const char* failure = "";
  bool polished = false;
  double rd = 0.0, rp = 0.0, mu = 0.0;
  double objective = 0.0;
  std::vector<Eigen::Matrix<double, NX, 1>> x, e;  // 0..H
  std::vector<Eigen::Matrix<double, NU, 1>> u;     // 0..H-1
};

template <int NX, int NU>
DenseReferenceResult<NX, NU> dense_reference_solve(const LtvQp<NX, NU>& qp) {
  using Eigen::MatrixXd;
  using Eigen::VectorXd;
  using Qp = LtvQp<NX, NU>;
  const int H = qp.H;
  const int nu = H * NU;
  // Soft-bound slack variables: one per (stage, component) with a finite side.
  std::vector<std::pair<int, int>> eidx;
  for (int i = 1; i <= H; ++i)
    for (int j = 0; j < NX; ++j)
      if (Qp::is_bound(qp.xmin[i][j]) || Qp::is_bound(qp.xmax[i][j])) eidx.push_back({i, j});
  const int ne = static_cast<int>(eidx.size());
  const int n = nu + ne;

  // Condensing: x_i = Gam.block(i) u + f_i.
  MatrixXd Gam = MatrixXd::Zero((H + 1) * NX, nu);
  VectorXd f = VectorXd::Zero((H + 1) * NX);
  f.segment(0, NX) = qp.x0;
  for (int i = 0; i < H; ++i) {
    f.segment((i + 1) * NX, NX) = qp.A[i] * f.segment(i * NX, NX) + qp.c[i];
    Gam.block((i + 1) * NX, 0, NX, nu) = qp.A[i] * Gam.block(i * NX, 0, NX, nu);
    Gam.block((i + 1) * NX, i * NU, NX, NU) += qp.B[i];
  }

  // Cost 1/2 y' Hm y + g' y + const.
  MatrixXd Hm = MatrixXd::Zero(n, n);
  VectorXd g = VectorXd::Zero(n);
  for (int i = 1; i <= H; ++i) {
    const auto Gi = Gam.block(i * NX, 0, NX, nu);
    const VectorXd Qi = qp.Q[i];
    Hm.topLeftCorner(nu, nu) += 2.0 * Gi.transpose() * Qi.asDiagonal() * Gi;
    g.head(nu) += Gi.transpose() * (2.0 * Qi.cwiseProduct(f.segment(i * NX, NX)) + qp.q[i]);
  }
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < NU; ++j) {
      Hm(i * NU + j, i * NU + j) += 2.0 * qp.R[i][j];
      g(i * NU + j) += qp.r[i][j];
    }
  for (int k = 0; k < ne; ++k) {
    Hm(nu + k, nu + k) = 2.0 * qp.S[eidx[k].first][eidx[k].second];
    g(nu + k) = qp.s[eidx[k].first][eidx[k].second];
  }

  // Inequalities G y <= h, built row by row.
  std::vector<VectorXd> rows;
  std::vector<double> rhs;
  auto add = [&](const VectorXd& row, double b) {
    rows.push_back(row);
    rhs.push_back(b);
  };
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < NU; ++j) {
      const int c = i * NU + j;
      VectorXd row = VectorXd::Zero(n);
      row(c) = 1.0;
      if (Qp::is_bound(qp.umax[i][j])) add(row, qp.umax[i][j]);
      if (Qp::is_bound(qp.umin[i][j])) add(-row, -qp.umin[i][j]);
      double prev = 0.0;
      if (i == 0)
        prev = qp.u_prev[j];
      else
        row(c - NU) = -1.0;
      if (Qp::is_bound(qp.dumax[i][j])) add(row, qp.dumax[i][j] + prev);
      if (Qp::is_bound(qp.dumin[i][j])) add(-row, -qp.dumin[i][j] - prev);
    }
  for (int k = 0; k < ne; ++k) {
    const int i = eidx[k].first, j = eidx[k].second;
    VectorXd row = VectorXd::Zero(n);
    row.head(nu) = Gam.row(i * NX + j).transpose();
    const double fx = f(i * NX + j);
    VectorXd r1 = row;
    r1(nu + k) = -1.0;
    if (Qp::is_bound(qp.xmax[i][j])) add(r1, qp.xmax[i][j] - fx);
    VectorXd r2 = -row;
    r2(nu + k) = -1.0;
    if (Qp::is_bound(qp.xmin[i][j])) add(r2, -qp.xmin[i][j] + fx);
    VectorXd r3 = VectorXd::Zero(n);
    r3(nu + k) = -1.0;
    add(r3, 0.0);
  }
  const int m = static_cast<int>(rows.size());
  MatrixXd G(m, n);
  VectorXd h(m);
  std::vector<std::vector<int>> nz(m);
  for (int k = 0; k < m; ++k) {
    G.row(k) = rows[k].transpose();
    h(k) = rhs[k];
    for (int c = 0; c < n; ++c)
      if (rows[k](c) != 0.0) nz[k].push_back(c);
  }

  // Mehrotra predictor-corrector on  H y + g + G' lam = 0, G y + s = h, s, lam >= 0.
  VectorXd y = VectorXd::Zero(n);
  VectorXd s = (h - G * y).cwiseMax(1.0);
  VectorXd lam = VectorXd::Ones(m);
  DenseReferenceResult<NX, NU> res;
  auto frac = [](const VectorXd& v, const VectorXd& dv) {
    double a = 1.0;
    for (int k = 0; k < v.size(); ++k)
      if (dv(k) < 0.0) a = std::min(a, -v(k) / dv(k));
    return a;
  };
  for (int it = 0; it < 200; ++it) {
    const VectorXd rd = Hm * y + g + G.transpose() * lam;
    const VectorXd rp = G * y + s - h;
    const double mu = m > 0 ? s.dot(lam) / m : 0.0;
    const double scale =
        std::max({1.0, g.lpNorm<Eigen::Infinity>(), (Hm * y).lpNorm<Eigen::Infinity>(),
                  (G.transpose() * lam).lpNorm<Eigen::Infinity>()});
    res.iterations = it;
    res.rd = rd.lpNorm<Eigen::Infinity>() / scale;
    res.rp = rp.lpNorm<Eigen::Infinity>();
    res.mu = mu;
    if (rd.lpNorm<Eigen::Infinity>() <= 1e-10 * scale &&
        (m == 0 || rp.lpNorm<Eigen::Infinity>() <= 1e-11) && mu <= 1e-13) {
      res.converged = true;
      break;
    }
    const VectorXd sig = lam.cwiseQuotient(s);
    MatrixXd W = Hm;
    for (int k = 0; k < m; ++k)
      for (int a : nz[k])
        for (int b : nz[k]) W(a, b) += sig(k) * G(k, a) * G(k, b);
    // Pivoted LDL'. At the very end the barrier weights (1e15) can make it fail; the
    // iterate is then accepted if it is already accurate (the test asks for 1e-6).
    Eigen::LDLT<MatrixXd> llt(W);
    if (llt.info() != Eigen::Success || !(llt.vectorD().array() > 0.0).all()) {
      res.failure = "factorisation failed";
      res.converged = res.rd <= 1e-9 && res.rp <= 1e-10 && res.mu <= 1e-10;
      break;
    }
    auto wsolve = [&](const VectorXd& b) { return VectorXd(llt.solve(b)); };
    auto direction = [&](const VectorXd& rc, VectorXd* dy, VectorXd* ds, VectorXd* dl) {
      // dl = S^-1 (Lam (G dy + rp) - rc) after eliminating ds = -rp - G dy.
      const VectorXd b = -rd - G.transpose() * (lam.cwiseProduct(rp) - rc).cwiseQuotient(s);
      *dy = wsolve(b);
      *ds = -rp - G * *dy;
      *dl = (-rc - lam.cwiseProduct(*ds)).cwiseQuotient(s);
    };
    VectorXd dya, dsa, dla, dy, ds, dl;
    direction(s.cwiseProduct(lam), &dya, &dsa, &dla);
    const double aa = std::min(frac(s, dsa), frac(lam, dla));
    const double mua = (s + aa * dsa).dot(lam + aa * dla) / m;
    const double sg = std::pow(mua / mu, 3.0);
    const VectorXd rc =
        s.cwiseProduct(lam) + dsa.cwiseProduct(dla) - VectorXd::Constant(m, sg * mu);
    direction(rc, &dy, &ds, &dl);
    const double a = std::min(1.0, 0.99 * std::min(frac(s, ds), frac(lam, dl)));
    y += a * dy;
    s += a * ds;
    lam += a * dl;
  }

  // Polish (as OSQP does): take the rows with lam > s as active, solve the equality-
  // constrained QP on them exactly with a dense LU, and keep the result if it is
  // primal feasible with non-negative multipliers. This removes the O(sqrt(mu)) error of
  // the interior point at (near-)degenerate bounds, so the reference is exact.
  {
    std::vector<int> act;
    for (int k = 0; k < m; ++k)
      if (lam(k) > s(k)) act.push_back(k);
    const int na = static_cast<int>(act.size());
    MatrixXd K = MatrixXd::Zero(n + na, n + na);
    VectorXd b(n + na);
    K.topLeftCorner(n, n) = Hm;
    b.head(n) = -g;
    for (int a = 0; a < na; ++a) {
      K.block(n + a, 0, 1, n) = G.row(act[a]);
      K.block(0, n + a, n, 1) = G.row(act[a]).transpose();
      b(n + a) = h(act[a]);
    }
    const VectorXd z = K.fullPivLu().solve(b);
    const VectorXd yp = z.head(n);
    const double viol = m > 0 ? (G * yp - h).maxCoeff() : 0.0;
    const double lmin = na > 0 ? z.tail(na).minCoeff() : 0.0;
    const VectorXd rdp = Hm * yp + g + G.transpose() * [&] {
      VectorXd l = VectorXd::Zero(m);
      for (int a = 0; a < na; ++a) l(act[a]) = z(n + a);
      return l;
    }();
    res.polished = z.allFinite() && viol <= 1e-10 && lmin >= -1e-10 &&
                   rdp.lpNorm<Eigen::Infinity>() <= 1e-9 * (1.0 + g.lpNorm<Eigen::Infinity>());
    if (res.polished) {
      y = yp;
      res.converged = true;
    }
  }

  res.x.assign(H + 1, Eigen::Matrix<double, NX, 1>::Zero());
  res.e.assign(H + 1, Eigen::Matrix<double, NX, 1>::Zero());
  res.u.assign(H + 1, Eigen::Matrix<double, NU, 1>::Zero());
  const VectorXd xs = Gam * y.head(nu) + f;
  for (int i = 0; i <= H; ++i) res.x[i] = xs.segment(i * NX, NX);
  for (int i = 0; i < H; ++i) res.u[i] = y.segment(i * NU, NU);
  for (int k = 0; k < ne; ++k) res.e[eidx[k].first][eidx[k].second] = y(nu + k);
  double obj = 0.0;
  for (int i = 0; i <= H; ++i) {
    obj += res.x[i].dot(qp.Q[i].cwiseProduct(res.x[i])) + qp.q[i].dot(res.x[i]);
    if (i < H) obj += res.u[i].dot(qp.R[i].cwiseProduct(res.u[i])) + qp.r[i].dot(res.u[i]);
  }
  for (int k = 0; k < ne; ++k) {
    const int i = eidx[k].first, j = eidx[k].second;
    obj += qp.S[i][j] * res.e[i][j] * res.e[i][j] + qp.s[i][j] * res.e[i][j];
  }
  res.objective = obj;
  return res;
}

}  // namespace kite::qp::testing
