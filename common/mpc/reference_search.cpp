#include "mpc/reference_search.hpp"

#include "mpc/wrap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kite::mpc {

double ReferenceSearch::distance_sq(const model::Vec2& xi, const model::Vec2& ref,
                                    double cos_theta) {
  const double dth = xi(0) - ref(0);
  const double dph = cos_theta * wrap_angle(xi(1) - ref(1));
  return dth * dth + dph * dph;
}

SearchResult ReferenceSearch::find(const model::Vec2& xi, double gamma_hat, int elapsed,
                                   const model::Vec2* xi_ref, const double* gamma_ref, int n,
                                   const SearchSettings& s) {
  SearchResult res;
  if (n <= 0) return res;
  const double ct = std::cos(xi(0));
  auto wrap = [n](int i) { return ((i % n) + n) % n; };

  if (index_ >= 0 && elapsed >= 0 && elapsed < n / 4) {
    // The window must stay well short of half a period, where the other branch passes
    // through the crossing.
    const int half = std::max(n / 8, 1);
    const int back = std::min(s.back, half);
    const int fwd = std::min(s.forward, half);
    const int centre = index_ + elapsed;
    double best = std::numeric_limits<double>::infinity();
    int best_i = wrap(centre);
    for (int j = -back; j <= fwd; ++j) {
      const int i = wrap(centre + j);
      const double d2 = distance_sq(xi, xi_ref[i], ct);
      if (d2 < best) {
        best = d2;
        best_i = i;
      }
    }
    if (std::sqrt(best) <= s.relock_distance) {
      index_ = best_i;
      res.index = best_i;
      res.distance = std::sqrt(best);
      res.global = false;
      return res;
    }
  }

  double best = std::numeric_limits<double>::infinity();
  int best_i = 0;
  for (int i = 0; i < n; ++i) {
    const double dg = wrap_angle(gamma_ref[i] - gamma_hat);
    const double score = distance_sq(xi, xi_ref[i], ct) + s.heading_weight * dg * dg;
    if (score < best) {
      best = score;
      best_i = i;
    }
  }
  index_ = best_i;
  res.index = best_i;
  res.distance = std::sqrt(distance_sq(xi, xi_ref[best_i], ct));
  res.global = true;
  return res;
}

}  // namespace kite::mpc
