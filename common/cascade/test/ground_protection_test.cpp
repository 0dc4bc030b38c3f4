// Ground protection of the tracking core (tracking_core.hpp, CascadeSettings::min_elevation_rad),
// on its own: the prediction of the lowest elevation, and a kite that the heading command and a
// scripted disturbance steer towards the ground, flown on the control model (eq. 3a with the
// Smith predictor's K, t_d; eq. 3b for theta) with and without the rule.
#include "cascade/tracking_core.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace kite::cascade {
namespace {

constexpr std::uint64_t kTs = 10000000;  // [ns]
constexpr double kPi = 3.14159265358979323846;

TEST(GroundProtection, LowestElevationPrediction) {
  // Upwards or sideways now and after the dead time: no loss.
  EXPECT_DOUBLE_EQ(predicted_lowest_elevation(0.3, 0.0, 0.0, 0.2, 0.6, 1.0), 0.3);
  EXPECT_DOUBLE_EQ(predicted_lowest_elevation(0.3, 0.5 * kPi, 0.5 * kPi, 0.2, 0.6, 1.0), 0.3);
  EXPECT_DOUBLE_EQ(predicted_lowest_elevation(0.3, -1.2, 0.4, 0.2, 0.6, 1.0), 0.3);
  // Straight down: the dead time at full sink rate, then the quarter turn: (v/r)(t_d + 1/w).
  EXPECT_NEAR(predicted_lowest_elevation(0.5, kPi, kPi, 0.2, 0.6, 1.0), 0.5 - 0.2 * 1.6, 1e-12);
  // Turning down during the dead time: half of the sink over it, then the turn.
  EXPECT_NEAR(predicted_lowest_elevation(0.5, 0.5 * kPi, kPi, 0.2, 0.6, 1.0),
              0.5 - 0.2 * (0.3 + 1.0), 1e-12);
  // Symmetric in the sign of the heading, monotone in |gamma| beyond pi/2, in v/r and t_d.
  EXPECT_NEAR(predicted_lowest_elevation(0.5, 2.5, 2.5, 0.2, 0.6, 1.0),
              predicted_lowest_elevation(0.5, -2.5, -2.5, 0.2, 0.6, 1.0), 1e-15);
  double prev = 0.5;
  for (double g = 1.6; g <= kPi; g += 0.1) {
    const double l = predicted_lowest_elevation(0.5, g, g, 0.2, 0.6, 1.0);
    EXPECT_LT(l, prev) << g;
    prev = l;
  }
  EXPECT_LT(predicted_lowest_elevation(0.5, 2.5, 2.5, 0.3, 0.6, 1.0),
            predicted_lowest_elevation(0.5, 2.5, 2.5, 0.2, 0.6, 1.0));
  EXPECT_LT(predicted_lowest_elevation(0.5, 2.5, 2.5, 0.2, 0.9, 1.0),
            predicted_lowest_elevation(0.5, 2.5, 2.5, 0.2, 0.6, 1.0));
  EXPECT_LT(predicted_lowest_elevation(0.5, 2.5, 2.5, 0.2, 0.6, 0.5),
            predicted_lowest_elevation(0.5, 2.5, 2.5, 0.2, 0.6, 1.0));
}

// The control model as the plant, K = -2 rad/(s m), t_d = 0.6 s (SmithParams{}), v/r = 0.2
// rad/s, plus a scripted heading-rate disturbance `dist` [rad/s] (positive: towards the
// ground for a heading in (0, pi)).
struct Result {
  double min_theta = 1e9;
  double end_theta = 0.0;
  double end_gamma = 0.0;
  std::uint64_t protect_cycles = 0;
  bool crashed = false;
};

Result fly(double min_elevation, double cmd_gamma, double dist, int cycles) {
  tracking::SmithSettings ss;
  ss.delta_max = 1.0;
  ss.delta_rate_max = 3.0;
  CascadeSettings cs;
  cs.excitation_m = 0.0;
  cs.min_elevation_rad = min_elevation;
  TrackingCore core(ss, cs);
  const double v = 30.0, r = 150.0, K = -2.0, ts = 0.01;
  const int d = 60;
  // The azimuth is held at 0 (it plays no part in the rule; integrated, it would leave the
  // range of the state checks during the long sideways legs).
  double theta = 0.6, phi = 0.0, gamma = 1.0;
  std::vector<double> applied;
  Result res;
  for (int k = 0; k < cycles; ++k) {
    KiteStateMsg s;
    s.header.stamp_ns = static_cast<std::uint64_t>(k) * kTs;
    s.header.seq = static_cast<std::uint64_t>(k);
    s.theta = theta;
    s.phi = phi;
    s.r = r;
    s.gamma = gamma;
    s.v_theta_phi = v;
    s.status = kEstimateOk;
    HeadingCommandMsg c;
    c.header.stamp_ns = s.header.stamp_ns;
    c.valid = true;
    for (int i = 0; i < 30; ++i) c.plan.push_back(cmd_gamma);
    c.gamma_cmd = cmd_gamma;
    const auto& out = core.step(s.header.stamp_ns, &s, &c);
    applied.push_back(out.delta);
    const double u = k - d >= 0 ? applied[static_cast<std::size_t>(k - d)] : 0.0;
    const double vr = v / r;
    theta += ts * vr * std::cos(gamma);
    gamma = model::wrap_pi(gamma + ts * (K * u + dist * (gamma >= 0.0 ? 1.0 : -1.0)));
    res.min_theta = std::min(res.min_theta, theta);
    if (theta <= 0.0) {
      res.crashed = true;
      break;
    }
  }
  res.end_theta = theta;
  res.end_gamma = gamma;
  res.protect_cycles = core.counters().ground_protect;
  return res;
}

TEST(GroundProtection, KiteSteeredTowardsTheGroundRecoversAboveTheMinimum) {
  // The command points 2.6 rad from the zenith (downwards) and a disturbance of 0.3 rad/s
  // turns the kite further down: without the rule it flies into the ground.
  const Result off = fly(0.0, 2.6, 0.3, 3000);
  EXPECT_TRUE(off.crashed);
  EXPECT_EQ(off.protect_cycles, 0U);
  const Result on = fly(0.1, 2.6, 0.3, 3000);
  EXPECT_FALSE(on.crashed);
  EXPECT_GT(on.protect_cycles, 0U);
  // Lowest elevation above the stated minimum minus 0.05 rad (the prediction assumes half of
  // the steering authority against a disturbance of 15 % of it).
  EXPECT_GT(on.min_theta, 0.1 - 0.05);
  // It keeps defending: 30 s later the kite is still up.
  EXPECT_GT(on.end_theta, 0.1 - 0.05);
}

TEST(GroundProtection, NoEffectHighUp) {
  // Heading downwards but far above the minimum: the command is followed unchanged.
  tracking::SmithSettings ss;
  CascadeSettings cs;
  cs.excitation_m = 0.0;
  TrackingCore a(ss, cs);
  cs.min_elevation_rad = 0.0;
  TrackingCore b(ss, cs);
  KiteStateMsg s;
  s.theta = 1.0;
  s.r = 150.0;
  s.gamma = 3.0;
  s.v_theta_phi = 30.0;
  s.status = kEstimateOk;
  HeadingCommandMsg c;
  c.valid = true;
  for (int i = 0; i < 30; ++i) c.plan.push_back(2.8);
  for (int k = 0; k < 100; ++k) {
    s.header.stamp_ns = static_cast<std::uint64_t>(k) * kTs;
    s.header.seq = static_cast<std::uint64_t>(k);
    c.header.stamp_ns = s.header.stamp_ns;
    EXPECT_EQ(a.step(s.header.stamp_ns, &s, &c).delta, b.step(s.header.stamp_ns, &s, &c).delta);
  }
  EXPECT_EQ(a.counters().ground_protect, 0U);
}

}  // namespace
}  // namespace kite::cascade
