// Figure-of-eight path planner: paper section 2.1 (path design) and 3.2 (discrete, periodic
// reference that fulfils f_d). Runs when the model parameters or limits change, not every
// cycle; it allocates.
//
// Heading design. gamma*(x) = A (cos x + b3 cos 3x), x = omega* t, odd harmonics only, so
//   gamma*(x + pi) = -gamma*(x)  and  gamma*(-x) = gamma*(x).
// At x = 0 the kite flies through the crossing point heading down and to +phi
// (gamma* = A(1 + b3), about 2.4 rad for b3 = 0), turns through gamma* = 0 (flying up) at
// x = pi/2 on the +phi side and comes back down through the crossing heading to -phi
// (gamma* = -A(1 + b3)) at x = pi; the -phi lobe is the mirror image. This is the traction
// figure-of-eight "down in the middle" with up-loops at the sides, with |gamma*| < pi: the
// kite never heads straight to the ground (the l_m bound of section 3.2).
//
// Closure. Under f_d (forward Euler of 3b, 3c with step ts) and N = 2 pi/(omega* ts) points,
// N even, gamma*_{i+N/2} = -gamma*_i exactly:
//  - theta_{i+1} - theta_i = ts (v/r) cos(gamma*_i) repeats with period N/2, so theta is
//    periodic iff sum_i cos(gamma*_i) = 0 (zero mean vertical velocity). A is the smallest root
//    of that sum in [pi/(2 max|g|), l_m/max|g|], found by bisection to adjacent doubles
//    (for b3 = 0 and large N it tends to the first zero of J0, 2.4048).
//  - then theta_{i+N/2} = theta_i and phi_{i+1} - phi_i = ts (v/r) sin(gamma*_i)/cos(theta_i)
//    changes sign over half a period: phi closes by symmetry, and the lobes are mirror images
//    about phi_c = (phi_0 + phi_{N/2})/2.
// So closure is exact up to rounding (about 1e-15 rad) for any theta_0; theta_0 is then
// chosen by fixed-point iteration so that the self-intersection of the path lies at theta_c.
//
// Size. The angular size scales with (v/r)/omega*: omega* (or the width) and the shape b3
// determine it. Units: rad, rad/s, s.
#pragma once

#include "model/kinematics.hpp"
#include "planner/reference_path.hpp"

#include <string>
#include <vector>

namespace kite::planner {

class ShapeCache;  // below: headings kept across re-plans

struct PlannerSettings {
  double omega = 0.35;           // [rad/s] requested cycle frequency omega*; the plan realises
                                 // omega = 2 pi/(N ts) with N the nearest even integer
  double theta_c = 0.45;         // [rad] elevation of the crossing point of the eight
  double phi_c = 0.0;            // [rad] azimuth of the symmetry axis (wind direction = 0)
  double harmonic3 = 0.0;        // [-] b3 of gamma* = A (cos x + b3 cos 3x), in [-0.3, 0.3];
                                 // b3 < 0 flattens the eight; b3 > 0 needs l_m > 2.5
  double ts = 0.01;              // [s] step of f_d between points (the MPC's Ts)
  double l_m = 2.5;              // [rad] bound on |gamma*|, < pi
  double theta_min = 0.1;        // [rad] the path must stay within [theta_min, theta_max]
  double theta_max = 1.3;        // [rad]
  double phi_min = -1.2;         // [rad] the path must stay within [phi_min, phi_max]
  double phi_max = 1.2;          // [rad]
  int max_points = 200000;       // [-] largest N accepted (memory of the MPC's reference)
  std::string validate() const;  // empty when fine, else names the field and its range
};

struct PlanResult {
  bool ok = false;
  std::string error;           // why the request cannot be flown (empty when ok)
  ReferencePath path;          // filled when ok
  double amplitude = 0.0;      // [rad] A
  double gamma_peak = 0.0;     // [rad] max |gamma*_i|
  double rate_peak = 0.0;      // [rad/s] max |gamma*_{i+1} - gamma*_i|/ts, wrap included
  double closure_error = 0.0;  // [rad] max norm of f_d(xi_{N-1}, gamma_{N-1}) - xi_0
  double width = 0.0;          // [rad] phi range
  double height = 0.0;         // [rad] theta range
  double theta_cross = 0.0;    // [rad] elevation of the self-intersection
  double theta_low = 0.0;      // [rad] lowest elevation of the path (set when it was built)
  double theta_high = 0.0;     // [rad] highest elevation of the path
};

// The closed reference for settings.omega. Refused (ok = false, error says why and what
// would fly) when: settings or params invalid; omega* too high for the rate bound l_r
// [rad/s] (pass +inf to skip that check); |gamma*| <= l_m cannot close the path; the path
// leaves the bounds; closure error above 1e-9 rad.
PlanResult plan(const PlannerSettings& settings, const model::ModelParams& params, double l_r,
                ShapeCache* cache = nullptr);

struct OmegaChoice {
  bool ok = false;
  std::string error;
  double omega = 0.0;  // [rad/s] realised 2 pi/(N ts)
  int points = 0;      // N
};

// The headings of one period for N points depend only on (N, harmonic3, l_m), not on the model
// parameters, and their amplitude A costs ~50 sums of N/2 cosines (the root of the closure
// condition to adjacent doubles). A planner that re-plans (twice per eight, with l_r and hence N
// moving a little) keeps the last few here; results are bit-identical with and without it.
// Not thread-safe: one cache per planner.
class ShapeCache {
 public:
  struct Entry {
    int n = 0;
    double harmonic3 = 0.0, l_m = 0.0;
    std::string error;
    double amplitude = 0.0;
    std::vector<double> gamma;
  };
  static constexpr std::size_t kCapacity = 32;
  const Entry* find(int n, double harmonic3, double l_m) const;
  const Entry& insert(Entry e);  // replaces the oldest entry when full
  std::size_t hits() const { return hits_; }
  std::size_t misses() const { return misses_; }

 private:
  std::vector<Entry> entries_;
  std::size_t next_ = 0;
  mutable std::size_t hits_ = 0;
  std::size_t misses_ = 0;
};

// Largest omega* = 2 pi/(N ts), N even, whose discrete heading rate is <= l_r [rad/s].
OmegaChoice largest_omega(const PlannerSettings& settings, const model::ModelParams& params,
                          double l_r, ShapeCache* cache = nullptr);
// omega* whose path has the given phi range `width` [rad] (nearest even N).
OmegaChoice omega_for_width(const PlannerSettings& settings, const model::ModelParams& params,
                            double width, ShapeCache* cache = nullptr);
// What the adaptive planner calls when l_r (or the model) changes: settings.omega capped at
// largest_omega(l_r), then plan().
PlanResult plan_adaptive(const PlannerSettings& settings, const model::ModelParams& params,
                         double l_r, ShapeCache* cache = nullptr);

}  // namespace kite::planner
