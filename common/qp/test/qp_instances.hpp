// Random instances of the MPC QP (paper eq. 10) at the kite's size and scale, for the
// solver tests (common/qp/test) and benchmarks (bench/qp, bench/guidance).
//
// A kite instance linearises the control model (3b, 3c) with forward Euler (the same
// formulas as common/model, written out here so the generator has no dependency) along a
// sinusoidal heading reference gamma*(t) = a sin(w t + p0), with the paper's weights
// (section 4): Q = diag(1, 2), Q_H = 5 Q, R = 5e-3, S = 1e5 Q, S_H = 1e5 Q_H, input bounds
// |gamma| <= l_m = 2.5 and rate bounds |dgamma| <= l_r Ts, Ts = 0.01 s. States [rad]
// (theta, phi) deviation, input [rad] heading deviation. Header-only; all randomness
// comes from the generator passed in.
#pragma once

#include "qp/ltv_qp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace kite::qp::testing {

enum class InstanceKind {
  kKite,           // realistic: reference along a figure-of-eight-like heading profile
  kTightInputs,    // l_m just above max |gamma*|, large initial deviation: many input bounds
  kTightRates,     // small l_r, large deviation: many rate bounds active
  kViolatedSoft,   // state box that the initial deviation violates: positive slacks
  kPartialBounds,  // random sides switched off (+-inf), random generic dynamics
  kGeneric,        // A = I + small random coupling, B ~ 0.01, random weights and bounds
};

inline const char* to_string(InstanceKind k) {
  switch (k) {
    case InstanceKind::kKite:
      return "kite";
    case InstanceKind::kTightInputs:
      return "tight_inputs";
    case InstanceKind::kTightRates:
      return "tight_rates";
    case InstanceKind::kViolatedSoft:
      return "violated_soft";
    case InstanceKind::kPartialBounds:
      return "partial_bounds";
    case InstanceKind::kGeneric:
      return "generic";
  }
  return "?";
}

// Fills a kite-like LtvQp<2,1> with horizon H. Deterministic for a given rng state.
template <typename Rng>
LtvQp<2, 1> make_kite_instance(Rng& rng, InstanceKind kind, int H = 30) {
  using Qp = LtvQp<2, 1>;
  using V2 = Qp::VecX;
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  auto uni = [&](double a, double b) { return a + (b - a) * U(rng); };
  constexpr double kInfD = std::numeric_limits<double>::infinity();

  Qp qp(H);
  const double ts = 0.01;
  const double v = uni(20.0, 35.0);    // [m/s]
  const double r = uni(100.0, 220.0);  // [m]
  const double w = v / r;              // [rad/s]
  double lm = 2.5;
  double lr = uni(0.6, 1.5);         // [1/s]
  const double amp = uni(1.2, 2.4);  // [rad] heading amplitude of the reference
  const double om = uni(0.3, 1.2);   // [rad/s] reference heading frequency
  const double p0 = uni(-M_PI, M_PI);
  double sx = 0.05;  // [rad] initial deviation scale
  if (kind == InstanceKind::kTightInputs) {
    lm = amp + uni(0.0, 0.1);
    sx = 0.3;
  }
  if (kind == InstanceKind::kTightRates) {
    lr = uni(0.1, 0.5);
    sx = 0.3;
  }
  auto gstar = [&](int i) { return amp * std::sin(om * ts * i + p0); };

  // Reference states along f_d from a start point; deviations from them are the states.
  V2 xi(uni(0.3, 0.7), uni(-0.4, 0.4));
  for (int i = 0; i <= H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double g = gstar(i);
    const double c = std::cos(xi(0));
    qp.A[k] = Qp::MatA::Identity();
    qp.A[k](1, 0) = ts * w * std::sin(g) * std::sin(xi(0)) / (c * c);
    qp.B[k] = V2(-ts * w * std::sin(g), ts * w * std::cos(g) / c);
    qp.c[k].setZero();
    qp.Q[k] = i < H ? V2(1.0, 2.0) : V2(5.0, 10.0);
    qp.S[k] = 1e5 * qp.Q[k];
    qp.R[k] << 5e-3;
    qp.umin[k] << -lm - g;
    qp.umax[k] << lm - g;
    qp.dumin[k] << -lr * ts - (g - gstar(i - 1));
    qp.dumax[k] << lr * ts - (g - gstar(i - 1));
    // Flight envelope: elevation in [0.1, 1.3] rad, azimuth within +-0.9 rad.
    double th_lo = 0.1, th_hi = 1.3, ph = 0.9;
    if (kind == InstanceKind::kViolatedSoft) {
      th_lo = xi(0) - uni(0.0, 0.05);
      th_hi = xi(0) + uni(0.0, 0.05);
      ph = std::abs(xi(1)) + uni(0.0, 0.05);
    }
    qp.xmin[k] = V2(th_lo - xi(0), -ph - xi(1));
    qp.xmax[k] = V2(th_hi - xi(0), ph - xi(1));
    xi += ts * w * V2(std::cos(g), std::sin(g) / c);
  }
  qp.x0 = sx * V2(N(rng), N(rng));
  if (kind == InstanceKind::kViolatedSoft) qp.x0 += V2(0.1 * (U(rng) < 0.5 ? -1 : 1), 0.1 * N(rng));
  // Keep the previous command gamma_cmd_{-1} = u_prev + gamma*_{-1} within +-l_m so that
  // the hard bounds are feasible (holding the command constant is then admissible).
  const double gprev = gstar(-1);
  qp.u_prev << std::max(-lm - gprev, std::min(lm - gprev, 0.02 * N(rng)));

  if (kind == InstanceKind::kGeneric || kind == InstanceKind::kPartialBounds) {
    // Generic near-identity dynamics and random weights/bounds of the same scale. The
    // input box always contains c0 and the rate box 0, so u = c0 is admissible.
    const double c0 = 0.3 * N(rng);
    for (int i = 0; i <= H; ++i) {
      const auto k = static_cast<std::size_t>(i);
      qp.A[k] = Qp::MatA::Identity();
      qp.A[k](0, 1) = 0.02 * N(rng);
      qp.A[k](1, 0) = 0.02 * N(rng);
      qp.A[k](0, 0) += 0.005 * N(rng);
      qp.A[k](1, 1) += 0.005 * N(rng);
      qp.B[k] = 0.01 * V2(N(rng), N(rng));
      qp.c[k] = 1e-3 * V2(N(rng), N(rng));
      qp.Q[k] = V2(uni(0.1, 3.0), uni(0.1, 3.0));
      qp.q[k] = 0.1 * V2(N(rng), N(rng));
      qp.R[k] << uni(1e-3, 1e-1);
      qp.r[k] << 1e-3 * N(rng);
      qp.S[k] = V2(uni(1e2, 1e6), uni(1e2, 1e6));
      qp.s[k] = V2(uni(0.0, 10.0), uni(0.0, 10.0));
      qp.umin[k] << c0 - uni(0.05, 1.0);
      qp.umax[k] << c0 + uni(0.05, 1.0);
      const double d0 = 0.005 * N(rng);
      qp.dumin[k] << d0 - std::abs(d0) - uni(0.001, 0.05);
      qp.dumax[k] << d0 + std::abs(d0) + uni(0.001, 0.05);
      qp.xmin[k] = V2(-uni(0.0, 0.3), -uni(0.0, 0.3));
      qp.xmax[k] = V2(uni(0.0, 0.3), uni(0.0, 0.3));
      if (kind == InstanceKind::kPartialBounds) {
        auto off = [&](double& b, double sign) {
          if (U(rng) < 0.4) b = U(rng) < 0.5 ? sign * kInfD : sign * Qp::kInf;
        };
        off(qp.umin[k][0], -1);
        off(qp.umax[k][0], 1);
        off(qp.dumin[k][0], -1);
        off(qp.dumax[k][0], 1);
        off(qp.xmin[k][0], -1);
        off(qp.xmax[k][0], 1);
        off(qp.xmin[k][1], -1);
        off(qp.xmax[k][1], 1);
      }
    }
    qp.x0 = 0.2 * V2(N(rng), N(rng));
    qp.u_prev << c0 + uni(-0.04, 0.04);
  }
  return qp;
}

// Shifts a kite instance by one step in place (the next MPC cycle along the same
// reference, for warm-start measurements): stage data moves one stage earlier, the
// last stage repeats, x0 becomes x1_next (caller-provided).
template <int NX, int NU>
void shift_instance(LtvQp<NX, NU>* qp) {
  const int H = qp->H;
  for (int i = 0; i < H; ++i) {
    const auto k = static_cast<std::size_t>(i);
    qp->A[k] = qp->A[k + 1];
    qp->B[k] = qp->B[k + 1];
    qp->c[k] = qp->c[k + 1];
    qp->umin[k] = qp->umin[k + 1];
    qp->umax[k] = qp->umax[k + 1];
    qp->dumin[k] = qp->dumin[k + 1];
    qp->dumax[k] = qp->dumax[k + 1];
    qp->xmin[k] = qp->xmin[k + 1];
    qp->xmax[k] = qp->xmax[k + 1];
  }
}

}  // namespace kite::qp::testing
