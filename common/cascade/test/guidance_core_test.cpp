// Unit tests of GuidanceCore's command-history rule (guidance_core.hpp): the delay
// predictor's history is the guidance's own commands keyed by the state header; a
// steering/command changes it only in mode FALLBACK / FAULT, matched by header seq, so the
// outputs are a function of the states and slow inputs whatever the arrival order.
#include "cascade/guidance_core.hpp"
#include "cascade/planner_core.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace kite::cascade {
namespace {

constexpr std::uint64_t kMs = 1000000;
constexpr std::uint64_t kT0 = 1000 * kMs;

KiteStateMsg state(std::uint64_t seq) {
  KiteStateMsg s;
  s.header.seq = seq;
  s.header.stamp_ns = kT0 + seq * 10 * kMs;
  // A slow figure-of-eight-like drift so that consecutive solves differ.
  const double t = static_cast<double>(seq) * 0.01;
  s.theta = 0.5 + 0.05 * std::sin(t);
  s.phi = 0.3 * std::sin(0.5 * t);
  s.r = 150.0;
  s.gamma = 0.2;
  s.v_theta_phi = 30.0;
  s.status = kEstimateOk;
  return s;
}

SteeringCommandMsg report(std::uint64_t seq, std::uint8_t mode, double gamma) {
  SteeringCommandMsg m;
  m.header = state(seq).header;
  m.mode = mode;
  m.gamma_cmd = gamma;
  return m;
}

class GuidanceHistory : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    PlannerCore p(planner::PlannerSettings{}, robust::RobustSettings{}, robust::GridSettings{},
                  CascadeSettings{});
    params_ = new ModelParametersMsg;
    params_->params = model::ModelParams{-2.36, 0.6, 32.0, 150.0};
    const auto& po = p.step(*params_);
    ASSERT_TRUE(po.path_updated);
    path_ = new ReferencePathMsg(po.path);
    limits_ = new TrackingLimitsMsg(po.limits);
  }
  static void TearDownTestSuite() {
    delete params_;
    delete path_;
    delete limits_;
  }
  static void make(GuidanceCore* g) {
    ASSERT_EQ(g->configure(mpc::MpcSettings{}, CascadeSettings{}), "");
    ASSERT_EQ(g->set_params(*params_), "");
    ASSERT_EQ(g->set_limits(*limits_), "");
    ASSERT_EQ(g->set_path(*path_), "");
  }
  // Steps seq [from, to) and reports NORMAL for each (the tracking loop followed).
  static void fly(GuidanceCore* g, std::uint64_t from, std::uint64_t to) {
    for (std::uint64_t k = from; k < to; ++k) {
      g->step(state(k));
      g->tracking_report(report(k, kSteeringNormal, 0.0));
    }
  }
  static ModelParametersMsg* params_;
  static ReferencePathMsg* path_;
  static TrackingLimitsMsg* limits_;
};
ModelParametersMsg* GuidanceHistory::params_ = nullptr;
ReferencePathMsg* GuidanceHistory::path_ = nullptr;
TrackingLimitsMsg* GuidanceHistory::limits_ = nullptr;

TEST_F(GuidanceHistory, NormalReportsDoNotChangeTheCommands) {
  GuidanceCore a, b;
  make(&a);
  make(&b);
  for (std::uint64_t k = 0; k < 80; ++k) {
    const double ca = a.step(state(k)).gamma_cmd;
    const double cb = b.step(state(k)).gamma_cmd;
    ASSERT_EQ(ca, cb) << "seq " << k;  // bit for bit
    ASSERT_TRUE(a.output().valid);
    // b hears a NORMAL steering/command with an unrelated heading, sometimes late.
    b.tracking_report(report(k, kSteeringNormal, 1.0 + 0.01 * static_cast<double>(k)));
    if (k > 2) b.tracking_report(report(k - 2, kSteeringNormal, -1.0));
  }
  EXPECT_EQ(b.pending_reports(), 0);
  EXPECT_EQ(b.reports_applied(), 0U);
}

TEST_F(GuidanceHistory, FallbackReportReplacesTheEntryOfItsSeq) {
  GuidanceCore a, b;
  make(&a);
  make(&b);
  fly(&a, 0, 40);
  fly(&b, 0, 40);
  EXPECT_TRUE(b.reports_armed());
  // The tracking loop did not apply the guidance at seq 39.
  b.tracking_report(report(39, kSteeringFallback, 0.123));
  EXPECT_EQ(b.pending_reports(), 1);
  const double ca = a.step(state(40)).gamma_cmd;
  const double cb = b.step(state(40)).gamma_cmd;
  EXPECT_EQ(b.reports_applied(), 1U);
  EXPECT_EQ(b.pending_reports(), 0);
  EXPECT_NEAR(b.mpc().history(1), 0.123, 1e-12);  // history(0) is gamma_cmd of seq 40
  EXPECT_GT(std::fabs(a.mpc().history(1) - 0.123), 1e-6);
  EXPECT_NE(ca, cb);  // the delay prediction saw another past input
}

TEST_F(GuidanceHistory, LateReportFindsItsEntryByHeaderSeq) {
  GuidanceCore g;
  make(&g);
  fly(&g, 0, 40);
  g.step(state(40));
  // The FAULT report of seq 38 arrives two states late: it still goes to seq 38's entry.
  g.tracking_report(report(38, kSteeringFault, -0.4));
  g.step(state(41));
  EXPECT_EQ(g.reports_applied(), 1U);
  // history(0) = seq 41, (1) = 40, (2) = 39, (3) = 38.
  EXPECT_NEAR(g.mpc().history(3), -0.4, 1e-12);
  EXPECT_GT(std::fabs(g.mpc().history(2) + 0.4), 1e-6);
}

TEST_F(GuidanceHistory, ReportOfAMissedStateFillsThatStep) {
  GuidanceCore g;
  make(&g);
  fly(&g, 0, 40);
  const double own39 = g.mpc().history(0);
  // States 40 and 41 never reach the guidance; the tracking loop fell back at 40 and 41.
  g.tracking_report(report(40, kSteeringFallback, 0.5));
  g.tracking_report(report(41, kSteeringFallback, 0.55));
  g.step(state(42));
  EXPECT_EQ(g.reports_applied(), 2U);
  EXPECT_NEAR(g.mpc().history(1), 0.55, 1e-12);
  EXPECT_NEAR(g.mpc().history(2), 0.5, 1e-12);
  EXPECT_EQ(g.mpc().history(3), own39);
}

TEST_F(GuidanceHistory, MissedStateWithoutReportRepeatsTheCommand) {
  GuidanceCore g;
  make(&g);
  fly(&g, 0, 40);
  const double own39 = g.mpc().history(0);
  // Only seq 41 is reported: seq 40 is the held command, as without reports.
  g.tracking_report(report(41, kSteeringFallback, 0.55));
  g.step(state(42));
  EXPECT_NEAR(g.mpc().history(1), 0.55, 1e-12);
  EXPECT_EQ(g.mpc().history(2), own39);
  EXPECT_EQ(g.mpc().history(3), own39);
}

TEST_F(GuidanceHistory, FutureReportWaitsMismatchedStampIsDropped) {
  GuidanceCore g;
  make(&g);
  fly(&g, 0, 40);
  // Seq 40 (the state about to be solved) is reported before the guidance answers it.
  g.tracking_report(report(40, kSteeringFallback, 0.3));
  SteeringCommandMsg wrong = report(39, kSteeringFallback, 0.9);
  wrong.header.stamp_ns += 7 * kMs;  // seq 39 but not its stamp: another run's sample
  g.tracking_report(wrong);
  g.step(state(40));
  EXPECT_EQ(g.pending_reports(), 1);
  EXPECT_EQ(g.reports_dropped(), 1U);
  EXPECT_EQ(g.reports_applied(), 0U);
  g.step(state(41));
  EXPECT_EQ(g.reports_applied(), 1U);
  EXPECT_NEAR(g.mpc().history(1), 0.3, 1e-12);
}

TEST_F(GuidanceHistory, TooOldReportIsDropped) {
  GuidanceCore g;
  make(&g);
  fly(&g, 0, 400);
  g.tracking_report(report(399 - GuidanceCore::kHistoryLen, kSteeringFallback, 0.3));
  g.step(state(400));
  EXPECT_EQ(g.reports_applied(), 0U);
  EXPECT_EQ(g.reports_dropped(), 1U);
}

TEST_F(GuidanceHistory, StartupFallbackBeforeTheFirstNormalIsIgnored) {
  GuidanceCore a, b;
  make(&a);
  make(&b);
  for (std::uint64_t k = 0; k < 60; ++k) {
    ASSERT_EQ(a.step(state(k)).gamma_cmd, b.step(state(k)).gamma_cmd) << "seq " << k;
    // The tracking loop of b falls back at seq 0..2 (no command yet), late reports included,
    // then follows from seq 3 on; a hears nothing.
    if (k < 3) b.tracking_report(report(k, kSteeringFallback, 0.7));
    if (k == 4) b.tracking_report(report(1, kSteeringFallback, 0.7));
    if (k >= 3) b.tracking_report(report(k, kSteeringNormal, 0.0));
  }
  EXPECT_TRUE(b.reports_armed());
  EXPECT_EQ(b.reports_applied(), 0U);
  EXPECT_EQ(b.reports_dropped(), 4U);
  EXPECT_EQ(b.pending_reports(), 0);
}

TEST_F(GuidanceHistory, ReportsBeforeTheFirstSolveAreIgnored) {
  GuidanceCore g;
  ASSERT_EQ(g.configure(mpc::MpcSettings{}, CascadeSettings{}), "");
  g.tracking_report(report(0, kSteeringFault, 0.3));
  EXPECT_EQ(g.pending_reports(), 0);
}

}  // namespace
}  // namespace kite::cascade
