// Robustness analysis of the Smith-predictor tracking loop: paper section 2.2 and appendix A.
//
// Loop (eq. 4-6): plant G = G0 e^{-s t_d}, G0 = K/s; nominal gain C0; Smith controller C (5);
// L0 = C0 G0, T0 = L0/(1+L0), S0 = 1 - T0, L = C G, T = T0 e^{-s t_d}.
// Uncertainty: G^p = (1 + W_m Delta) G, |Delta(jw)| <= 1, W_m the Laughlin weight of section 2.2.
// Performance: W_p of (7); robust performance (8): sup_Delta |W_p S^p_td| < 1 at every w, with
//   S^p_td = (1 + L(1-e^{jwtd}) + L(1-e^{jwtd}) W_m Delta) / (1 + L + L W_m Delta).
// Sufficient condition (9): |W_m T0| (1 + |W_p| |1 - e^{jwtd}|) + |W_p S0| < 1.
//
// Exact value of (8). At one frequency S^p is a Moebius map of the scalar Delta,
// (a + b Delta)/(c + d Delta). Dividing by c = 1 + L and using T = T0 e^{-jwtd}:
//   a/c = S0,  b/c = W_m T0 (e^{-jwtd} - 1),  d/c = W_m T0 e^{-jwtd}.
// If |d| < |c| (that is |W_m T0| < 1, robust stability) the closed unit disc maps onto the disc
//   centre (a conj(c) - b conj(d)) / (|c|^2 - |d|^2),  radius |b c - a d| / (|c|^2 - |d|^2),
// so sup |W_p S^p| = |W_p| (|centre| + radius) in closed form; otherwise it is +infinity.
//
// Units: w [rad/s], K [rad/(s m)], t_d [s], C0 [m/rad], b_e and l_m [rad], l_r [rad/s].
// Pure functions; allocation only in `curves` and the searches (they are not on the 10 ms path).
#pragma once

#include "param/param.hpp"

#include <complex>
#include <string>
#include <vector>

namespace kite::robust {

using Complex = std::complex<double>;

// Model, controller and weight parameters of section 2.2.
struct RobustSettings {
  double K = -2.0;       // [rad/(s m)] nominal steering gain of (3a)
  double t_d = 0.6;      // [s] nominal dead time of (3a)
  double C0 = -0.83;     // [m/rad] nominal proportional gain; C0 K > 0 for a stable loop
  double dK_rel = 0.2;   // [-] largest relative gain deviation, delta K = dK_rel |K|
  double dtd_rel = 0.2;  // [-] largest relative delay deviation, delta t_d = dtd_rel t_d
  double b_e = 0.8;      // [rad] largest allowed shifted tracking error
  double l_m = 2.5;      // [rad] bound on |gamma_cmd|
  // Empty when fine, else names the field and its allowed range (the declared ranges of
  // for_each_param, then K, t_d, l_m, C0). `check_c0` = false skips the C0 checks (searches
  // over C0 start from any value).
  std::string validate(bool check_c0 = true) const;
};

// The keys of section `robust` (config/default.yaml). K and t_d are cascade.initial, l_m is
// mpc.lm_rad, C0 is computed online (section 4): not keys of their own.
template <class F>
void for_each_param(RobustSettings& s, F&& f) {
  f(param::closed_open("dk_rel", 0.0, 1.0), s.dK_rel);
  f(param::closed_open("dtd_rel", 0.0, 1.0), s.dtd_rel);
  f(param::open("be_rad", 0.0, 3.14159265358979323846, "rad"), s.b_e);
}

// Frequency grid of all suprema over w: `points` log-spaced points in [w_min, w_max], plus the
// kinks of the weights (w = l_r/l_m of W_p, w = pi/delta t_d of W_m); then the `refine_peaks`
// largest local maxima are refined by golden-section search between their grid neighbours to
// a relative frequency width of 1e-10.
struct GridSettings {
  double w_min = 1e-3;    // [rad/s]
  double w_max = 1e3;     // [rad/s]
  int points = 2000;      // [-]
  int refine_peaks = 8;   // [-]
  double rel_tol = 1e-6;  // [-] relative width of the final bisection bracket of C0 or l_r
  std::string validate() const;
};

// Weights. W_m is real and non-negative (its phase is absorbed by Delta).
double weight_m(double w, const RobustSettings& s);
double weight_p(double w, double l_r, const RobustSettings& s);  // (7)

Complex loop_l0(double w, const RobustSettings& s);     // L0 = C0 K/(jw)
Complex nominal_t0(double w, const RobustSettings& s);  // T0
Complex nominal_s0(double w, const RobustSettings& s);  // S0 = 1 - T0
Complex smith_loop(double w, const RobustSettings& s);  // L = C G with C of (5)

// Image of the closed unit disc under Delta -> (a + b Delta)/(c + d Delta).
struct MobiusDisc {
  bool bounded = false;  // |d| < |c|; else the pole lies in the disc and the image is unbounded
  Complex centre;
  double radius = 0.0;
  double sup_abs() const;  // sup |image| = |centre| + radius (+inf when not bounded)
};
MobiusDisc mobius_unit_disc(Complex a, Complex b, Complex c, Complex d);

double robust_stability_value(double w, const RobustSettings& s);      // |W_m T0|
double rhs_sufficient(double w, double l_r, const RobustSettings& s);  // RHS of (9)
// The bound of appendix A itself: |W_p| (|S0| + |W_m T0| |1 - e^{jwtd}|) / (1 - |W_m T0|)
// >= sup_Delta |W_p S^p| (+inf without robust stability). With X = |W_m T0| and U this bound,
// RHS(9) = X + (1 - X) U: (9) < 1 exactly when U < 1, and RHS(9) >= U >= exact wherever
// RHS(9) <= 1. Above 1 the RHS of (9) is not an upper bound of the exact value (U is).
double appendix_a_bound(double w, double l_r, const RobustSettings& s);
double robust_performance_exact(double w, double l_r, const RobustSettings& s);  // LHS of (8)

// One row of paper Fig. 3.
struct FrequencyPoint {
  double w;        // [rad/s]
  double s0;       // |S0|
  double t0;       // |T0|
  double inv_wp;   // 1/|W_p|
  double inv_wm;   // 1/|W_m| (+inf where W_m = 0)
  double rhs9;     // RHS of (9)
  double exact8;   // sup_Delta |W_p S^p_td|
  double bound_a;  // appendix A bound on exact8
};
std::vector<FrequencyPoint> curves(const RobustSettings& s, double l_r, const GridSettings& g);

// Supremum over the grid (with refinement) of a function of w.
struct Peak {
  double w = 0.0;      // [rad/s] where it is reached
  double value = 0.0;  // the supremum
};
Peak peak_robust_stability(const RobustSettings& s, const GridSettings& g);
Peak peak_sufficient(const RobustSettings& s, double l_r, const GridSettings& g);
Peak peak_exact(const RobustSettings& s, double l_r, const GridSettings& g);

// Result of a bisection: `value` is the last point on the feasible side, the bracket
// [value, value (1 + rel_tol)] contains the bound; `peak_w` is the binding frequency.
struct SearchResult {
  bool ok = false;
  std::string error;
  double value = 0.0;
  double peak_w = 0.0;  // [rad/s]
  int iterations = 0;
};

// Largest-magnitude C0 (same sign as K, so that C0 K > 0) with |W_m T0| < 1 for all w.
// |T0(jw)| = k/sqrt(w^2 + k^2), k = C0 K, rises with k at every w: the condition is monotone.
SearchResult c0_max_robust_stability(const RobustSettings& s, const GridSettings& g);
// Largest l_r satisfying (9) for s.C0; W_p rises with l_r at every w: monotone.
SearchResult lr_max_sufficient(const RobustSettings& s, const GridSettings& g);
// Largest l_r satisfying the exact (8) for s.C0.
SearchResult lr_max_exact(const RobustSettings& s, const GridSettings& g);

// The C0 in (0, C0_max_rs] (sign of K) that maximises l_r of (9) (or of (8) when `exact`):
// a log-spaced scan of 41 gains, then golden-section search in the bracket around the best.
struct GainChoice {
  bool ok = false;
  std::string error;
  double C0 = 0.0;   // [m/rad]
  double l_r = 0.0;  // [rad/s]
  double C0_max_rs = 0.0;
};
GainChoice c0_maximising_lr(const RobustSettings& s, const GridSettings& g, bool exact = false);

}  // namespace kite::robust
