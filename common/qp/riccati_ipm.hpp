// Structured primal-dual interior-point solver (Mehrotra predictor-corrector) for the
// LTV QP of the path-following MPC, paper eq. (10), as defined in qp/ltv_qp.hpp.
// Full derivation, stopping rules and measured figures: docs/qp-solver.md.
//
// Formulation. The input-rate bounds are handled as in the paper (section 4, after
// FORCES Pro): the state is augmented with the previous input, z_i = [x_i; w_i] with
// w_i = u_{i-1} (w_0 = u_prev), so that
//     z_{i+1} = [A_i 0; 0 0] z_i + [B_i; I] u_i + [c_i; 0]
// and du_i = u_i - w_i is a constraint on (z_i, u_i) of the same stage. Every
// inequality is then stage-local and the Newton system of each iteration is an LQ
// problem in (z, u) with a stage cross term, factored by a backward Riccati recursion
// over the horizon: O(H (NX+NU)^3) per iteration, no dense factorisation.
// Inequalities (only finite sides exist, no dummy rows):
//     u - umin >= 0,  umax - u >= 0,  du - dumin >= 0,  dumax - du >= 0   (i = 0..H-1)
//     x - xmin + e >= 0,  xmax - x + e >= 0,  e >= 0                      (i = 1..H)
// Soft bounds: a component of e_i exists only if one of its sides is finite. Its Newton
// equation does not couple to other stages, so it is eliminated per stage in closed form
// (no cancellation even for S = 1e5 Q and large barrier weights); the Riccati recursion
// only sees a modified diagonal state Hessian and gradient.
//
// Inputs: LtvQp<NX, NU> (units of the MPC deviation variables: rad for kite states and
// heading). Outputs: LtvQpSolution (primal x, u, e and all multipliers) and QpStats.
// Memory: everything is allocated in the constructor for one horizon; solve() performs
// no heap allocation, never throws, and reports bad input as kInvalidInput with a
// message naming the culprit.
#pragma once

#include "qp/ipm_settings.hpp"
#include "qp/ltv_qp.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

#include <array>
#include <string>
#include <vector>

namespace kite::qp {

template <int NX, int NU>
class RiccatiIpm {
 public:
  static constexpr int NZ = NX + NU;
  using Qp = LtvQp<NX, NU>;
  using Solution = LtvQpSolution<NX, NU>;
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;
  using VecZ = Eigen::Matrix<double, NZ, 1>;
  using MatZ = Eigen::Matrix<double, NZ, NZ>;
  using MatUZ = Eigen::Matrix<double, NU, NZ>;
  using MatU = Eigen::Matrix<double, NU, NU>;

  // horizon >= 1. Invalid horizon or settings make every solve() return kInvalidInput.
  explicit RiccatiIpm(int horizon, IpmSettings settings = IpmSettings());

  // Solves qp (qp.H must equal horizon()) into *solution (sized for horizon(), e.g.
  // LtvQpSolution(horizon())). No allocation, no exception.
  QpStats solve(const Qp& qp, Solution* solution) noexcept;

  int horizon() const { return horizon_; }
  const IpmSettings& settings() const { return settings_; }
  // Drops the stored iterate so that the next solve is a cold start.
  void reset_warm_start() { have_warm_ = false; }

 private:
  // Inequality rows of one stage, in this order (only rows whose bound is finite are "on";
  // the others are kept inert at t = 1, lam = 0 with zero residual and direction, so the
  // row loops run over all rows without a branch):
  //   u - umin, umax - u, du - dumin, dumax - du  (NU each, stages 0..H-1)
  //   x - xmin + e, xmax - x + e, e                (NX each, stages 1..H)
  // Row arrays are flat, stage i's rows at [i * NB, (i + 1) * NB).
  static constexpr int kUmin = 0, kUmax = NU, kDumin = 2 * NU, kDumax = 3 * NU;
  static constexpr int kXmin = 4 * NU, kXmax = 4 * NU + NX, kEsl = 4 * NU + 2 * NX;
  static constexpr int NB = 4 * NU + 3 * NX;

  const char* validate_qp(const Qp& qp, const Solution* sol, int* stage) const;
  bool data_plausible(const Qp& qp) const;  // fast screen of validate_qp's stage checks
  const char* check_hard_feasibility(const Qp& qp, int* stage) const;
  void setup_masks(const Qp& qp);
  void row_values(const Qp& qp);  // g_ = g(v) for every row (0 where a row cannot exist)
  void cold_start(const Qp& qp);
  void warm_start(const Qp& qp);
  // With kStep, first takes the step alpha along the last direction. Then: rp = g(v) - t,
  // 1/t, 1/lam, sig = lam/t, the predictor's beta, dual and dynamics residuals, norms, mu.
  template <bool kStep>
  void evaluate(const Qp& qp, double alpha);
  // Backward pass: slack elimination, Riccati factors and the affine
  // (predictor) right-hand side. False if an input block is not positive definite.
  bool factor_and_predict(const Qp& qp);
  void correct(const Qp& qp, double sigma_mu);  // backward pass, corrector right-hand side
  // Forward pass: primal, costate and slack directions, then the row directions and the
  // largest step in (0, 1] keeping t, lam >= 0. The affine pass also stores its direction
  // and returns sum(t dlam + lam dt) and sum(dt dlam) (for mu_aff).
  template <bool kAffine>
  double forward(const Qp& qp, double* s1, double* s2);
  void stage_rhs(int i, const double* beta);  // reduced gradients of stage i from beta
  void vector_stage(const Qp& qp, int i);     // affine part p_i, k_i of the value function
  double objective(const Qp& qp) const;
  // Mehrotra loop from the current iterate; a step shorter than min_step (0: never) ends
  // it with kMaxIterations.
  void iterate(const Qp& qp, int max_iterations, double min_step, QpStats* st);
  // Where the best iterate by the merit is (the safeguard of iterate()): the current point,
  // the point before the last step (still in the *_old_ buffers until the next step), or
  // copied into the *_best_ buffers (only once the merit has risen after it).
  enum class Best { kNone, kCurrent, kOld, kSaved };
  void step(const Qp& qp, double alpha, Best* best);  // evaluate<true>, then kCurrent -> kOld
  void save_old_as_best();
  void restore(Best best);
  void write_solution(Solution* sol) const;

  int horizon_;
  IpmSettings settings_;
  std::string settings_error_;
  bool have_warm_ = false;
  int m_ = 0;  // number of inequality rows that exist

  // Iterate. x_[0] = x0, u_[i] for i < H, e_[i] and pi_[i] for i >= 1.
  std::vector<VecX> x_, e_, pi_;
  std::vector<VecU> u_;
  // The point before the last step (a step writes the new point there and swaps: no copy
  // per iteration) and the best iterate once it had to be kept (safeguard).
  std::vector<VecX> x_old_, e_old_, pi_old_, x_best_, e_best_, pi_best_;
  std::vector<VecU> u_old_, u_best_;
  // Per row: 1/0 (row exists), bound value (0 when off), g(v), slack, multiplier,
  // residual g - t, 1/t, sig = lam/t, predictor beta = sig g, corrector term
  // w = (dt_aff dlam_aff - sigma mu)/t, corrector beta + w, D dv, directions.
  std::vector<double> on_, bnd_, g_, t_, lam_, rp_, inv_t_, sig_, beta_, w_, beta_c_, dd_;
  std::vector<double> dt_, dlam_, dt_aff_, dlam_aff_, t_old_, lam_old_, t_best_, lam_best_;
  // 1/lam (1 on off rows) for the ratio test, and 1 - on.
  std::vector<double> inv_lam_, off_;

  // Residuals.
  std::vector<VecX> rdx_, rde_, rdyn_;
  std::vector<VecU> rdu_;
  double res_primal_ = 0, res_dual_ = 0, dual_scale_ = 1, mu_ = 0, comp_ = 0;
  double data_scale_ = 1;  // max(1, |q|, |r|, |s| of existing slacks): per solve

  // Newton system: stage matrices, Riccati factors, reduced gradients, direction.
  std::vector<VecX> qxx_;      // diagonal state Hessian after slack elimination
  std::vector<VecX> hxe_;      // slack elimination: x-e coupling sig_xmin - sig_xmax
  std::vector<VecX> hee_inv_;  // 1 / (2 S + sig_xmin + sig_xmax + sig_e)
  std::vector<VecX> rte_, rtx_;
  std::vector<VecU> rtu_, rtw_;  // reduced input and previous-input gradients
  std::vector<MatZ> P_;
  std::vector<VecZ> p_;
  std::vector<MatUZ> K_;
  std::vector<MatU> Rinv_;
  std::vector<VecX> dx_, de_, dpi_;
  std::vector<VecU> du_, k_;
};

const char* to_string(QpStatus s);

extern template class RiccatiIpm<2, 1>;
extern template class RiccatiIpm<3, 2>;

}  // namespace kite::qp

#include "qp/riccati_ipm_impl.hpp"
