// Input trust of the cores (issue 13 item 4, DESIGN rule 8): for each reader of the estimator,
// planner and guidance cores, a burst of future-stamped, NaN and out-of-range samples is
// rejected and counted by reason, and the stream recovers on the first good sample.
#include "cascade/estimator_core.hpp"
#include "cascade/guidance_core.hpp"
#include "cascade/planner_core.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace kite::cascade {
namespace {

constexpr std::uint64_t kMs = 1'000'000ULL;
constexpr std::uint64_t kS = 1'000'000'000ULL;
constexpr std::uint64_t kFuture = 1'000'000ULL * kS;  // 10^6 s ahead
const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t rx(std::uint64_t k) { return 7 * kS + k * 10 * kMs; }  // receiver's clock

MeasurementMsg meas(std::uint64_t k) {
  MeasurementMsg m;
  m.header.stamp_ns = 100 * kS + k * 10 * kMs;
  m.header.seq = k;
  const double t = static_cast<double>(k) * 0.01;
  m.theta = 0.5 + 0.1 * std::sin(0.8 * t);
  m.phi = 0.4 * std::sin(0.4 * t);
  m.r = 150.0;
  return m;
}

TEST(InputTrust, EstimatorMeasurementBurstsAndRecovery) {
  EstimatorCore core(estimation::EstimatorSettings{}, estimation::IdentifierSettings{},
                     CascadeSettings{});
  std::uint64_t k = 0;
  for (; k < 300; ++k) ASSERT_TRUE(core.step(meas(k), 0.0, rx(k)).state_published);
  const auto before = core.output().state;
  // Ten samples 10^6 s ahead (the flight of issue 13), then NaN, then out of range.
  for (int i = 0; i < 10; ++i, ++k) {
    MeasurementMsg m = meas(k);
    m.header.stamp_ns += kFuture;
    EXPECT_FALSE(core.step(m, 0.0, rx(k)).state_published);
  }
  for (int i = 0; i < 10; ++i, ++k) {
    MeasurementMsg m = meas(k);
    m.theta = kNaN;
    EXPECT_FALSE(core.step(m, 0.0, rx(k)).state_published);
  }
  for (int i = 0; i < 10; ++i, ++k) {
    MeasurementMsg m = meas(k);
    m.phi = 3.0;
    EXPECT_FALSE(core.step(m, 0.0, rx(k)).state_published);
  }
  EXPECT_EQ(core.output().state.header.stamp_ns, before.header.stamp_ns);
  // The first good sample is accepted and continues the filter (no restart).
  const auto& out = core.step(meas(k), 0.0, rx(k));
  EXPECT_TRUE(out.state_published);
  EXPECT_EQ(out.state.header.stamp_ns, meas(k).header.stamp_ns);
  EXPECT_EQ(out.state.status, kEstimateOk);
  const auto& c = core.input_guard().counts();
  EXPECT_EQ(c[guard::Reason::kFuture], 10U);
  EXPECT_EQ(c[guard::Reason::kNonFinite], 10U);
  EXPECT_EQ(c[guard::Reason::kOutOfRange], 10U);
  EXPECT_EQ(core.estimator().estimate().counters.resets, 0U);
}

TEST(InputTrust, EstimatorWithoutReceiveTimesStillBoundsTheJump) {
  EstimatorCore core(estimation::EstimatorSettings{}, estimation::IdentifierSettings{},
                     CascadeSettings{});
  std::uint64_t k = 0;
  for (; k < 100; ++k) core.step(meas(k), 0.0);
  MeasurementMsg m = meas(k++);
  m.header.stamp_ns += kFuture;
  EXPECT_FALSE(core.step(m, 0.0).state_published);
  EXPECT_TRUE(core.step(meas(k), 0.0).state_published);
}

TEST(InputTrust, EstimatorRestartedSenderIsANewEpoch) {
  EstimatorCore core(estimation::EstimatorSettings{}, estimation::IdentifierSettings{},
                     CascadeSettings{});
  std::uint64_t k = 0;
  for (; k < 300; ++k) core.step(meas(k), 0.0, rx(k));
  // The simulator restarts: stamps from 0. Accepted within epoch_span_s (0.5 s), then the
  // filter restarts on the new time line.
  int rejected = 0;
  bool published = false;
  for (std::uint64_t j = 0; j < 100 && !published; ++j, ++k) {
    MeasurementMsg m = meas(j);
    m.header.stamp_ns -= 100 * kS;
    published = core.step(m, 0.0, rx(k)).state_published;
    if (!published) ++rejected;
  }
  EXPECT_TRUE(published);
  EXPECT_LE(rejected, 51);
  EXPECT_EQ(core.input_guard().counts().epochs, 1U);
  EXPECT_EQ(core.output().state.status, kEstimateInitializing);
}

ModelParametersMsg params_at(std::uint64_t k, std::uint32_t count) {
  ModelParametersMsg p;
  p.header.stamp_ns = 100 * kS + k * 10 * kMs;
  p.header.seq = k;
  p.params = model::ModelParams{-2.36, 0.6, 32.0, 150.0};
  p.update_count = count;
  p.valid = true;
  return p;
}

TEST(InputTrust, PlannerParametersBurstsAndRecovery) {
  PlannerCore p(planner::PlannerSettings{}, robust::RobustSettings{}, robust::GridSettings{},
                CascadeSettings{});
  ASSERT_TRUE(p.step(params_at(0, 1), rx(0)).path_updated);
  std::uint64_t k = 400;
  ModelParametersMsg bad = params_at(k, 2);
  bad.header.stamp_ns += kFuture;
  EXPECT_FALSE(p.step(bad, rx(k)).path_updated);
  bad = params_at(k, 2);
  bad.params.K = kNaN;
  EXPECT_FALSE(p.step(bad, rx(k)).path_updated);
  bad.params.K = -2.36;
  bad.params.t_d = 30.0;
  EXPECT_FALSE(p.step(bad, rx(k)).path_updated);
  EXPECT_NE(p.output().error.find("t_d"), std::string::npos);
  const auto& out = p.step(params_at(k, 2), rx(k));
  EXPECT_TRUE(out.path_updated) << out.error;
  const auto& c = p.input_guard().counts();
  EXPECT_EQ(c[guard::Reason::kFuture], 1U);
  EXPECT_EQ(c[guard::Reason::kNonFinite], 1U);
  EXPECT_EQ(c[guard::Reason::kOutOfRange], 1U);
}

KiteStateMsg state_at(std::uint64_t k) {
  KiteStateMsg s;
  s.header.stamp_ns = 200 * kS + k * 10 * kMs;
  s.header.seq = k;
  s.theta = 0.5;
  s.r = 150.0;
  s.gamma = 1.0;
  s.v_theta_phi = 30.0;
  s.quality = 1.0F;
  s.status = kEstimateOk;
  return s;
}

TEST(InputTrust, GuidanceInputsBurstsAndRecovery) {
  PlannerCore p(planner::PlannerSettings{}, robust::RobustSettings{}, robust::GridSettings{},
                CascadeSettings{});
  const ModelParametersMsg params = params_at(0, 1);
  const auto& po = p.step(params);
  ASSERT_TRUE(po.path_updated);
  GuidanceCore g;
  ASSERT_EQ(g.configure(mpc::MpcSettings{}, CascadeSettings{}), "");
  ASSERT_EQ(g.set_params(params, rx(0)), "");
  ASSERT_EQ(g.set_limits(po.limits, rx(0)), "");
  ASSERT_EQ(g.set_path(po.path, rx(0)), "");
  std::uint64_t k = 0;
  for (; k < 20; ++k) {
    g.step(state_at(k), rx(k));
    ASSERT_FALSE(g.state_rejected());
  }
  ASSERT_TRUE(g.output().valid);
  const auto last = g.output().header;
  // kite/state: future, NaN, out of range.
  for (int i = 0; i < 10; ++i, ++k) {
    KiteStateMsg s = state_at(k);
    s.header.stamp_ns += kFuture;
    g.step(s, rx(k));
    EXPECT_TRUE(g.state_rejected());
    s = state_at(k);
    s.gamma = kNaN;
    g.step(s, rx(k));
    EXPECT_TRUE(g.state_rejected());
    s = state_at(k);
    s.theta = 2.0;
    g.step(s, rx(k));
    EXPECT_TRUE(g.state_rejected());
  }
  EXPECT_EQ(g.output().header.stamp_ns, last.stamp_ns);
  g.step(state_at(k), rx(k));
  EXPECT_FALSE(g.state_rejected());
  EXPECT_TRUE(g.output().valid);
  EXPECT_EQ(g.output().header.stamp_ns, state_at(k).header.stamp_ns);
  // Slow inputs: a future path, NaN limits, out-of-range parameters; then good ones.
  ReferencePathMsg path = po.path;
  path.header.stamp_ns += kFuture;
  EXPECT_NE(g.set_path(path, rx(k)), "");
  TrackingLimitsMsg lim = po.limits;
  lim.header.stamp_ns += 10 * kMs;
  lim.header.seq += 1;
  lim.l_r = kNaN;
  EXPECT_NE(g.set_limits(lim, rx(k)), "");
  ModelParametersMsg bad = params_at(5, 2);
  bad.params.v = -1.0;
  EXPECT_NE(g.set_params(bad, rx(k)), "");
  lim.l_r = po.limits.l_r;
  EXPECT_EQ(g.set_limits(lim, rx(k)), "");
  EXPECT_EQ(g.set_params(params_at(5, 2), rx(k)), "");
  const auto c = g.input_counts();
  EXPECT_EQ(c[guard::Reason::kFuture], 11U);
  EXPECT_EQ(c[guard::Reason::kNonFinite], 11U);
  EXPECT_EQ(c[guard::Reason::kOutOfRange], 11U);
}

}  // namespace
}  // namespace kite::cascade
