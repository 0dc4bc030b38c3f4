// Settings of the interior-point solver of qp/riccati_ipm.hpp, apart from the solver so
// that a settings header (mpc/mpc_settings.hpp, the config) does not pull the solver's
// template body (qp/riccati_ipm_impl.hpp) into every translation unit that includes it.
// validate() is defined with the solver (riccati_ipm.cpp).
#pragma once

#include <string>

namespace kite::qp {

struct IpmSettings {
  int max_iterations = 30;   // [-] 1..1000
  double tol_primal = 1e-8;  // inf-norm of dynamics and bound residuals, (0, 1)
  double tol_dual = 1e-8;    // inf-norm of the Lagrangian gradient, relative to
                             // max(1, size of its largest term), (0, 1)
  // Mean complementarity t'lam / m, (0, 1). 1e-10 rather than 1e-8: at a weakly inactive
  // rate bound the error in u is about mu / (t * 2 R), and 1e-8 left errors of 1e-3 rad
  // in u_0 on kite instances, for about 1.5 iterations saved.
  double tol_gap = 1e-10;
  double step_fraction = 0.995;  // fraction to the boundary, [0.5, 1)
  // Cold start: v0 satisfies the dynamics exactly and the input and rate bounds when
  // they are feasible; slacks t = max(g(v0), init_slack), multipliers lam =
  // init_dual * max(1, |grad J(v0)|_inf) (violated soft bounds: 2 S e + s). (0, 1e6)
  double init_slack = 0.1;
  double init_dual = 1.0;
  // Cold start on one complementarity level: lam = mu0 / t with mu0 = init_slack * lam0
  // (rows whose slack starts above init_slack get a smaller multiplier), instead of lam =
  // lam0 on every row. Violated soft bounds keep their own start (above).
  bool init_centred = false;
  // Warm start: take the solver's own last iterate shifted by one stage (stage i gets
  // what was stage i+1, the last stage repeats), with slacks and multipliers pushed up
  // to at least warm_floor. Only used after a kSolved call on the same solver; if the
  // warm-started iteration does not converge, the same call restarts cold.
  bool warm_start = false;
  double warm_floor = 1e-2;  // (0, 1e6)
  // Warm start on one complementarity level, [0, 1e6); 0 (default): slacks and multipliers
  // are only floored. > 0: each row keeps the variable that carries the information and
  // sets the other so that t lam = warm_mu: a row active at the last solution (lam >= t)
  // keeps lam (at least warm_floor) and gets t = warm_mu / lam; an inactive row keeps t
  // (at least warm_floor) and gets lam = warm_mu / t (the centre of the path).
  double warm_mu = 0.0;
  // Iteration limit of the warm-started attempt before the cold restart, [1, 1000]. Kite
  // sequences converge warm in 3-15 iterations (12 already cut off useful attempts).
  int warm_max_iterations = 20;
  // Stall test of the warm-started attempt, [0, 1); 0 (default): off. A warm-started
  // iteration whose step length is below warm_min_step ends the attempt there, and the
  // same call restarts cold. A shifted iterate on a small complementarity level (warm_mu
  // 1e-5) that a bound of the new problem cuts off (a bound that became active, a jump of
  // the state) otherwise creeps on at steps of 1e-3..1e-2 up to warm_max_iterations;
  // attempts that converge take no step below 0.05 in the kite's closed loop
  // (docs/qp-solver.md, "Fourth round").
  double warm_min_step = 0.0;

  // Empty when fine, else names the field and its allowed range.
  std::string validate() const;
};

}  // namespace kite::qp
