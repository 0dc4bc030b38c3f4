#include "standby/sync_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace kite::standby {
namespace {

constexpr SyncRule kExact{"x bit for bit", 0.0, 3};
constexpr SyncRule kLoose{"x max abs", 1e-3, 3};

TEST(SyncMonitor, RoleUnknownUntilAnObservation) {
  SyncMonitor m(kExact);
  const double v[1] = {1.0};
  m.own(1, v, 1);
  EXPECT_EQ(m.status().role, Role::kUnknown);
  EXPECT_FALSE(m.status().in_sync);
}

TEST(SyncMonitor, OwnerWhenItsOwnSamplesComeBack) {
  SyncMonitor m(kExact);
  const double v[1] = {1.0};
  m.own(1, v, 1);
  m.observed(1, v, 1, true);
  EXPECT_EQ(m.status().role, Role::kOwner);
  EXPECT_EQ(m.status().compared, 0u);
}

TEST(SyncMonitor, InSyncAfterMinCyclesOfIdenticalSamples) {
  SyncMonitor m(kExact);
  for (std::uint64_t s = 1; s <= 3; ++s) {
    const double v[2] = {0.1 * static_cast<double>(s), 2.0};
    m.own(s, v, 2);
    m.observed(s, v, 2, false);
    EXPECT_EQ(m.status().in_sync, s >= 3) << s;
  }
  EXPECT_EQ(m.status().role, Role::kStandby);
  EXPECT_EQ(m.status().sync_cycles, 3u);
  EXPECT_EQ(m.take_status().max_diff, 0.0);
}

TEST(SyncMonitor, BitForBitRuleRejectsTheSmallestDifference) {
  SyncMonitor m(kExact);
  for (std::uint64_t s = 1; s <= 5; ++s) {
    const double v[1] = {1.0};
    m.own(s, v, 1);
    m.observed(s, v, 1, false);
  }
  ASSERT_TRUE(m.status().in_sync);
  const double mine[1] = {1.0};
  const double theirs[1] = {std::nextafter(1.0, 2.0)};
  m.own(6, mine, 1);
  m.observed(6, theirs, 1, false);
  EXPECT_FALSE(m.status().in_sync);
  EXPECT_EQ(m.status().sync_cycles, 0u);
  EXPECT_GT(m.take_status().max_diff, 0.0);
}

TEST(SyncMonitor, ToleranceRuleAcceptsWithinAndReportsTheLargest) {
  SyncMonitor m(kLoose);
  const double d[4] = {1e-4, 5e-4, 2e-4, 9e-4};
  for (std::uint64_t s = 0; s < 4; ++s) {
    const double mine[1] = {1.0};
    const double theirs[1] = {1.0 + d[s]};
    m.own(s, mine, 1);
    m.observed(s, theirs, 1, false);
  }
  const SyncStatus st = m.take_status();
  EXPECT_TRUE(st.in_sync);
  EXPECT_EQ(st.sync_cycles, 4u);
  EXPECT_NEAR(st.max_diff, 9e-4, 1e-12);
  // The window restarts at each take.
  EXPECT_EQ(m.take_status().max_diff, 0.0);
  const double mine[1] = {1.0};
  const double far[1] = {1.002};
  m.own(10, mine, 1);
  m.observed(10, far, 1, false);
  EXPECT_FALSE(m.status().in_sync);
  EXPECT_NEAR(m.take_status().max_diff, 2e-3, 1e-12);
}

TEST(SyncMonitor, MatchesBySeqNotByOrder) {
  SyncMonitor m(kExact);
  // The standby computed 1..5 before the owner's samples arrive, out of order.
  for (std::uint64_t s = 1; s <= 5; ++s) {
    const double v[1] = {static_cast<double>(s)};
    m.own(s, v, 1);
  }
  for (std::uint64_t s : {3u, 1u, 5u}) {
    const double v[1] = {static_cast<double>(s)};
    m.observed(s, v, 1, false);
  }
  EXPECT_TRUE(m.status().in_sync);
  EXPECT_EQ(m.status().compared, 3u);
}

TEST(SyncMonitor, UnmatchedSamplesEndTheSyncAfterALimit) {
  SyncMonitor m(kExact);
  for (std::uint64_t s = 1; s <= 3; ++s) {
    const double v[1] = {1.0};
    m.own(s, v, 1);
    m.observed(s, v, 1, false);
  }
  ASSERT_TRUE(m.status().in_sync);
  const double v[1] = {1.0};
  for (std::uint32_t k = 1; k < SyncMonitor::kMaxUnmatched; ++k) {
    m.observed(1000 + k, v, 1, false);
    EXPECT_TRUE(m.status().in_sync) << k;
  }
  m.observed(5000, v, 1, false);
  EXPECT_FALSE(m.status().in_sync);
  EXPECT_EQ(m.status().unmatched, SyncMonitor::kMaxUnmatched);
}

TEST(SyncMonitor, ForgetsOutputsOlderThanItsDepth) {
  SyncMonitor m(kExact);
  const double v[1] = {1.0};
  for (std::uint64_t s = 1; s <= SyncMonitor::kDepth + 1; ++s) m.own(s, v, 1);
  m.observed(1, v, 1, false);  // overwritten
  EXPECT_EQ(m.status().compared, 0u);
  EXPECT_EQ(m.status().unmatched, 1u);
  m.observed(2, v, 1, false);  // still there
  EXPECT_EQ(m.status().compared, 1u);
}

TEST(SyncMonitor, NanOnOneSideIsAnInfiniteDifference) {
  const double a[2] = {1.0, std::numeric_limits<double>::quiet_NaN()};
  const double b[2] = {1.0, 2.0};
  EXPECT_TRUE(std::isinf(SyncMonitor::difference(a, b, 2)));
  EXPECT_FALSE(SyncMonitor::within(kLoose, a, b, 2));
  EXPECT_EQ(SyncMonitor::difference(a, a, 2), 0.0);
}

TEST(SyncMonitor, FewerValuesThanTheOwnerIsNotInSync) {
  SyncMonitor m(kLoose);
  for (std::uint64_t s = 1; s <= 5; ++s) {
    const double mine[1] = {1.0};
    const double theirs[2] = {1.0, 7.0};
    m.own(s, mine, 1);
    m.observed(s, theirs, 2, false);
  }
  EXPECT_FALSE(m.status().in_sync);
}

TEST(SyncMonitor, BecomingStandbyRestartsTheCount) {
  SyncMonitor m(kExact);
  const double v[1] = {1.0};
  m.own(1, v, 1);
  m.observed(1, v, 1, true);
  EXPECT_EQ(m.status().role, Role::kOwner);
  for (std::uint64_t s = 2; s <= 3; ++s) {
    m.own(s, v, 1);
    m.observed(s, v, 1, false);
  }
  EXPECT_EQ(m.status().role, Role::kStandby);
  EXPECT_EQ(m.status().sync_cycles, 2u);
  EXPECT_FALSE(m.status().in_sync);
}

TEST(SyncRules, EveryServiceHasARule) {
  for (const SyncRule* r : {&kEstimatorSync, &kPlannerSync, &kMpcSync, &kTrackingSync}) {
    EXPECT_NE(r->compared[0], '\0');
    EXPECT_GE(r->tolerance, 0.0);
    EXPECT_GE(r->min_cycles, 1u);
  }
  EXPECT_EQ(kPlannerSync.tolerance, 0.0);  // deterministic: bit for bit
}

}  // namespace
}  // namespace kite::standby
