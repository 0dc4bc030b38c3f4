// Tests of the guidance benchmark's helpers (bench/guidance/bench_common.hpp): the cost
// model fit and the interference probe.
#include "bench_common.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace kite::bench {
namespace {

TEST(CostModel, RecoversALineThroughTheMedians) {
  // 3 us per iteration + 4 us, with an outlier at each count that the median ignores and a
  // count seen too rarely to be fitted.
  std::vector<double> it, us;
  for (int k = 3; k <= 7; ++k) {
    for (int r = 0; r < 60; ++r) {
      it.push_back(k);
      us.push_back(3.0 * k + 4.0 + (r == 0 ? 50.0 : 0.0));
    }
  }
  it.push_back(20);
  us.push_back(1000.0);
  it.push_back(std::numeric_limits<double>::quiet_NaN());
  us.push_back(1.0);
  const CostModel m = fit_cost_model(it, us, 50);
  EXPECT_EQ(m.points, 5);
  EXPECT_NEAR(m.us_per_iteration, 3.0, 1e-12);
  EXPECT_NEAR(m.us_fixed, 4.0, 1e-12);
}

TEST(CostModel, NeedsTwoIterationCounts) {
  const CostModel m = fit_cost_model(std::vector<double>(100, 4.0), std::vector<double>(100, 9.0));
  EXPECT_EQ(m.points, 0);
  EXPECT_EQ(m.us_per_iteration, 0.0);
  EXPECT_EQ(fit_cost_model({}, {}).points, 0);
}

TEST(Interference, ProbeReportsConsistentFigures) {
  const Interference r = probe_interference(0.05);
  EXPECT_GE(r.seconds, 0.05);
  EXPECT_LT(r.seconds, 5.0);
  EXPECT_GE(r.gaps_per_s, 0.0);
  EXPECT_GE(r.lost_fraction, 0.0);
  EXPECT_LE(r.lost_fraction, 1.0);
  EXPECT_LE(r.gap_p50_us, r.gap_p90_us);
  EXPECT_LE(r.gap_p90_us, r.gap_max_us);
  if (r.gaps_per_s > 0.0) {
    EXPECT_GT(r.gap_p50_us, 2.0);
  }
  EXPECT_GE(probe_interference(0.0).gaps_per_s, 0.0);
}

}  // namespace
}  // namespace kite::bench
