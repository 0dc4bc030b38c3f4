// The structured QP solved by the path-following MPC every cycle: paper eq. (10) in
// deviation variables. This header is the contract between common/mpc (which fills it)
// and the solver (common/qp/riccati_ipm.hpp).
//
//   min   sum_{i=0}^{H-1} ( x_i' Q_i x_i + q_i' x_i + u_i' R_i u_i + r_i' u_i )
//         + x_H' Q_H x_H + q_H' x_H
//         + sum_{i=1}^{H} ( e_i' S_i e_i + s_i' e_i )
//   s.t.  x_0 = x0                                   (given: the delay-compensated state)
//         x_{i+1} = A_i x_i + B_i u_i + c_i            i = 0 .. H-1
//         umin_i  <= u_i           <= umax_i           i = 0 .. H-1
//         dumin_i <= u_i - u_{i-1} <= dumax_i          i = 0 .. H-1, u_{-1} = u_prev given
//         xmin_i - e_i <= x_i <= xmax_i + e_i, e_i >= 0   i = 1 .. H (soft, slack e_i)
//
// Q_i, R_i, S_i are diagonal and positive (stored as vectors); the cost has no 1/2 factor,
// as written in the paper. Bounds may be +-infinity (std::numeric_limits<double>::infinity())
// to switch a side off. Index i of each per-stage array runs 0..H; entries that the formula
// does not use (e.g. S_0, umin_H) are ignored.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace kite::qp {

template <int NX, int NU>
struct LtvQp {
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;
  using MatA = Eigen::Matrix<double, NX, NX>;
  using MatB = Eigen::Matrix<double, NX, NU>;

  explicit LtvQp(int horizon = 0) { resize(horizon); }
  void resize(int horizon) {
    H = horizon;
    const auto n = static_cast<std::size_t>(horizon + 1);
    A.assign(n, MatA::Identity());
    B.assign(n, MatB::Zero());
    c.assign(n, VecX::Zero());
    Q.assign(n, VecX::Ones());
    q.assign(n, VecX::Zero());
    R.assign(n, VecU::Ones());
    r.assign(n, VecU::Zero());
    S.assign(n, VecX::Ones());
    s.assign(n, VecX::Zero());
    xmin.assign(n, VecX::Constant(-kInf));
    xmax.assign(n, VecX::Constant(kInf));
    umin.assign(n, VecU::Constant(-kInf));
    umax.assign(n, VecU::Constant(kInf));
    dumin.assign(n, VecU::Constant(-kInf));
    dumax.assign(n, VecU::Constant(kInf));
  }

  static constexpr double kInf = 1e300;  // treated as no bound (see is_bound)
  static bool is_bound(double b) { return b > -1e299 && b < 1e299; }

  int H = 0;
  VecX x0 = VecX::Zero();
  VecU u_prev = VecU::Zero();
  std::vector<MatA> A;
  std::vector<MatB> B;
  std::vector<VecX> c;
  std::vector<VecX> Q, q, S, s, xmin, xmax;
  std::vector<VecU> R, r, umin, umax, dumin, dumax;
};

enum class QpStatus { kSolved, kMaxIterations, kInfeasible, kNumericalError, kInvalidInput };

const char* to_string(QpStatus s);

struct QpStats {
  QpStatus status = QpStatus::kInvalidInput;
  int iterations = 0;
  double primal_residual = 0.0;  // inf-norm of equality and bound residuals
  double dual_residual = 0.0;    // inf-norm of the Lagrangian gradient
  double duality_gap = 0.0;      // mean complementarity  s'z / m
  double objective = 0.0;        // value of the cost above at the solution
  // Added by the solver (defaults keep aggregate users compiling): the culprit of
  // kInvalidInput / kInfeasible / kNumericalError as a static string ("" when solved),
  // and the stage index it refers to (-1 when not stage-specific).
  const char* message = "";
  int stage = -1;
};

template <int NX, int NU>
struct LtvQpSolution {
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;
  explicit LtvQpSolution(int horizon = 0) { resize(horizon); }
  void resize(int horizon) {
    const auto n = static_cast<std::size_t>(horizon + 1);
    x.assign(n, VecX::Zero());
    u.assign(n, VecU::Zero());
    e.assign(n, VecX::Zero());
    pi.assign(n, VecX::Zero());
    lam_umin.assign(n, VecU::Zero());
    lam_umax.assign(n, VecU::Zero());
    lam_dumin.assign(n, VecU::Zero());
    lam_dumax.assign(n, VecU::Zero());
    lam_xmin.assign(n, VecX::Zero());
    lam_xmax.assign(n, VecX::Zero());
    lam_e.assign(n, VecX::Zero());
  }
  std::vector<VecX> x;  // x_0 .. x_H
  std::vector<VecU> u;  // u_0 .. u_{H-1} (u_H unused)
  std::vector<VecX> e;  // slacks e_1 .. e_H (e_0 unused)

  // Multipliers (added by the solver; optional for users). With the Lagrangian
  //   L = J + sum_i pi_{i+1}' (A_i x_i + B_i u_i + c_i - x_{i+1})
  //         - sum lam_umin (u - umin) - sum lam_umax (umax - u)
  //         - sum lam_dumin (du - dumin) - sum lam_dumax (dumax - du)
  //         - sum lam_xmin (x - xmin + e) - sum lam_xmax (xmax - x + e) - sum lam_e e
  // every lam_* >= 0 and is 0 for a bound side that is off; pi_i (i = 1..H) is the
  // multiplier of the dynamics that define x_i (pi_0 unused). Units: [cost / bound unit].
  std::vector<VecX> pi;
  std::vector<VecU> lam_umin, lam_umax, lam_dumin, lam_dumax;  // stages 0..H-1
  std::vector<VecX> lam_xmin, lam_xmax, lam_e;                 // stages 1..H
};

}  // namespace kite::qp
