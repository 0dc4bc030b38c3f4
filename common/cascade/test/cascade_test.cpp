// Unit tests of the cascade cores: the stamp-driven fallbacks of the tracking core, the
// planner's limits and path, the guidance core's start-up behaviour.
#include "cascade/guidance_core.hpp"
#include "cascade/planner_core.hpp"
#include "cascade/tracking_core.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace kite::cascade {
namespace {

constexpr std::uint64_t kMs = 1000000;

KiteStateMsg state_at(std::uint64_t stamp_ns, double gamma) {
  KiteStateMsg s;
  s.header.stamp_ns = stamp_ns;
  s.theta = 0.5;
  s.phi = 0.0;
  s.r = 150.0;
  s.gamma = gamma;
  s.v_theta_phi = 30.0;
  s.status = kEstimateOk;
  return s;
}

HeadingCommandMsg command_at(std::uint64_t stamp_ns, double first, double step) {
  HeadingCommandMsg c;
  c.header.stamp_ns = stamp_ns;
  c.valid = true;
  for (int i = 0; i < 30; ++i) c.plan.push_back(first + step * i);
  c.gamma_cmd = first;
  return c;
}

TEST(TrackingCore, NoStateIsFaultWithNeutralSteering) {
  TrackingCore t(tracking::SmithSettings{}, CascadeSettings{});
  const auto& out = t.step(10 * kMs, nullptr, nullptr);
  EXPECT_EQ(out.mode, kSteeringFault);
  EXPECT_EQ(out.delta, 0.0);
}

TEST(TrackingCore, StaleStateIsBridgedThenFault) {
  CascadeSettings cs;
  TrackingCore t(tracking::SmithSettings{}, cs);
  const KiteStateMsg s = state_at(100 * kMs, 0.0);
  const HeadingCommandMsg c = command_at(100 * kMs, 0.3, 0.0);
  EXPECT_EQ(t.step(100 * kMs, &s, &c).mode, kSteeringNormal);
  EXPECT_NE(t.output().delta, 0.0);
  // One missing state sample (the next step is 20 ms after the state) is bridged by
  // prediction, not a fault; the steering goes on.
  const HeadingCommandMsg c2 = command_at(120 * kMs, 0.3, 0.0);  // guidance on another path
  EXPECT_EQ(t.step(120 * kMs, &s, &c2).mode, kSteeringNormal);
  EXPECT_NE(t.output().delta, 0.0);
  EXPECT_EQ(t.counters().bridged, 1U);
  // Only a sustained outage is the safe mode (no rate bound in SmithSettings{}: neutral).
  const auto fault_at = 100 * kMs + static_cast<std::uint64_t>(cs.state_fault_s * 1e9) + 10 * kMs;
  EXPECT_EQ(t.step(fault_at, &s, &c).mode, kSteeringFault);
  EXPECT_EQ(t.output().delta, 0.0);
}

TEST(TrackingCore, ConvergingStateIsStartingNotFault) {
  TrackingCore t(tracking::SmithSettings{}, CascadeSettings{});
  KiteStateMsg s = state_at(100 * kMs, 0.0);
  s.status = kEstimateInitializing;
  const HeadingCommandMsg c = command_at(100 * kMs, 0.3, 0.0);
  const auto& out = t.step(100 * kMs, &s, &c);
  EXPECT_EQ(out.mode, kSteeringStarting);
  EXPECT_EQ(out.delta, 0.0);  // neutral until the estimate is usable
  EXPECT_EQ(out.header.stamp_ns, s.header.stamp_ns);
  // A converging state that falls silent is a fault like any other.
  EXPECT_EQ(t.step(120 * kMs, &s, &c).mode, kSteeringFault);
  // Invalid is a fault, not a start-up.
  s.status = kEstimateInvalid;
  EXPECT_EQ(t.step(100 * kMs, &s, &c).mode, kSteeringFault);
  // Converged: normal steering.
  s.status = kEstimateOk;
  EXPECT_EQ(t.step(100 * kMs, &s, &c).mode, kSteeringNormal);
  EXPECT_NE(t.output().delta, 0.0);
}

TEST(TrackingCore, FollowsPlanThenTurnsToZenith) {
  CascadeSettings cs;
  TrackingCore t(tracking::SmithSettings{}, cs);
  const HeadingCommandMsg c = command_at(0, 1.0, 0.01);
  // Normal: the plan sample of the current stamp (the loop does not wait for guidance).
  KiteStateMsg s = state_at(10 * kMs, 1.0);
  EXPECT_EQ(t.step(10 * kMs, &s, &c).mode, kSteeringNormal);
  EXPECT_DOUBLE_EQ(t.output().gamma_cmd, 1.01);
  // Guidance silent: the plan sample by sample, mode FALLBACK.
  for (int k = 2; k < 30; ++k) {
    s = state_at(static_cast<std::uint64_t>(k) * 10 * kMs, 1.0);
    const auto& out = t.step(s.header.stamp_ns, &s, &c);
    EXPECT_EQ(out.mode, kSteeringFallback) << k;
    EXPECT_NEAR(out.gamma_cmd, 1.0 + 0.01 * k, 1e-12) << k;
  }
  // After the plan: towards gamma = 0 at safe_heading_rate, then held.
  double prev = t.output().gamma_cmd;
  for (int k = 30; k < 400; ++k) {
    s = state_at(static_cast<std::uint64_t>(k) * 10 * kMs, 1.0);
    const auto& out = t.step(s.header.stamp_ns, &s, &c);
    EXPECT_EQ(out.mode, kSteeringFallback);
    EXPECT_LE(std::fabs(out.gamma_cmd - prev), cs.safe_heading_rate * cs.ts + 1e-12);
    prev = out.gamma_cmd;
  }
  EXPECT_NEAR(prev, 0.0, 1e-12);
  // Guidance back: normal at once.
  const HeadingCommandMsg c2 = command_at(400 * 10 * kMs, 0.2, 0.0);
  s = state_at(400 * 10 * kMs, 0.2);
  EXPECT_EQ(t.step(s.header.stamp_ns, &s, &c2).mode, kSteeringNormal);
}

TEST(PlannerCore, LimitsAndPathFromParameters) {
  planner::PlannerSettings ps;
  robust::RobustSettings rs;
  PlannerCore p(ps, rs, robust::GridSettings{}, CascadeSettings{});
  ModelParametersMsg m;
  m.params = model::ModelParams{-2.36, 0.6, 32.0, 150.0};
  const auto& out = p.step(m);
  ASSERT_TRUE(out.limits_updated) << out.error;
  ASSERT_TRUE(out.path_updated) << out.error;
  EXPECT_LT(out.limits.c0, 0.0);  // same sign as K
  EXPECT_GT(out.limits.robust_stability_margin, 0.0);
  EXPECT_GT(out.limits.robust_performance_margin, 0.0);
  EXPECT_GT(out.limits.l_r, 0.2);
  EXPECT_EQ(out.path.path_id, 1U);
  EXPECT_GT(out.path.path.size(), 100);
  const auto& again = p.step(m);
  EXPECT_EQ(again.path.path_id, 2U);
}

TEST(GuidanceCore, HoldsUntilPathAndStateThenSolves) {
  GuidanceCore g;
  ASSERT_EQ(g.configure(mpc::MpcSettings{}, CascadeSettings{}), "");
  KiteStateMsg s = state_at(0, 0.0);
  EXPECT_FALSE(g.step(s).valid);
  PlannerCore p(planner::PlannerSettings{}, robust::RobustSettings{}, robust::GridSettings{},
                CascadeSettings{});
  ModelParametersMsg m;
  m.params = model::ModelParams{-2.36, 0.6, 32.0, 150.0};
  const auto& po = p.step(m);
  ASSERT_TRUE(po.path_updated);
  ASSERT_EQ(g.set_params(m), "");
  ASSERT_EQ(g.set_limits(po.limits), "");
  ASSERT_EQ(g.set_path(po.path), "");
  s = state_at(10 * kMs, 0.0);
  const auto& out = g.step(s);
  EXPECT_TRUE(out.valid);
  EXPECT_EQ(out.solver.status, kSolverOptimal);
  EXPECT_EQ(out.plan.size(), 30);
  EXPECT_LE(std::fabs(out.gamma_cmd), 2.5);
}

}  // namespace
}  // namespace kite::cascade
