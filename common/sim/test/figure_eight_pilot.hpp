// Test-local pilot (NOT the project's controller): pure pursuit of a lemniscate in the
// (theta, phi) plane plus a proportional heading loop delta = -kp wrap(gamma_ref - gamma).
// It uses the true state, so that the plant tests and the figures run do not depend on
// the estimator or the MPC. The lemniscate is flown downwards through the centre and
// upwards at the sides, the usual traction-phase pattern.
#pragma once

#include "model/kinematics.hpp"

#include <cmath>

namespace kite::sim::testing {

struct PilotSettings {
  double theta_center_rad = 0.45;
  double phi_half_width_rad = 0.5;
  double lobe_scale_rad = 0.42;  // theta(s) = c + B sin(2s) / (2 (1 + sin^2 s))
  double lookahead = 0.45;       // [rad of the curve parameter]
  double kp_m_per_rad = 0.6;     // heading gain; delta = -kp e because K < 0
  double max_delta_m = 1.0;
};

class FigureEightPilot {
 public:
  explicit FigureEightPilot(PilotSettings s = {}) : s_(s) {}

  // Reference point for parameter s: (theta, phi).
  void curve(double s, double* theta, double* phi) const {
    const double sn = std::sin(s);
    const double den = 1.0 + sn * sn;
    *phi = s_.phi_half_width_rad * std::cos(s) / den;
    *theta = s_.theta_center_rad + s_.lobe_scale_rad * 0.5 * std::sin(2.0 * s) / den;
  }

  // Steering command [m] from the kite's true (theta, phi, gamma).
  double command(double theta, double phi, double gamma) {
    // Track the nearest curve point, searching forward from the last one.
    // On the first call the whole curve is searched, later only forward of the last point.
    double best = 1e300, best_s = s_now_;
    const int lo = started_ ? -20 : 0, hi = started_ ? 60 : 628;
    started_ = true;
    for (int i = lo; i <= hi; ++i) {
      const double s = s_now_ + 0.01 * i;
      double th, ph;
      curve(s, &th, &ph);
      const double d = (th - theta) * (th - theta) + std::pow(std::cos(theta) * (ph - phi), 2);
      if (d < best) {
        best = d;
        best_s = s;
      }
    }
    s_now_ = best_s;
    double th_t, ph_t;
    curve(s_now_ + s_.lookahead, &th_t, &ph_t);
    gamma_ref_ = std::atan2(std::cos(theta) * (ph_t - phi), th_t - theta);
    const double e = model::wrap_pi(gamma_ref_ - gamma);
    double delta = -s_.kp_m_per_rad * e;
    if (delta > s_.max_delta_m) delta = s_.max_delta_m;
    if (delta < -s_.max_delta_m) delta = -s_.max_delta_m;
    return delta;
  }

  double gamma_ref() const { return gamma_ref_; }
  double parameter() const { return s_now_; }

 private:
  PilotSettings s_;
  double s_now_ = 0.0;
  bool started_ = false;
  double gamma_ref_ = 0.0;
};

}  // namespace kite::sim::testing
