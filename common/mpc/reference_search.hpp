// Closest reference point search that stays on the current lobe (paper section 3.2: "the
// closest point from the d-step ahead prediction", xi*_l).
//
// The figure-of-eight crosses itself at its centre, where a global nearest-point search can
// jump to the other branch. The search therefore uses continuity of the reference index:
// between two calls the index is advanced by the elapsed steps and only the window
// [l_prev + elapsed - back, l_prev + elapsed + forward] (modulo N) is searched. A global
// search is done at initialisation, after a path change (reset()), after a time jump, or
// when the window minimum is farther than relock_distance; it scores
//   dist^2 + heading_weight * wrap(gamma*_i - gamma_hat)^2
// so that at the crossing the branch flown in the kite's direction wins.
//
// Distance on the sphere, in the local metric at the query point:
//   dist^2 = (theta - theta*_i)^2 + cos^2(theta) wrap(phi - phi*_i)^2   [rad^2]
// (the squared great-circle distance to second order).
#pragma once

#include "model/kinematics.hpp"

#include <vector>

namespace kite::mpc {

struct SearchSettings {
  int back = 25;                 // [steps]
  int forward = 50;              // [steps]
  double relock_distance = 0.3;  // [rad]
  double heading_weight = 0.01;  // [-]
};

struct SearchResult {
  int index = -1;
  double distance = 0.0;  // [rad]
  bool global = false;
};

class ReferenceSearch {
 public:
  // Forget the previous index: the next find() is global.
  void reset() { index_ = -1; }
  int index() const { return index_; }

  // xi: query point [rad]; gamma_hat: the kite's heading at that point [rad]; elapsed:
  // steps since the previous call (negative: unknown, forces a global search).
  // xi_ref / gamma_ref: the path, n points. Never allocates.
  SearchResult find(const model::Vec2& xi, double gamma_hat, int elapsed, const model::Vec2* xi_ref,
                    const double* gamma_ref, int n, const SearchSettings& s);

  static double distance_sq(const model::Vec2& xi, const model::Vec2& ref, double cos_theta);

 private:
  int index_ = -1;
};

}  // namespace kite::mpc
