#include "planner/figure_eight.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace kite::planner {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kClosureTol = 1e-9;  // [rad]

bool finite(double x) { return std::isfinite(x); }

std::string range_error(const char* field, double value, const char* range) {
  std::ostringstream os;
  os << field << " = " << value << " is out of range: allowed " << range;
  return os.str();
}

std::string validate_params(const model::ModelParams& p) {
  if (!finite(p.v) || p.v <= 0.0) return range_error("params.v", p.v, "(0, inf) m/s");
  if (!finite(p.r) || p.r <= 0.0) return range_error("params.r", p.r, "(0, inf) m");
  return {};
}

int points_for(double omega, double ts) {
  return 2 * static_cast<int>(std::lround(kPi / (omega * ts)));
}

// Headings of one period: shape g_i, amplitude A from the zero-mean vertical velocity
// condition sum cos(A g_i) = 0.
using Headings = ShapeCache::Entry;

Headings compute_headings(const PlannerSettings& s, int n) {
  Headings h;
  h.n = n;
  h.harmonic3 = s.harmonic3;
  h.l_m = s.l_m;
  const int half = n / 2;
  std::vector<double> g(static_cast<std::size_t>(n));
  double peak = 0.0;
  for (int i = 0; i < half; ++i) {
    const double x = 2.0 * kPi * i / n;
    const double gi = std::cos(x) + s.harmonic3 * std::cos(3.0 * x);
    g[static_cast<std::size_t>(i)] = gi;
    g[static_cast<std::size_t>(i) + static_cast<std::size_t>(half)] =
        -gi;  // exact antisymmetry, not cos(x + pi)
    peak = std::max(peak, std::abs(gi));
  }
  // Sum pairs (i, i + N/2) first: cos is even, so the sum is twice the half sum exactly.
  const auto mean_cos = [&](double a) {
    double acc = 0.0;
    for (int i = 0; i < half; ++i) acc += std::cos(a * g[static_cast<std::size_t>(i)]);
    return acc / half;
  };
  const double a_lo = 0.5 * kPi / peak;  // all |gamma| <= pi/2: mean cos > 0
  const double a_max = s.l_m / peak;
  // First sign change on the scan grid a_k = a_lo + (a_max - a_lo) k / kScan, k = 1..kScan,
  // then bisection to adjacent doubles. mean_cos is non-increasing in a on [0, pi/peak), which
  // contains [a_lo, a_max] (d/da = -mean(g_i sin(a g_i)) <= 0 while |a g_i| < pi, and
  // l_m < pi), so the first grid point with mean_cos <= 0 is found by bisection over k: the
  // same point as a linear scan, in 7 sums instead of up to 64.
  constexpr int kScan = 64;
  const auto scan_point = [&](int k) { return a_lo + (a_max - a_lo) * k / kScan; };
  if (mean_cos(scan_point(kScan)) > 0.0) {
    std::ostringstream os;
    os << "cannot close the path with |gamma*| <= l_m = " << s.l_m
       << " rad: the mean vertical velocity stays positive (needs a larger l_m, b3 = 0 needs "
          "about 2.405 rad, or another harmonic3)";
    h.error = os.str();
    return h;
  }
  int k_pos = 0;      // a_lo (k = 0) or the last grid point with mean_cos > 0
  int k_neg = kScan;  // the first grid point with mean_cos <= 0
  while (k_neg - k_pos > 1) {
    const int k = (k_pos + k_neg) / 2;
    (mean_cos(scan_point(k)) <= 0.0 ? k_neg : k_pos) = k;
  }
  double lo = k_pos == 0 ? a_lo : scan_point(k_pos);
  double hi = scan_point(k_neg);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (mean_cos(mid) > 0.0 ? lo : hi) = mid;
  }
  h.amplitude = std::abs(mean_cos(lo)) < std::abs(mean_cos(hi)) ? lo : hi;
  h.gamma.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < half; ++i) {
    const double gi = h.amplitude * g[static_cast<std::size_t>(i)];
    h.gamma[static_cast<std::size_t>(i)] = gi;
    h.gamma[static_cast<std::size_t>(i) + static_cast<std::size_t>(half)] = -gi;
  }
  return h;
}

// The headings for n from the cache (computed and kept on a miss); without a cache computed
// into *local. The reference is valid until the next insertion into the cache.
const Headings& headings(const PlannerSettings& s, int n, ShapeCache* cache, Headings* local) {
  if (cache != nullptr) {
    if (const Headings* e = cache->find(n, s.harmonic3, s.l_m)) return *e;
    return cache->insert(compute_headings(s, n));
  }
  *local = compute_headings(s, n);
  return *local;
}

double rate_peak(const std::vector<double>& gamma, double ts) {
  const std::size_t n = gamma.size();
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    worst = std::max(worst, std::abs(gamma[(i + 1) % n] - gamma[i]) / ts);
  }
  return worst;
}

// The recursion xi_{i+1} = f_d(xi_i, gamma_i) from xi_0, N points.
std::vector<model::Vec2> roll_out(const model::Vec2& xi0, const std::vector<double>& gamma,
                                  const model::ModelParams& p, double ts) {
  std::vector<model::Vec2> xi;
  xi.reserve(gamma.size());
  model::Vec2 x = xi0;
  for (std::size_t i = 0; i < gamma.size(); ++i) {
    xi.push_back(x);
    x = model::f_d(x, gamma[i], p, ts);
  }
  return xi;
}

// Self-intersection: where phi - axis turns from <= 0 to > 0 nearest to index 0 (the kite
// flies through the crossing at about i = 0 heading to +phi). False when not found.
bool crossing(const std::vector<model::Vec2>& xi, double axis, double* theta_x) {
  const int n = static_cast<int>(xi.size());
  const auto at = [&](int j) { return xi[static_cast<std::size_t>(((j % n) + n) % n)]; };
  for (int k = 0; k <= n / 4; ++k) {
    for (int j : {k, -k - 1}) {
      const model::Vec2 a = at(j);
      const model::Vec2 b = at(j + 1);
      const double pa = a(1) - axis;
      const double pb = b(1) - axis;
      if (pa <= 0.0 && pb > 0.0) {
        *theta_x = a(0) + (b(0) - a(0)) * (-pa / (pb - pa));
        return true;
      }
    }
  }
  return false;
}

struct Path {
  std::string error;
  Headings h;
  std::vector<model::Vec2> xi;
  double theta_cross = 0.0;
};

// Headings and points for N, with the crossing at theta_c and the axis at phi_c.
Path generate(const PlannerSettings& s, const model::ModelParams& p, int n, ShapeCache* cache) {
  Path out;
  Headings local;
  out.h = headings(s, n, cache, &local);
  if (!out.h.error.empty()) {
    out.error = out.h.error;
    return out;
  }
  const std::size_t half = static_cast<std::size_t>(n / 2);
  double theta0 = s.theta_c;
  for (int it = 0; it < 50; ++it) {
    const std::vector<model::Vec2> xi = roll_out(model::Vec2(theta0, 0.0), out.h.gamma, p, s.ts);
    for (const model::Vec2& x : xi) {
      if (!(std::cos(x(0)) > 1e-3) || !finite(x(1))) {
        out.error =
            "the path reaches the zenith or the ground (theta outside (0, pi/2)): "
            "lower omega* size or move theta_c";
        return out;
      }
    }
    const double axis = 0.5 * (xi[0](1) + xi[half](1));
    double theta_x = 0.0;
    if (!crossing(xi, axis, &theta_x)) {
      out.error = "internal: the path has no self-intersection near its start";
      return out;
    }
    const double miss = s.theta_c - theta_x;
    if (std::abs(miss) < 1e-13 || it == 49) {
      out.theta_cross = theta_x;
      out.xi = roll_out(model::Vec2(theta0, s.phi_c - axis), out.h.gamma, p, s.ts);
      return out;
    }
    theta0 += miss;
  }
  return out;
}

std::string validate_request(const PlannerSettings& s, const model::ModelParams& p) {
  std::string e = s.validate();
  if (e.empty()) e = validate_params(p);
  return e;
}

}  // namespace

const ShapeCache::Entry* ShapeCache::find(int n, double harmonic3, double l_m) const {
  for (const Entry& e : entries_) {
    if (e.n == n && e.harmonic3 == harmonic3 && e.l_m == l_m) {
      ++hits_;
      return &e;
    }
  }
  return nullptr;
}

const ShapeCache::Entry& ShapeCache::insert(Entry e) {
  ++misses_;
  if (entries_.size() < kCapacity) {
    entries_.reserve(kCapacity);  // entries never move: references stay valid until replaced
    entries_.push_back(std::move(e));
    return entries_.back();
  }
  Entry& slot = entries_[next_];
  next_ = (next_ + 1) % kCapacity;
  slot = std::move(e);
  return slot;
}

std::string PlannerSettings::validate() const {
  if (!finite(ts) || ts <= 0.0 || ts > 1.0) return range_error("ts", ts, "(0, 1] s");
  if (!finite(omega) || omega <= 0.0) return range_error("omega", omega, "(0, inf) rad/s");
  if (!finite(l_m) || l_m <= 0.5 * kPi || l_m >= kPi) {
    return range_error("l_m", l_m, "(pi/2, pi) rad");
  }
  if (!finite(harmonic3) || std::abs(harmonic3) > 0.3) {
    return range_error("harmonic3", harmonic3, "[-0.3, 0.3]");
  }
  if (!finite(theta_min) || theta_min < 0.0 || theta_min >= 0.5 * kPi) {
    return range_error("theta_min", theta_min, "[0, pi/2) rad");
  }
  if (!finite(theta_max) || theta_max <= theta_min || theta_max >= 0.5 * kPi) {
    return range_error("theta_max", theta_max, "(theta_min, pi/2) rad");
  }
  if (!finite(theta_c) || theta_c <= theta_min || theta_c >= theta_max) {
    return range_error("theta_c", theta_c, "(theta_min, theta_max) rad");
  }
  if (!finite(phi_min) || phi_min < -kPi) {
    return range_error("phi_min", phi_min, "[-pi, phi_max) rad");
  }
  if (!finite(phi_max) || phi_max <= phi_min || phi_max > kPi) {
    return range_error("phi_max", phi_max, "(phi_min, pi] rad");
  }
  if (!finite(phi_c) || phi_c <= phi_min || phi_c >= phi_max) {
    return range_error("phi_c", phi_c, "(phi_min, phi_max) rad");
  }
  if (max_points < 8 || max_points > 10000000) {
    return range_error("max_points", max_points, "[8, 1e7]");
  }
  const double n = 2.0 * kPi / (omega * ts);
  if (n < 8.0 || n > max_points) {
    return range_error("omega", omega, "such that 8 <= 2 pi/(omega ts) <= max_points");
  }
  return {};
}

PlanResult plan(const PlannerSettings& s, const model::ModelParams& p, double l_r,
                ShapeCache* cache) {
  PlanResult r;
  r.error = validate_request(s, p);
  if (r.error.empty() && !(l_r > 0.0)) r.error = range_error("l_r", l_r, "(0, inf] rad/s");
  if (!r.error.empty()) return r;
  const int n = points_for(s.omega, s.ts);
  Path path = generate(s, p, n, cache);
  if (!path.error.empty()) {
    r.error = path.error;
    return r;
  }
  const std::vector<double>& gamma = path.h.gamma;
  const std::vector<model::Vec2>& xi = path.xi;
  r.amplitude = path.h.amplitude;
  r.theta_cross = path.theta_cross;
  for (double g : gamma) r.gamma_peak = std::max(r.gamma_peak, std::abs(g));
  r.rate_peak = rate_peak(gamma, s.ts);
  const model::Vec2 wrap = model::f_d(xi.back(), gamma.back(), p, s.ts) - xi.front();
  r.closure_error = wrap.cwiseAbs().maxCoeff();
  double th_lo = xi[0](0), th_hi = xi[0](0), ph_lo = xi[0](1), ph_hi = xi[0](1);
  for (const model::Vec2& x : xi) {
    th_lo = std::min(th_lo, x(0));
    th_hi = std::max(th_hi, x(0));
    ph_lo = std::min(ph_lo, x(1));
    ph_hi = std::max(ph_hi, x(1));
  }
  r.width = ph_hi - ph_lo;
  r.height = th_hi - th_lo;
  r.theta_low = th_lo;
  r.theta_high = th_hi;
  const double omega = 2.0 * kPi / (n * s.ts);

  std::ostringstream os;
  if (r.gamma_peak > s.l_m) {
    os << "|gamma*| reaches " << r.gamma_peak << " rad > l_m = " << s.l_m;
  } else if (r.rate_peak > l_r) {
    os << "omega* = " << omega << " rad/s cannot be flown with l_r = " << l_r
       << " rad/s: the heading rate reaches " << r.rate_peak << " rad/s";
    const OmegaChoice c = largest_omega(s, p, l_r, cache);
    if (c.ok) os << "; the largest flyable omega* is " << c.omega << " rad/s";
  } else if (!(r.closure_error < kClosureTol)) {
    os << "internal: closure error " << r.closure_error << " rad above " << kClosureTol;
  } else if (th_lo < s.theta_min || th_hi > s.theta_max) {
    os << "the path leaves the elevation bounds: theta in [" << th_lo << ", " << th_hi
       << "] rad, allowed [" << s.theta_min << ", " << s.theta_max
       << "]; raise omega* or move theta_c";
  } else if (ph_lo < s.phi_min || ph_hi > s.phi_max) {
    os << "the path leaves the azimuth bounds: phi in [" << ph_lo << ", " << ph_hi
       << "] rad, allowed [" << s.phi_min << ", " << s.phi_max << "]; raise omega* or move phi_c";
  }
  r.error = os.str();
  if (!r.error.empty()) return r;

  r.path.xi = xi;
  r.path.gamma = gamma;
  r.path.params = p;
  r.path.ts = s.ts;
  r.path.omega = omega;
  r.ok = true;
  return r;
}

OmegaChoice largest_omega(const PlannerSettings& s, const model::ModelParams& p, double l_r,
                          ShapeCache* cache) {
  OmegaChoice c;
  c.error = validate_request(s, p);
  if (c.error.empty() && !(l_r > 0.0)) c.error = range_error("l_r", l_r, "(0, inf] rad/s");
  if (!c.error.empty()) return c;
  if (std::isinf(l_r)) {
    c.ok = true;
    c.points = 8;
    c.omega = 2.0 * kPi / (8 * s.ts);
    return c;
  }
  // Continuous estimate: rate peak = A omega max|g'|, A about 2.4 / max|g|; then walk N.
  const int probe = std::max(8, points_for(0.3, s.ts));
  Headings local;
  const Headings& h = headings(s, probe, cache, &local);
  if (!h.error.empty()) {
    c.error = h.error;
    return c;
  }
  const double omega_est = l_r / (rate_peak(h.gamma, s.ts) / (2.0 * kPi / (probe * s.ts)));
  int n = std::max(8, points_for(omega_est, s.ts) - 8);
  for (; n <= s.max_points; n += 2) {
    const Headings& hn = headings(s, n, cache, &local);
    if (!hn.error.empty()) {
      c.error = hn.error;
      return c;
    }
    if (rate_peak(hn.gamma, s.ts) <= l_r) {
      c.ok = true;
      c.points = n;
      c.omega = 2.0 * kPi / (n * s.ts);
      return c;
    }
  }
  c.error = "no omega* with at most max_points points satisfies l_r";
  return c;
}

OmegaChoice omega_for_width(const PlannerSettings& s, const model::ModelParams& p, double width,
                            ShapeCache* cache) {
  OmegaChoice c;
  c.error = validate_request(s, p);
  if (c.error.empty() && !(width > 0.0 && width < 2.0 * kPi)) {
    c.error = range_error("width", width, "(0, 2 pi) rad");
  }
  if (!c.error.empty()) return c;
  double omega = s.omega;
  int n = points_for(omega, s.ts);
  for (int it = 0; it < 20; ++it) {
    const Path path = generate(s, p, n, cache);
    if (!path.error.empty()) {
      c.error = path.error;
      return c;
    }
    double lo = path.xi[0](1), hi = lo;
    for (const model::Vec2& x : path.xi) {
      lo = std::min(lo, x(1));
      hi = std::max(hi, x(1));
    }
    omega *= (hi - lo) / width;  // the size scales as 1/omega
    const int next = points_for(omega, s.ts);
    if (next < 8 || next > s.max_points) {
      c.error = range_error("width", width, "a size reachable with 8..max_points points");
      return c;
    }
    if (next == n) break;
    n = next;
  }
  c.ok = true;
  c.points = n;
  c.omega = 2.0 * kPi / (n * s.ts);
  return c;
}

PlanResult plan_adaptive(const PlannerSettings& s, const model::ModelParams& p, double l_r,
                         ShapeCache* cache) {
  const OmegaChoice c = largest_omega(s, p, l_r, cache);
  if (!c.ok) {
    PlanResult r;
    r.error = c.error;
    return r;
  }
  PlannerSettings t = s;
  t.omega = std::min(s.omega, c.omega);
  return plan(t, p, l_r, cache);
}

}  // namespace kite::planner
