// Estimator and identifier against the physical plant of common/sim (not the control model):
// the test-local figure-eight pilot of the sim flies the kite on the true state; the
// estimator sees the noisy, quantised sensor samples, the identifier the commanded delta.
// The plant's effective K and t_d (truth, evaluation only) are the reference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "estimation/identifier.hpp"
#include "estimation/state_estimator.hpp"
#include "model/kinematics.hpp"
#include "sim/kite_plant.hpp"
#include "sim/test/figure_eight_pilot.hpp"

namespace kite::estimation {
namespace {

struct SimRun {
  double gamma_rms = 0, gamma_max = 0, v_rel_rms = 0;
  int n = 0;
  std::vector<ModelParameterEstimate> updates;
  std::vector<double> k_true, td_true;  // window means of the plant's effective values
  std::uint32_t attempts = 0;
};

SimRun fly_sim(double duration, bool winch, bool pilot_on_estimate = false) {
  sim::SimSettings s;
  s.winch.enabled = winch;
  EXPECT_EQ(s.validate(), "");
  sim::KitePlant plant(s);
  sim::testing::FigureEightPilot pilot;
  StateEstimator est;
  OnlineIdentifier id;
  SimRun out;
  double k_sum = 0, td_sum = 0;
  int k_n = 0;
  const int cycles = static_cast<int>(duration / 0.01);
  for (int k = 0; k < cycles; ++k) {
    const sim::Truth tr = plant.truth();
    if (tr.crashed) break;
    const sim::SensorSample ss = plant.sample();
    MeasurementSample m;
    m.stamp_ns = static_cast<std::uint64_t>(ss.stamp_ns);
    m.seq = ss.sequence;
    m.theta = ss.theta_rad;
    m.phi = ss.phi_rad;
    m.r = ss.r_m;
    const auto& e = est.update(m);
    // The pilot steers on the truth, or (as the real loop does) on the estimate, which puts
    // the estimation noise into the steering input through the feedback.
    const double delta = pilot_on_estimate && k > 100
                             ? pilot.command(e.theta, e.phi, e.gamma)
                             : pilot.command(tr.theta_rad, tr.phi_rad, tr.gamma_rad);
    plant.set_command(delta);
    const IdentifierSample is = make_identifier_sample(e, delta);
    k_sum += tr.K_eff;
    td_sum += tr.t_d_eff;
    ++k_n;
    if (id.update(is) == IdentifierEvent::kUpdated) {
      out.updates.push_back(id.parameters());
      out.k_true.push_back(k_sum / k_n);
      out.td_true.push_back(td_sum / k_n);
    }
    if (id.parameters().attempt_count != out.attempts) {
      out.attempts = id.parameters().attempt_count;
      k_sum = td_sum = 0;
      k_n = 0;
    }
    if (k * 0.01 > 3.0) {
      const double dg = model::wrap_pi(e.gamma - tr.gamma_rad);
      out.gamma_rms += dg * dg;
      out.gamma_max = std::max(out.gamma_max, std::abs(dg));
      out.v_rel_rms += std::pow((e.v_theta_phi - tr.v_theta_phi) / tr.v_theta_phi, 2);
      ++out.n;
    }
    plant.step(0.01);
  }
  out.gamma_rms = std::sqrt(out.gamma_rms / out.n);
  out.v_rel_rms = std::sqrt(out.v_rel_rms / out.n);
  return out;
}

void report_and_check(const SimRun& r, const char* name) {
  std::printf("  %s: heading rms %.4f max %.4f rad, v rel rms %.4f, %zu updates of %u attempts\n",
              name, r.gamma_rms, r.gamma_max, r.v_rel_rms, r.updates.size(), r.attempts);
  double ek = 0, etd = 0;
  for (std::size_t i = 0; i < r.updates.size(); ++i) {
    const auto& u = r.updates[i];
    ek += std::pow((u.p.K - r.k_true[i]) / r.k_true[i], 2);
    etd += std::pow((u.p.t_d - r.td_true[i]) / r.td_true[i], 2);
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, r.updates.size()));
  if (!r.updates.empty()) {
    const auto& u = r.updates.back();
    std::printf(
        "  last: K %.3f (plant %.3f) t_d %.3f (plant %.3f) v %.1f r %.1f R2 %.3f"
        " sharpness %.3f; rel rms error K %.3f t_d %.3f\n",
        u.p.K, r.k_true.back(), u.p.t_d, r.td_true.back(), u.p.v, u.p.r, u.last.r2,
        u.last.sharpness, std::sqrt(ek / n), std::sqrt(etd / n));
  }
  EXPECT_LT(r.gamma_rms, 0.05);
  EXPECT_LT(r.v_rel_rms, 0.05);
  EXPECT_GE(r.updates.size(), 8U);
  EXPECT_LT(std::sqrt(ek / n), 0.10);
  // The plant's t_d_eff is dead time + lag time constant, a quasi-static approximation of
  // its actuator (and it ignores the point mass's own response): the identified delay, which
  // is what the loop sees, sits 7-11 % above it on this plant.
  EXPECT_LT(std::sqrt(etd / n), 0.20);
}

TEST(SimFlight, ConstantLineLength) { report_and_check(fly_sim(60.0, false), "constant r"); }

TEST(SimFlight, ReelOut) { report_and_check(fly_sim(60.0, true), "reel-out"); }

TEST(SimFlight, ClosedLoopOnTheEstimate) {
  report_and_check(fly_sim(60.0, false, true), "pilot on estimate");
}

}  // namespace
}  // namespace kite::estimation
