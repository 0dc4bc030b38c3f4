// Fixed-step tests of the tracking loop's watchdog: a simulated shell wakes up on every
// kite/state arrival and at most every 2 ms (as services/tracking_loop does), over a wall
// timeline in 0.1 ms ticks; the chain delivers measurement k at 0.3 ms and state k at 0.8 ms
// after plant time k Ts. Machine stall, dead estimator, dead acquisition, a single lost
// state, 2 % random loss, forged and re-anchored stamps.
#include "cascade/tracking_watchdog.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace kite::cascade {
namespace {

constexpr std::uint64_t kUs = 1000;
constexpr std::uint64_t kMs = 1000 * kUs;
constexpr std::uint64_t kTs = 10 * kMs;
constexpr std::uint64_t kWait = 2 * kMs;
constexpr std::uint64_t kBase = 1000 * kMs;  // plant stamp of the first sample

using Step = TrackingWatchdog::Step;

struct Stepped {
  Step how;
  std::uint64_t now_ns;
  std::uint64_t wall_ns;
};

struct Scenario {
  std::function<bool(std::uint64_t k)> state_lost = [](std::uint64_t) { return false; };
  std::function<bool(std::uint64_t k)> meas_lost = [](std::uint64_t) { return false; };
  // Machine stall: [stall_at, stall_at + stall_for) of wall time nothing runs, the plant
  // included (its time pauses).
  std::uint64_t stall_at = ~0ULL;
  std::uint64_t stall_for = 0;
  std::uint64_t stamp_jump = 0;  // added to stamps after the stall (a plant that catches up)
};

class ShellSim {
 public:
  ShellSim() : wd_(settings()) {}
  static WatchdogSettings settings() {
    WatchdogSettings s;
    s.ts_ns = kTs;
    s.deadline_ns = 15 * kMs;
    s.future_ns = 500 * kMs;
    s.resync_samples = 5;
    return s;
  }

  void run(const Scenario& sc, std::uint64_t wall_end) {
    for (std::uint64_t w = 0; w < wall_end; w += 100 * kUs) {
      if (w >= sc.stall_at && w < sc.stall_at + sc.stall_for) continue;
      const bool after = w >= sc.stall_at + sc.stall_for && sc.stall_for > 0;
      const std::uint64_t plant = after ? w - sc.stall_for : w;
      const std::uint64_t jump = after ? sc.stamp_jump : 0;
      const std::uint64_t k = plant / kTs;
      const std::uint64_t phase = plant % kTs;
      const std::uint64_t stamp = kBase + k * kTs + jump;
      if (phase == 300 * kUs && !sc.meas_lost(k)) {
        meas_ = true;
        meas_stamp_ = stamp;
      }
      bool wake = w - last_wake_ >= kWait;
      if (phase == 800 * kUs && !sc.state_lost(k)) {
        state_ = true;
        state_stamp_ = stamp;
        wake = true;
      }
      if (wake) this->wake(w);
    }
  }

  void wake(std::uint64_t w) {
    TrackingWatchdog::Input in;
    in.elapsed_ns = w - last_wake_;
    in.wait_ns = kWait;
    in.state = state_;
    in.state_stamp_ns = state_stamp_;
    in.meas = meas_;
    in.meas_stamp_ns = meas_stamp_;
    const auto d = wd_.update(in);
    if (d.step != Step::kNone) steps_.push_back({d.step, d.now_ns, w});
    state_ = meas_ = false;
    last_wake_ = w;
  }

  // Inject a sample now (forged stamps).
  void inject_state(std::uint64_t stamp) {
    state_ = true;
    state_stamp_ = stamp;
  }

  TrackingWatchdog wd_;
  std::vector<Stepped> steps_;
  std::uint64_t last_wake_ = 0;
  bool state_ = false, meas_ = false;
  std::uint64_t state_stamp_ = 0, meas_stamp_ = 0;
};

int count(const std::vector<Stepped>& v, Step how) {
  int n = 0;
  for (const auto& s : v) n += s.how == how ? 1 : 0;
  return n;
}

// Stamps strictly increasing; the largest gap between consecutive step stamps.
std::uint64_t largest_gap(const std::vector<Stepped>& v) {
  std::uint64_t g = 0;
  for (std::size_t i = 1; i < v.size(); ++i) {
    EXPECT_GT(v[i].now_ns, v[i - 1].now_ns) << i;
    if (v[i].now_ns > v[i - 1].now_ns) g = std::max(g, v[i].now_ns - v[i - 1].now_ns);
  }
  return g;
}

TEST(TrackingWatchdog, NormalFlightStepsOnEveryStateOnly) {
  ShellSim sim;
  sim.run(Scenario{}, 2000 * kMs);
  EXPECT_EQ(count(sim.steps_, Step::kOnState), 200);
  EXPECT_EQ(sim.steps_.size(), 200U);
  EXPECT_EQ(largest_gap(sim.steps_), kTs);
  EXPECT_EQ(sim.wd_.counters().state_future + sim.wd_.counters().state_old, 0U);
}

TEST(TrackingWatchdog, SingleLostStateIsOneMeasurementStep) {
  ShellSim sim;
  Scenario sc;
  sc.state_lost = [](std::uint64_t k) { return k == 50; };
  sim.run(sc, 1000 * kMs);
  ASSERT_EQ(count(sim.steps_, Step::kOnMeasurement), 1);
  EXPECT_EQ(count(sim.steps_, Step::kSynthetic), 0);
  for (const auto& s : sim.steps_) {
    if (s.how == Step::kOnMeasurement) {
      EXPECT_EQ(s.now_ns, kBase + 50 * kTs);  // the lost state's cycle, on its measurement
      // Detected one deadline after the previous state (15 ms), at the next wake-up.
      EXPECT_LE(s.wall_ns, 49 * kTs + 800 * kUs + 15 * kMs + kWait + 100 * kUs);
    }
  }
  EXPECT_EQ(largest_gap(sim.steps_), kTs);
}

TEST(TrackingWatchdog, DeadEstimatorStepsOnTheMeasurementClock) {
  ShellSim sim;
  Scenario sc;
  sc.state_lost = [](std::uint64_t k) { return k >= 100; };
  sim.run(sc, 4000 * kMs);
  EXPECT_EQ(count(sim.steps_, Step::kOnState), 100);
  // Every later measurement is a step on its own stamp (the first ones until the deadline
  // are taken as the silence is detected).
  EXPECT_GE(count(sim.steps_, Step::kOnMeasurement), 298);
  EXPECT_EQ(count(sim.steps_, Step::kSynthetic), 0);
  EXPECT_LE(largest_gap(sim.steps_), 2 * kTs);
  EXPECT_TRUE(sim.wd_.silent());
}

TEST(TrackingWatchdog, DeadAcquisitionStepsOnTheSyntheticClock) {
  ShellSim sim;
  Scenario sc;
  sc.state_lost = [](std::uint64_t k) { return k >= 100; };
  sc.meas_lost = [](std::uint64_t k) { return k >= 100; };
  sim.run(sc, 4000 * kMs);
  EXPECT_EQ(count(sim.steps_, Step::kOnState), 100);
  EXPECT_EQ(count(sim.steps_, Step::kOnMeasurement), 0);
  const int synthetic = count(sim.steps_, Step::kSynthetic);
  // 3 s of wall time after the last state, minus deadline and grace: one step per Ts.
  EXPECT_GE(synthetic, 295);
  EXPECT_LE(synthetic, 300);
  EXPECT_EQ(largest_gap(sim.steps_), kTs);  // last stamp + Ts, + Ts, ...
  // The synthetic clock keeps pace with the wall clock (within two periods).
  const Stepped& last = sim.steps_.back();
  EXPECT_NEAR(static_cast<double>(last.now_ns - kBase), static_cast<double>(last.wall_ns),
              2.0 * kTs);
}

TEST(TrackingWatchdog, MachineStallIsNotSilence) {
  ShellSim sim;
  Scenario sc;
  sc.stall_at = 1000 * kMs + 5 * kMs;
  sc.stall_for = 2000 * kMs;
  sim.run(sc, 4000 * kMs);
  EXPECT_EQ(count(sim.steps_, Step::kOnMeasurement), 0);
  EXPECT_EQ(count(sim.steps_, Step::kSynthetic), 0);
  EXPECT_EQ(sim.wd_.counters().stalls, 1U);
  EXPECT_EQ(largest_gap(sim.steps_), kTs);  // the plant paused too: no stamp is missing
}

TEST(TrackingWatchdog, MachineStallWithAPlantThatCatchesUpIsAccepted) {
  ShellSim sim;
  Scenario sc;
  sc.stall_at = 1000 * kMs + 5 * kMs;
  sc.stall_for = 2000 * kMs;
  sc.stamp_jump = 2000 * kMs;  // the plant ran on absolute ticks: its stamps jump by the stall
  sim.run(sc, 4000 * kMs);
  const auto& c = sim.wd_.counters();
  EXPECT_EQ(c.state_future, 0U);
  EXPECT_EQ(c.meas_future, 0U);
  EXPECT_EQ(c.state_old + c.meas_old + c.resyncs, 0U);
  EXPECT_EQ(count(sim.steps_, Step::kOnState), 200);  // 2 s of the 4 s ran
  EXPECT_EQ(sim.steps_.size(), 200U);
}

TEST(TrackingWatchdog, TwoPercentLossLeavesNoCycleUnserved) {
  ShellSim sim;
  Scenario sc;
  // Deterministic 2 % loss per sample and stream (an LCG, seed fixed).
  auto lost = [](std::uint64_t k, std::uint64_t salt) {
    std::uint64_t x = (k + 1) * 6364136223846793005ULL + salt * 1442695040888963407ULL;
    x ^= x >> 29;
    x *= 0xBF58476D1CE4E5B9ULL;
    x ^= x >> 32;
    return x % 100 < 2;
  };
  sc.state_lost = [&](std::uint64_t k) { return lost(k, 1); };
  sc.meas_lost = [&](std::uint64_t k) { return lost(k, 2); };
  sim.run(sc, 20000 * kMs);
  int state_lost = 0, both_lost = 0;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    state_lost += lost(k, 1) ? 1 : 0;
    both_lost += lost(k, 1) && lost(k, 2) ? 1 : 0;
  }
  ASSERT_GT(state_lost, 20);
  EXPECT_EQ(count(sim.steps_, Step::kOnState), 2000 - state_lost);
  // Each lost state is served on its measurement; when that is lost too, on the synthetic
  // clock (at most a few cycles without a step in all).
  const int other = count(sim.steps_, Step::kOnMeasurement) + count(sim.steps_, Step::kSynthetic);
  EXPECT_GE(other, state_lost - both_lost);
  EXPECT_LE(largest_gap(sim.steps_), 2 * kTs);
}

TEST(TrackingWatchdog, ForgedFutureStampIsRejectedAndTheNextGoodOneTaken) {
  ShellSim sim;
  sim.run(Scenario{}, 500 * kMs);
  const std::size_t before = sim.steps_.size();
  sim.inject_state(kBase + 1000000ULL * 1000 * kMs);  // 10^6 s ahead
  sim.wake(sim.last_wake_ + kWait);
  EXPECT_EQ(sim.wd_.counters().state_future, 1U);
  EXPECT_EQ(sim.steps_.size(), before);
  // The next real state (the timeline goes on) is accepted at once.
  sim.inject_state(kBase + 50 * kTs);
  sim.wake(sim.last_wake_ + 100 * kUs);
  ASSERT_EQ(sim.steps_.size(), before + 1);
  EXPECT_EQ(sim.steps_.back().how, Step::kOnState);
  EXPECT_EQ(sim.steps_.back().now_ns, kBase + 50 * kTs);
}

TEST(StampGate, ConsistentJumpReanchorsTheStream) {
  StampGate g;
  const std::uint64_t f = 500 * kMs;
  EXPECT_EQ(g.judge(1000 * kMs, ~0ULL, f, 3), StampGate::Verdict::kAccept);
  EXPECT_EQ(g.judge(1010 * kMs, 1500 * kMs, f, 3), StampGate::Verdict::kAccept);
  // Duplicate and reordered: old.
  EXPECT_EQ(g.judge(1010 * kMs, 1500 * kMs, f, 3), StampGate::Verdict::kOld);
  EXPECT_EQ(g.judge(1000 * kMs, 1500 * kMs, f, 3), StampGate::Verdict::kOld);
  // A sender restart (stamps from 0): re-anchored after 3 consistent samples.
  EXPECT_EQ(g.judge(10 * kMs, 1500 * kMs, f, 3), StampGate::Verdict::kOld);
  EXPECT_EQ(g.judge(20 * kMs, 1500 * kMs, f, 3), StampGate::Verdict::kOld);
  EXPECT_EQ(g.judge(30 * kMs, 1500 * kMs, f, 3), StampGate::Verdict::kResync);
  EXPECT_EQ(g.last(), 30 * kMs);
  EXPECT_EQ(g.judge(40 * kMs, 1500 * kMs, f, 3), StampGate::Verdict::kAccept);
  // Isolated forged future samples that do not agree with each other never re-anchor.
  for (int i = 0; i < 10; ++i) {
    const std::uint64_t forged = (i % 2 == 0 ? 5000000ULL : 9000000ULL) * kMs;
    EXPECT_EQ(g.judge(forged, 1500 * kMs, f, 3), StampGate::Verdict::kFuture) << i;
  }
  EXPECT_EQ(g.judge(50 * kMs, 1500 * kMs, f, 3), StampGate::Verdict::kAccept);
}

}  // namespace
}  // namespace kite::cascade
