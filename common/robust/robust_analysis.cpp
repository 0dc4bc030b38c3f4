#include "robust/robust_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

namespace kite::robust {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
const Complex kJ(0.0, 1.0);

bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }

using param::range_error;

// Grid points plus the weight kinks that lie inside [w_min, w_max], sorted.
std::vector<double> frequency_grid(const GridSettings& g, const std::vector<double>& extra) {
  std::vector<double> w(static_cast<std::size_t>(g.points));
  const double l0 = std::log(g.w_min);
  const double l1 = std::log(g.w_max);
  for (int i = 0; i < g.points; ++i) {
    w[static_cast<std::size_t>(i)] = std::exp(l0 + (l1 - l0) * i / (g.points - 1));
  }
  // The log grid is sorted (exp and the rounding of its argument are monotone in i; checked),
  // so the few kinks are inserted in place instead of sorting all the points (the sort was
  // ~4 % of a kite-fly run: ~50 grid scans per planner update). Same sequence as a sort.
  if (!std::is_sorted(w.begin(), w.end())) std::sort(w.begin(), w.end());
  for (double e : extra) {
    if (std::isfinite(e) && e > g.w_min && e < g.w_max) {
      // Both sides of a kink: W_p and W_m are continuous there, but this keeps the peak exact.
      w.insert(std::upper_bound(w.begin(), w.end(), e), e);
    }
  }
  return w;
}

std::vector<double> kinks(const RobustSettings& s, double l_r) {
  std::vector<double> k;
  if (l_r > 0.0) k.push_back(l_r / s.l_m);
  if (s.dtd_rel > 0.0) k.push_back(kPi / (s.dtd_rel * s.t_d));
  return k;
}

// Golden-section maximisation of f on [a, b] down to a relative width of 1e-10.
Peak golden_max(const std::function<double(double)>& f, double a, double b) {
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  // Work in log w: the grid is logarithmic.
  double la = std::log(a);
  double lb = std::log(b);
  double x1 = lb - r * (lb - la);
  double x2 = la + r * (lb - la);
  double f1 = f(std::exp(x1));
  double f2 = f(std::exp(x2));
  while (lb - la > 1e-10) {
    if (f1 < f2) {
      la = x1;
      x1 = x2;
      f1 = f2;
      x2 = la + r * (lb - la);
      f2 = f(std::exp(x2));
    } else {
      lb = x2;
      x2 = x1;
      f2 = f1;
      x1 = lb - r * (lb - la);
      f1 = f(std::exp(x1));
    }
  }
  return f1 > f2 ? Peak{std::exp(x1), f1} : Peak{std::exp(x2), f2};
}

// sup_w f(w): grid, then refinement of the largest local maxima. A NaN counts as +inf
// (unbounded image) so that it can never pass a check.
Peak grid_peak(const std::function<double(double)>& f_raw, const GridSettings& g,
               const std::vector<double>& extra) {
  const auto f = [&](double w) {
    const double v = f_raw(w);
    return std::isnan(v) ? kInf : v;
  };
  const std::vector<double> w = frequency_grid(g, extra);
  std::vector<double> v(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) v[i] = f(w[i]);
  Peak best;
  best.value = -kInf;
  std::vector<std::size_t> maxima;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (v[i] > best.value) best = Peak{w[i], v[i]};
    const bool left = i == 0 || v[i] >= v[i - 1];
    const bool right = i + 1 == w.size() || v[i] >= v[i + 1];
    if (left && right && i > 0 && i + 1 < w.size()) maxima.push_back(i);
  }
  if (!std::isfinite(best.value)) return best;
  const std::size_t n = std::min(maxima.size(), static_cast<std::size_t>(g.refine_peaks));
  std::partial_sort(maxima.begin(), maxima.begin() + static_cast<std::ptrdiff_t>(n), maxima.end(),
                    [&](std::size_t a, std::size_t b) { return v[a] > v[b]; });
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = maxima[k];
    const Peak p = golden_max(f, w[i - 1], w[i + 1]);
    if (p.value > best.value) best = p;
  }
  return best;
}

// Largest x in (0, inf) with feasible(x), assuming feasibility is monotone (true below the
// bound). Bracket grows from x0 by doubling up to x_cap.
SearchResult bisect_largest(const std::function<Peak(double)>& peak_at, double x0, double x_cap,
                            double rel_tol, const char* what) {
  SearchResult r;
  double lo = 0.0;
  double hi = x0;
  Peak p = peak_at(hi);
  while (p.value < 1.0) {
    lo = hi;
    hi *= 2.0;
    ++r.iterations;
    if (hi > x_cap) {
      std::ostringstream os;
      os << what << " is unbounded: the condition still holds at " << lo;
      r.error = os.str();
      r.value = lo;
      return r;
    }
    p = peak_at(hi);
  }
  double peak_w = p.w;
  while (hi - lo > rel_tol * hi) {
    const double mid = 0.5 * (lo + hi);
    const Peak pm = peak_at(mid);
    ++r.iterations;
    if (pm.value < 1.0) {
      lo = mid;
    } else {
      hi = mid;
      peak_w = pm.w;
    }
  }
  if (lo <= 0.0) {
    std::ostringstream os;
    os << what << ": no positive value satisfies the condition";
    r.error = os.str();
    return r;
  }
  r.ok = true;
  r.value = lo;
  r.peak_w = peak_w;
  return r;
}

}  // namespace

std::string GridSettings::validate() const {
  if (!finite_positive(w_min)) return range_error("w_min", w_min, "(0, w_max) rad/s");
  if (!std::isfinite(w_max) || w_max <= w_min) {
    return range_error("w_max", w_max, "(w_min, inf) rad/s");
  }
  if (points < 10 || points > 10000000) {
    return range_error("points", points, "[10, 1e7]");
  }
  if (refine_peaks < 0 || refine_peaks > 1000) {
    return range_error("refine_peaks", refine_peaks, "[0, 1000]");
  }
  if (!std::isfinite(rel_tol) || rel_tol < 1e-14 || rel_tol > 0.1) {
    return range_error("rel_tol", rel_tol, "[1e-14, 0.1]");
  }
  return {};
}

double weight_m(double w, const RobustSettings& s) {
  const double ratio = 1.0 + s.dK_rel;  // (K + delta K)/K with delta K of the sign of K
  const double dtd = s.dtd_rel * s.t_d;
  if (dtd <= 0.0 || w < kPi / dtd) return std::abs(ratio * std::exp(-kJ * (dtd * w)) - 1.0);
  return ratio + 1.0;
}

double weight_p(double w, double l_r, const RobustSettings& s) {
  if (w < l_r / s.l_m) return s.l_m / s.b_e;
  return l_r / (s.b_e * w);
}

Complex loop_l0(double w, const RobustSettings& s) { return s.C0 * s.K / (kJ * w); }

Complex nominal_t0(double w, const RobustSettings& s) {
  // k/(jw + k) rather than L0/(1+L0): exact at w -> 0.
  const double k = s.C0 * s.K;
  return k / (kJ * w + k);
}

Complex nominal_s0(double w, const RobustSettings& s) {
  const double k = s.C0 * s.K;
  return kJ * w / (kJ * w + k);
}

Complex smith_loop(double w, const RobustSettings& s) {
  const Complex g0 = s.K / (kJ * w);
  const Complex delay = std::exp(-kJ * (w * s.t_d));
  const Complex c = s.C0 / (1.0 + s.C0 * g0 * (1.0 - delay));  // (5)
  return c * g0 * delay;                                       // L = C G, G of (4)
}

double MobiusDisc::sup_abs() const { return bounded ? std::abs(centre) + radius : kInf; }

MobiusDisc mobius_unit_disc(Complex a, Complex b, Complex c, Complex d) {
  MobiusDisc m;
  const double den = std::norm(c) - std::norm(d);
  if (!(den > 0.0)) return m;
  m.bounded = true;
  m.centre = (a * std::conj(c) - b * std::conj(d)) / den;
  m.radius = std::abs(b * c - a * d) / den;
  return m;
}

double robust_stability_value(double w, const RobustSettings& s) {
  return weight_m(w, s) * std::abs(nominal_t0(w, s));
}

double rhs_sufficient(double w, double l_r, const RobustSettings& s) {
  const double wp = weight_p(w, l_r, s);
  const double one_minus_delay = std::abs(1.0 - std::exp(kJ * (w * s.t_d)));
  return robust_stability_value(w, s) * (1.0 + wp * one_minus_delay) +
         wp * std::abs(nominal_s0(w, s));
}

double appendix_a_bound(double w, double l_r, const RobustSettings& s) {
  const double x = robust_stability_value(w, s);
  if (!(x < 1.0)) return kInf;
  const double one_minus_delay = std::abs(1.0 - std::exp(kJ * (w * s.t_d)));
  return weight_p(w, l_r, s) * (std::abs(nominal_s0(w, s)) + x * one_minus_delay) / (1.0 - x);
}

double robust_performance_exact(double w, double l_r, const RobustSettings& s) {
  const Complex t0 = nominal_t0(w, s);
  const Complex delay = std::exp(-kJ * (w * s.t_d));
  const double wm = weight_m(w, s);
  const MobiusDisc m =
      mobius_unit_disc(nominal_s0(w, s), wm * t0 * (delay - 1.0), 1.0, wm * t0 * delay);
  return weight_p(w, l_r, s) * m.sup_abs();
}

std::vector<FrequencyPoint> curves(const RobustSettings& s, double l_r, const GridSettings& g) {
  const std::vector<double> w = frequency_grid(g, kinks(s, l_r));
  std::vector<FrequencyPoint> out;
  out.reserve(w.size());
  for (double wi : w) {
    FrequencyPoint p;
    p.w = wi;
    p.s0 = std::abs(nominal_s0(wi, s));
    p.t0 = std::abs(nominal_t0(wi, s));
    p.inv_wp = 1.0 / weight_p(wi, l_r, s);
    const double wm = weight_m(wi, s);
    p.inv_wm = wm > 0.0 ? 1.0 / wm : kInf;
    p.rhs9 = rhs_sufficient(wi, l_r, s);
    p.exact8 = robust_performance_exact(wi, l_r, s);
    p.bound_a = appendix_a_bound(wi, l_r, s);
    out.push_back(p);
  }
  return out;
}

Peak peak_robust_stability(const RobustSettings& s, const GridSettings& g) {
  return grid_peak([&](double w) { return robust_stability_value(w, s); }, g, kinks(s, 0.0));
}

Peak peak_sufficient(const RobustSettings& s, double l_r, const GridSettings& g) {
  return grid_peak([&](double w) { return rhs_sufficient(w, l_r, s); }, g, kinks(s, l_r));
}

Peak peak_exact(const RobustSettings& s, double l_r, const GridSettings& g) {
  return grid_peak([&](double w) { return robust_performance_exact(w, l_r, s); }, g, kinks(s, l_r));
}

SearchResult c0_max_robust_stability(const RobustSettings& s, const GridSettings& g) {
  SearchResult r;
  r.error = s.validate(false);
  if (r.error.empty()) r.error = g.validate();
  if (!r.error.empty()) return r;
  const double sign = s.K > 0.0 ? 1.0 : -1.0;
  const auto peak_at = [&](double c0_abs) {
    RobustSettings t = s;
    t.C0 = sign * c0_abs;
    return peak_robust_stability(t, g);
  };
  // The loop gain k = |C0 K| = 1 rad/s is a natural first bracket end.
  r = bisect_largest(peak_at, 1.0 / std::abs(s.K), 1e9, g.rel_tol, "|C0| with robust stability");
  r.value *= sign;
  return r;
}

namespace {
SearchResult lr_max(const RobustSettings& s, const GridSettings& g, bool exact) {
  SearchResult r;
  r.error = s.validate(true);
  if (r.error.empty()) r.error = g.validate();
  if (!r.error.empty()) return r;
  const Peak rs = peak_robust_stability(s, g);
  if (!(rs.value < 1.0)) {
    std::ostringstream os;
    os << "C0 = " << s.C0 << " is not robustly stable (|W_m T0| = " << rs.value
       << " at w = " << rs.w << " rad/s): no l_r > 0 satisfies the robust performance condition";
    r.error = os.str();
    return r;
  }
  const auto peak_at = [&](double l_r) {
    return exact ? peak_exact(s, l_r, g) : peak_sufficient(s, l_r, g);
  };
  return bisect_largest(peak_at, 0.1, 1e6, g.rel_tol, exact ? "l_r of (8)" : "l_r of (9)");
}
}  // namespace

SearchResult lr_max_sufficient(const RobustSettings& s, const GridSettings& g) {
  return lr_max(s, g, false);
}

SearchResult lr_max_exact(const RobustSettings& s, const GridSettings& g) {
  return lr_max(s, g, true);
}

GainChoice c0_maximising_lr(const RobustSettings& s, const GridSettings& g, bool exact) {
  GainChoice out;
  const SearchResult rs = c0_max_robust_stability(s, g);
  if (!rs.ok) {
    out.error = rs.error;
    return out;
  }
  out.C0_max_rs = rs.value;
  const auto lr_of = [&](double c0) {
    RobustSettings t = s;
    t.C0 = c0;
    const SearchResult r = lr_max(t, g, exact);
    return r.ok ? r.value : 0.0;
  };
  // Scan |C0| over three decades below the robust-stability bound (log-spaced), keep the best.
  constexpr int kScan = 41;
  std::vector<double> c(kScan);
  std::vector<double> l(kScan);
  int best = 0;
  for (int i = 0; i < kScan; ++i) {
    // Stop a hair below the bound: at the bound itself |W_m T0| = 1 and l_r = 0.
    c[static_cast<std::size_t>(i)] =
        rs.value * (1.0 - 1e-6) * std::pow(1e-3, 1.0 - i / (kScan - 1.0));
    l[static_cast<std::size_t>(i)] = lr_of(c[static_cast<std::size_t>(i)]);
    if (l[static_cast<std::size_t>(i)] > l[static_cast<std::size_t>(best)]) best = i;
  }
  double a = c[static_cast<std::size_t>(std::max(best - 1, 0))];
  double b = c[static_cast<std::size_t>(std::min(best + 1, kScan - 1))];
  // Golden section on log|C0| inside the bracket, assuming l_r(C0) unimodal there.
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double la = std::log(std::abs(a));
  double lb = std::log(std::abs(b));
  const double sign = s.K > 0.0 ? 1.0 : -1.0;
  double x1 = lb - r * (lb - la);
  double x2 = la + r * (lb - la);
  double f1 = lr_of(sign * std::exp(x1));
  double f2 = lr_of(sign * std::exp(x2));
  while (lb - la > 1e-6) {
    if (f1 < f2) {
      la = x1;
      x1 = x2;
      f1 = f2;
      x2 = la + r * (lb - la);
      f2 = lr_of(sign * std::exp(x2));
    } else {
      lb = x2;
      x2 = x1;
      f2 = f1;
      x1 = lb - r * (lb - la);
      f1 = lr_of(sign * std::exp(x1));
    }
  }
  out.C0 = sign * std::exp(f1 > f2 ? x1 : x2);
  out.l_r = std::max(f1, f2);
  if (l[static_cast<std::size_t>(best)] > out.l_r) {
    out.C0 = c[static_cast<std::size_t>(best)];
    out.l_r = l[static_cast<std::size_t>(best)];
  }
  out.ok = out.l_r > 0.0;
  if (!out.ok) out.error = "no C0 below the robust-stability bound gives l_r > 0";
  return out;
}

}  // namespace kite::robust
