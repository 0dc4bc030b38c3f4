// Angle wrap for the guidance hot path: the same value as model::wrap_pi, bit for bit,
// without its fmod for angles already within one turn (the common case: per step the MPC
// wraps a few hundred differences of nearby angles; fmod dominated the step's own cost).
#pragma once

#include "model/kinematics.hpp"

#include <cmath>

namespace kite::mpc {

// Wraps an angle to (-pi, pi]. For 0 < a + pi < 2 pi, fmod(a + pi, 2 pi) is a + pi
// exactly, so model::wrap_pi returns (a + pi) - pi: the same expression here.
inline double wrap_angle(double a) {
  const double w = a + M_PI;
  if (w > 0.0 && w < 2.0 * M_PI) return w - M_PI;
  return model::wrap_pi(a);
}

}  // namespace kite::mpc
