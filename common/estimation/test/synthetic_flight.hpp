// Test-only generator of figure-of-eight flights from the control model, eq. (3):
// gamma_dot = K delta(t - t_d), theta_dot = v/r cos(gamma), phi_dot = v/(r cos theta) sin(gamma),
// integrated at 1 ms with the steering input held over each 10 ms sample, then sampled at
// 100 Hz with Gaussian noise and encoder quantisation.
//
// The steering is open loop: delta_k makes gamma follow gamma_des(t) = A cos(omega t) exactly at
// the sample instants (plus an optional third-harmonic perturbation for richer excitation). With
// the speed modulation v = v0 (1 - a_v cos(gamma)) (faster when diving), A is chosen so that
// the mean elevation rate over a cycle is zero, so the figure-of-eight closes.
// Without a straight phase the flight starts at a centre crossing (phi = 0, heading A, diving
// towards +phi); centre crossings then repeat at omega t = k pi.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "estimation/state_estimator.hpp"
#include "model/kinematics.hpp"

namespace kite::estimation::test {

struct FlightConfig {
  double K = -2.0;              // [rad/(s m)]
  double t_d = 0.5;             // [s], multiple of 1 ms
  double v0 = 25.0;             // [m/s]
  double a_v = 0.2;             // [-] speed modulation with heading
  double r0 = 150.0;            // [m]
  double r_dot = 0.0;           // [m/s] reel-out speed
  double period = 8.0;          // [s] figure-of-eight cycle
  double theta0 = 0.5;          // [rad] elevation at t = 0
  double perturb = 0.1;         // [rad] amplitude of a third-harmonic heading perturbation
  double duration = 60.0;       // [s]
  double straight_until = 0.0;  // [s] delta = 0 (straight flight) before this time
  double turn_bias = 0.0;       // [rad/s] gamma_dot = K delta(t - t_d) + turn_bias (trim, gravity)
  // delta = hold_delta over [hold_from, hold_to) (a steering held during an outage).
  double hold_from = -1.0, hold_to = -1.0, hold_delta = 0.0;
  // Low-speed dip: v scaled down to slow_factor around [slow_from, slow_to] (sin^2 shape).
  double slow_from = -1.0, slow_to = -1.0, slow_factor = 0.02;
  // Sensor model.
  double sigma_angle = 0.002;               // [rad] Gaussian noise on theta, phi
  double quant_angle = 0.1 * M_PI / 180.0;  // [rad] encoder step (0.1 deg)
  double sigma_r = 0.05;                    // [m]
  double quant_r = 0.01;                    // [m]
  std::uint64_t seed = 1;
};

struct FlightSample {
  MeasurementSample m;                                 // noisy measurement, stamp k * 10 ms, seq k
  double theta, phi, r, theta_dot, phi_dot, gamma, v;  // truth at the stamp
  double delta;  // [m] steering applied from this stamp until the next one
};

inline double mean_theta_rate(double a, double a_v) {
  double s = 0.0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double g = a * std::cos(2.0 * M_PI * (i + 0.5) / n);
    s += std::cos(g) * (1.0 - a_v * std::cos(g));
  }
  return s / n;
}

inline std::vector<FlightSample> generate_flight(const FlightConfig& c) {
  // Amplitude A that closes the elevation over one cycle (bisection; decreasing in A here).
  double lo = 1.2, hi = 2.6;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mean_theta_rate(mid, c.a_v) > 0.0 ? lo : hi) = mid;
  }
  const double amp = 0.5 * (lo + hi);
  const double omega = 2.0 * M_PI / c.period;
  const double ts = 0.01;
  const int sub = 10;  // 1 ms integration steps per sample
  const double h = ts / sub;
  const long td_ms = std::lround(c.t_d * 1000.0);
  auto gamma_des = [&](double t) { return amp * std::cos(omega * t); };
  auto delta_at = [&](long k) {  // steering held over [k ts, (k+1) ts)
    const double t = k * ts;
    if (c.straight_until > 0.0 && t < c.straight_until) return 0.0;
    if (t >= c.hold_from && t < c.hold_to) return c.hold_delta;
    const double dg = gamma_des(t + c.t_d + ts) - gamma_des(t + c.t_d);
    return (dg - c.turn_bias * ts +
            c.perturb * 3.0 * omega * ts * std::cos(3.0 * omega * t + 0.7)) /
           (c.K * ts);
  };
  auto speed = [&](double t, double g) {
    double s = 1.0;
    if (t > c.slow_from && t < c.slow_to) {
      const double x = std::sin(M_PI * (t - c.slow_from) / (c.slow_to - c.slow_from));
      s = 1.0 - (1.0 - c.slow_factor) * x * x;
    }
    return c.v0 * (1.0 - c.a_v * std::cos(g)) * s;
  };
  std::mt19937_64 rng(c.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto quant = [](double v, double q) { return q > 0.0 ? q * std::round(v / q) : v; };

  const long n = std::lround(c.duration / ts);
  std::vector<FlightSample> out;
  out.reserve(static_cast<std::size_t>(n));
  double theta = c.theta0, phi = 0.0;
  // Steering starts at straight_until (delta = 0 before); its first effect shows t_d later,
  // from the heading gamma_des(straight_until + t_d) the kite flew straight with until then.
  double gamma =
      c.straight_until > 0.0 ? model::wrap_pi(gamma_des(c.straight_until + c.t_d)) : gamma_des(0.0);
  for (long k = 0; k < n; ++k) {
    const double t = k * ts;
    const double r = c.r0 + c.r_dot * t;
    const double v = speed(t, gamma);
    FlightSample s{};
    s.theta = theta;
    s.phi = phi;
    s.r = r;
    s.gamma = gamma;
    s.v = v;
    s.theta_dot = v / r * std::cos(gamma);
    s.phi_dot = v / (r * std::cos(theta)) * std::sin(gamma);
    s.delta = delta_at(k);
    s.m.stamp_ns = static_cast<std::uint64_t>(k) * 10'000'000ULL;
    s.m.seq = static_cast<std::uint64_t>(k);
    s.m.theta = quant(theta + c.sigma_angle * n01(rng), c.quant_angle);
    s.m.phi = quant(phi + c.sigma_angle * n01(rng), c.quant_angle);
    s.m.r = quant(r + c.sigma_r * n01(rng), c.quant_r);
    out.push_back(s);
    for (int j = 0; j < sub; ++j) {
      const long t_ms = k * sub + j;
      const long kd = static_cast<long>(std::floor(static_cast<double>(t_ms - td_ms) / sub));
      const double gdot = c.K * delta_at(kd) + c.turn_bias;
      const double tj = t_ms * 1e-3;
      // Midpoint rule for (theta, phi); gamma is exactly linear over the 1 ms step.
      const double gm = gamma + 0.5 * h * gdot;
      const double rm = c.r0 + c.r_dot * (tj + 0.5 * h);
      const double vm = speed(tj + 0.5 * h, gm);
      const double thm = theta + 0.5 * h * vm / rm * std::cos(gamma);
      theta += h * vm / rm * std::cos(gm);
      phi += h * vm / (rm * std::cos(thm)) * std::sin(gm);
      gamma = model::wrap_pi(gamma + h * gdot);
    }
  }
  return out;
}

}  // namespace kite::estimation::test
