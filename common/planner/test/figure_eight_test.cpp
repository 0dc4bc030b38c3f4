#include "planner/figure_eight.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace kite::planner {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNoRateLimit = std::numeric_limits<double>::infinity();

model::ModelParams params() { return model::ModelParams{}; }  // v = 25 m/s, r = 150 m

TEST(Planner, ClosesUnderFdAfterOnePeriod) {
  const PlanResult r = plan(PlannerSettings{}, params(), 1.0);
  ASSERT_TRUE(r.ok) << r.error;
  const ReferencePath& path = r.path;
  const int n = path.size();
  ASSERT_EQ(n % 2, 0);
  EXPECT_NEAR(path.omega * n * path.ts, 2.0 * kPi, 1e-12);
  // Every step is the recursion itself (bit for bit), and the wrap closes.
  for (int i = 0; i + 1 < n; ++i) {
    const model::Vec2 next = model::f_d(path.xi[i], path.gamma[i], path.params, path.ts);
    ASSERT_EQ(next(0), path.xi[i + 1](0)) << i;
    ASSERT_EQ(next(1), path.xi[i + 1](1)) << i;
  }
  const model::Vec2 wrap = model::f_d(path.xi[n - 1], path.gamma[n - 1], path.params, path.ts);
  EXPECT_LT((wrap - path.xi[0]).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(r.closure_error, 1e-12);  // achieved: rounding only
}

TEST(Planner, PeriodicOverManyCycles) {
  const PlanResult r = plan(PlannerSettings{}, params(), kNoRateLimit);
  ASSERT_TRUE(r.ok) << r.error;
  const ReferencePath& path = r.path;
  model::Vec2 xi = path.xi[0];
  for (int k = 0; k < 5 * path.size(); ++k) {
    xi = model::f_d(xi, path.gamma[path.wrap(k)], path.params, path.ts);
    if (path.wrap(k + 1) == 0) {
      EXPECT_LT((xi - path.xi[0]).cwiseAbs().maxCoeff(), 1e-9) << k;
    }
  }
}

TEST(Planner, SymmetricLobesAndCrossingAtCentre) {
  PlannerSettings s;
  s.theta_c = 0.5;
  s.phi_c = 0.1;
  const PlanResult r = plan(s, params(), kNoRateLimit);
  ASSERT_TRUE(r.ok) << r.error;
  const ReferencePath& path = r.path;
  const int n = path.size();
  double right = -1e9, left = 1e9;
  for (int i = 0; i < n / 2; ++i) {
    const model::Vec2& a = path.xi[i];
    const model::Vec2& b = path.xi[i + n / 2];
    EXPECT_NEAR(a(0), b(0), 1e-12) << i;                         // same elevation
    EXPECT_NEAR(a(1) - s.phi_c, -(b(1) - s.phi_c), 1e-12) << i;  // mirrored azimuth
    EXPECT_DOUBLE_EQ(path.gamma[i], -path.gamma[i + n / 2]);
    right = std::max(right, a(1));
    left = std::min(left, b(1));
  }
  EXPECT_NEAR(right - s.phi_c, s.phi_c - left, 1e-12);
  EXPECT_GT(right - s.phi_c, 0.05);  // a real figure, not a line
  EXPECT_NEAR(r.theta_cross, s.theta_c, 1e-12);
  // Down in the middle, up at the sides.
  EXPECT_GT(path.gamma[0], kPi / 2);
  EXPECT_NEAR(path.gamma[n / 4], 0.0, 1e-9);
  EXPECT_LT(path.gamma[n / 2], -kPi / 2);
}

TEST(Planner, AmplitudeIsFirstZeroOfBesselJ0) {
  PlannerSettings s;
  s.omega = 0.1;          // many points: the discrete mean is close to the integral
  s.max_points = 200000;  // more than one DDS message holds (kMaxMessagePoints)
  model::ModelParams p = params();
  p.r = 1000.0;  // keeps the slow figure small
  const PlanResult r = plan(s, p, kNoRateLimit);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_NEAR(r.amplitude, 2.404825557695773, 1e-6);
}

TEST(Planner, BoundsRespected) {
  for (double b3 : {-0.3, -0.15, 0.0, 0.02}) {
    PlannerSettings s;
    s.harmonic3 = b3;
    s.omega = 0.23;
    s.theta_c = 0.55;
    const double l_r = 1.0;
    const PlanResult r = plan(s, params(), l_r);
    ASSERT_TRUE(r.ok) << "b3 " << b3 << ": " << r.error;
    EXPECT_LT(r.closure_error, 1e-9);
    const ReferencePath& path = r.path;
    for (int i = 0; i < path.size(); ++i) {
      EXPECT_LE(std::abs(path.gamma[i]), s.l_m);
      EXPECT_LE(std::abs(path.gamma[path.wrap(i + 1)] - path.gamma[i]) / s.ts, l_r);
      EXPECT_GE(path.xi[i](0), s.theta_min);
      EXPECT_LE(path.xi[i](0), s.theta_max);
      EXPECT_GE(path.xi[i](1), s.phi_min);
      EXPECT_LE(path.xi[i](1), s.phi_max);
    }
  }
}

TEST(Planner, RefusesTooFastForRateBound) {
  PlannerSettings s;
  s.omega = 1.0;
  const PlanResult r = plan(s, params(), 0.89);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("cannot be flown"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("largest flyable omega*"), std::string::npos) << r.error;
  EXPECT_TRUE(r.path.xi.empty());
}

TEST(Planner, RefusesPathLeavingBounds) {
  PlannerSettings s;
  s.omega = 0.05;  // a huge figure
  s.max_points = 200000;
  const PlanResult r = plan(s, params(), kNoRateLimit);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.error.find("bounds") != std::string::npos ||
              r.error.find("zenith") != std::string::npos)
      << r.error;
}

TEST(Planner, RefusesUnclosableAndBadSettings) {
  PlannerSettings s;
  s.l_m = 2.3;  // below the J0 zero: the kite cannot lose the height it gains
  PlanResult r = plan(s, params(), kNoRateLimit);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("cannot close"), std::string::npos) << r.error;
  s = PlannerSettings{};
  s.ts = -0.01;
  r = plan(s, params(), kNoRateLimit);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("ts"), std::string::npos) << r.error;
  model::ModelParams p = params();
  p.v = std::nan("");
  r = plan(PlannerSettings{}, p, kNoRateLimit);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("params.v"), std::string::npos) << r.error;
  r = plan(PlannerSettings{}, params(), 0.0);
  EXPECT_NE(r.error.find("l_r"), std::string::npos) << r.error;
}

TEST(Planner, LargestOmegaIsTightForRateBound) {
  PlannerSettings s;
  s.theta_c = 0.6;  // room for the larger figure of l_r = 0.5
  for (double l_r : {0.5, 0.89, 1.5}) {
    const OmegaChoice c = largest_omega(s, params(), l_r);
    ASSERT_TRUE(c.ok) << c.error;
    PlannerSettings t = s;
    t.omega = c.omega;
    const PlanResult r = plan(t, params(), l_r);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.path.size(), c.points);
    EXPECT_LE(r.rate_peak, l_r);
    t.omega = 2.0 * kPi / ((c.points - 2) * s.ts);  // next faster cycle
    const PlanResult faster = plan(t, params(), kNoRateLimit);
    ASSERT_TRUE(faster.ok) << faster.error;
    EXPECT_GT(faster.rate_peak, l_r);
    // The continuous-time estimate A omega = l_r.
    EXPECT_NEAR(c.omega * r.amplitude, l_r, 0.01 * l_r);
  }
  PlannerSettings fast;
  fast.omega = 5.0;
  const PlanResult a = plan_adaptive(fast, params(), 0.89);
  ASSERT_TRUE(a.ok) << a.error;
  EXPECT_LE(a.rate_peak, 0.89);
}

TEST(Planner, OmegaForWidth) {
  const OmegaChoice c = omega_for_width(PlannerSettings{}, params(), 0.6);
  ASSERT_TRUE(c.ok) << c.error;
  PlannerSettings s;
  s.omega = c.omega;
  const PlanResult r = plan(s, params(), kNoRateLimit);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_NEAR(r.width, 0.6, 0.01);
}

}  // namespace
}  // namespace kite::planner
