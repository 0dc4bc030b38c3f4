// Test helper: a periodic figure-of-eight reference that closes exactly under f_d.
// gamma*_i = a sin(2 pi i / N) with a (about 2.405, the first zero of J0) chosen so that
// sum_i cos(gamma*_i) = 0: theta closes; phi closes by the half-period symmetry.
// Point 0 is the left end of the figure (heading up); the branches cross near N/4 and
// 3N/4 (find_crossing gives the exact pair of indices).
#pragma once

#include "model/kinematics.hpp"
#include "planner/reference_path.hpp"

#include <cmath>

namespace kite::mpc::testing {

inline planner::ReferencePath make_eight(const model::ModelParams& p, double ts, int n,
                                         double theta_centre = 0.6, double phi_centre = 0.0) {
  auto gam = [n](double a, int i) { return a * std::sin(2.0 * M_PI * i / n); };
  auto sum_cos = [&](double a) {
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += std::cos(gam(a, i));
    return s;
  };
  double lo = 2.0, hi = 2.8;  // sum_cos(lo) > 0 > sum_cos(hi)
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (sum_cos(mid) > 0.0 ? lo : hi) = mid;
  }
  const double a = 0.5 * (lo + hi);
  planner::ReferencePath path;
  path.params = p;
  path.ts = ts;
  path.omega = 2.0 * M_PI / (n * ts);
  path.gamma.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) path.gamma[static_cast<std::size_t>(i)] = gam(a, i);
  // theta does not depend on phi: place the crossing (i = N/4) at theta_centre.
  auto integrate = [&](const model::Vec2& x0) {
    path.xi.assign(1, x0);
    for (int i = 0; i + 1 < n; ++i) {
      path.xi.push_back(model::f_d(path.xi.back(), path.gamma[static_cast<std::size_t>(i)], p, ts));
    }
  };
  integrate(model::Vec2(theta_centre, 0.0));
  const double dth = theta_centre - path.xi[static_cast<std::size_t>(n / 4)](0);
  integrate(model::Vec2(theta_centre + dth, 0.0));
  const double dph = phi_centre - path.xi[static_cast<std::size_t>(n / 4)](1);
  for (auto& x : path.xi) x(1) += dph;
  return path;
}

// The self-intersection: the closest pair of points (i, j) of the path that are between a
// quarter and three quarters of a period apart (the two branches at the crossing).
struct Crossing {
  int i = 0, j = 0;
  double distance = 0.0;
};
inline Crossing find_crossing(const planner::ReferencePath& path) {
  const int n = path.size();
  Crossing best;
  best.distance = 1e9;
  for (int i = 0; i < n; ++i) {
    for (int j = i + n / 4; j <= i + 3 * n / 4 && j < n; ++j) {
      const double dd =
          (path.xi[static_cast<std::size_t>(i)] - path.xi[static_cast<std::size_t>(j)]).norm();
      if (dd < best.distance) best = Crossing{i, j, dd};
    }
  }
  return best;
}

}  // namespace kite::mpc::testing
