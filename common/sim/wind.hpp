// Wind field of the plant: mean wind along `direction_rad` with an optional shear profile,
// discrete 1-cos gusts and Gauss-Markov turbulence, all seeded and deterministic.
//
// Output: v_w_G [m/s], wind velocity at height z [m] and time t [s] in the ground frame G.
// The field depends only on (seed, t, z), never on the integration step: gusts are
// functions of time and the turbulence lives on a fixed knot grid.
#pragma once

#include "sim/rng.hpp"
#include "sim/sim_settings.hpp"

#include <Eigen/Core>

namespace kite::sim {

using Vec3 = Eigen::Matrix<double, 3, 1>;

class WindField {
 public:
  WindField() = default;
  WindField(const WindSettings& s, std::uint64_t seed);

  // Makes at() valid on [t, t + h]; call once per sub-step with non-decreasing t.
  // h must not exceed turbulence.knot_interval_s (validated by SimSettings).
  void advance_to(double t, double h);

  // v_w_G at height z and time t, t within the window of the last advance_to().
  Vec3 at(double t, double z) const;

  // Shear factor of the mean wind at height z (1 without shear).
  double shear_factor(double z) const;

 private:
  struct Gust {
    double start = 0.0, end = 0.0, amplitude = 0.0;
  };
  Gust draw_gust(double after);
  double gust(const Gust& g, double t) const;
  Vec3 draw_turbulence_step(const Vec3& prev);

  enum class Shear { kNone, kPower, kLog };
  WindSettings s_;
  Shear shear_ = Shear::kNone;
  double log_den_ = 1.0;
  Vec3 dir_ = Vec3::UnitX();      // mean wind direction
  Vec3 lateral_ = Vec3::UnitY();  // horizontal, perpendicular to dir_
  Rng gust_rng_;
  Rng turb_rng_;
  Gust gusts_[2];
  long knot0_ = 0;  // index of knots_[0]
  Vec3 knots_[3];   // (along, lateral, vertical) turbulence at knots knot0_..knot0_+2
  double turb_a_ = 0.0, turb_b_ = 0.0, sigma_ = 0.0;
};

}  // namespace kite::sim
