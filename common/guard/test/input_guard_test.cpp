// InputGuard: future, stale and sequence-jump samples are rejected and counted, never move the
// stream reference (the next good sample is accepted at once), and a restarted sender is
// taken as a new epoch after epoch_samples consistent samples over epoch_span_s.
#include "guard/input_guard.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace kite::guard {
namespace {

constexpr std::uint64_t kMs = 1'000'000ULL;
constexpr std::uint64_t kS = 1'000'000'000ULL;

// A 100 Hz stream: sample k stamped 1000 s + k x 10 ms, received at 5 s + k x 10 ms.
struct Stream {
  std::uint64_t stamp(std::uint64_t k) const { return 1000 * kS + k * 10 * kMs; }
  std::uint64_t rx(std::uint64_t k) const { return 5 * kS + k * 10 * kMs; }
};

TEST(InputGuard, SettingsValidateNamesTheField) {
  EXPECT_EQ(GuardSettings{}.validate(), "");
  GuardSettings s;
  s.max_lead_s = -1.0;
  EXPECT_NE(s.validate().find("max_lead_s"), std::string::npos);
  s = GuardSettings{};
  s.epoch_samples = 1;
  EXPECT_NE(s.validate().find("epoch_samples"), std::string::npos);
}

TEST(InputGuard, FutureBurstIsRejectedAndTheStreamGoesOn) {
  for (bool with_rx : {true, false}) {
    InputGuard g;
    Stream st;
    std::uint64_t k = 0;
    for (; k < 100; ++k)
      ASSERT_EQ(g.check(st.stamp(k), k, with_rx ? st.rx(k) : 0), Verdict::kAccept);
    // Ten samples 10^6 s ahead, consistent among themselves (0.1 s of traffic).
    for (int i = 0; i < 10; ++i, ++k) {
      EXPECT_EQ(g.check(st.stamp(k) + 1'000'000 * kS, k, with_rx ? st.rx(k) : 0), Verdict::kFuture);
    }
    // The first real sample after the burst is accepted.
    EXPECT_EQ(g.check(st.stamp(k), k, with_rx ? st.rx(k) : 0), Verdict::kAccept);
    EXPECT_EQ(g.counts()[Reason::kFuture], 10U);
    EXPECT_EQ(g.counts().epochs, 0U);
  }
}

TEST(InputGuard, ReceiverClockBoundsTheLead) {
  InputGuard g;
  Stream st;
  for (std::uint64_t k = 0; k < 10; ++k)
    ASSERT_EQ(g.check(st.stamp(k), k, st.rx(k)), Verdict::kAccept);
  // 5 s ahead after 10 ms of receiver time: more than 0.5 s + 20 x 0.01 s.
  EXPECT_EQ(g.check(st.stamp(10) + 5 * kS, 510, st.rx(10)), Verdict::kFuture);
  // The same stamp after the receiver itself slept 5 s (SIGSTOP): plausible.
  EXPECT_EQ(g.check(st.stamp(10) + 5 * kS, 510, st.rx(10) + 5 * kS), Verdict::kAccept);
  // Without receive times the stream bound applies: 5 s is within max_jump_s.
  InputGuard h;
  h.check(st.stamp(0), 0);
  EXPECT_EQ(h.check(st.stamp(0) + 5 * kS, 500), Verdict::kAccept);
  EXPECT_EQ(h.check(st.stamp(0) + 60 * kS, 6500), Verdict::kFuture);
}

TEST(InputGuard, StaleAndSequenceJumps) {
  InputGuard g;
  Stream st;
  for (std::uint64_t k = 0; k < 10; ++k) g.check(st.stamp(k), k, st.rx(k));
  EXPECT_EQ(g.check(st.stamp(9), 9, st.rx(10)), Verdict::kStale);  // duplicate
  EXPECT_EQ(g.check(st.stamp(3), 3, st.rx(10)), Verdict::kStale);  // reordered
  // seq + 1000 with a 10 ms stamp step cannot be real.
  EXPECT_EQ(g.check(st.stamp(10), 1009, st.rx(10)), Verdict::kSeqJump);
  EXPECT_EQ(g.check(st.stamp(10), 10, st.rx(10)), Verdict::kAccept);
  // A publisher counter that restarts (seq back, stamp on): accepted.
  EXPECT_EQ(g.check(st.stamp(11), 1, st.rx(11)), Verdict::kAccept);
  EXPECT_EQ(g.counts()[Reason::kStale], 2U);
  EXPECT_EQ(g.counts()[Reason::kSeqJump], 1U);
  EXPECT_EQ(g.counts().total(), 3U);
}

TEST(InputGuard, RestartedSenderIsANewEpoch) {
  GuardSettings s;
  InputGuard g(s);
  Stream st;
  std::uint64_t k = 0;
  for (; k < 100; ++k) g.check(st.stamp(k), k, st.rx(k));
  // The sender restarts: stamps from 0 again. Rejected as stale until epoch_samples samples
  // spanning epoch_span_s continue each other.
  int rejected = 0;
  Verdict v = Verdict::kStale;
  for (std::uint64_t j = 0; j < 200 && v != Verdict::kNewEpoch; ++j, ++k) {
    v = g.check(j * 10 * kMs, j, st.rx(k));
    if (v != Verdict::kNewEpoch) {
      EXPECT_EQ(v, Verdict::kStale);
      ++rejected;
    }
  }
  EXPECT_EQ(v, Verdict::kNewEpoch);
  EXPECT_EQ(rejected, static_cast<int>(s.epoch_span_s / 0.01 + 0.5));
  EXPECT_EQ(g.counts().epochs, 1U);
}

TEST(InputGuard, ForgedSamplesMixedIntoTheStreamNeverMakeAnEpoch) {
  InputGuard g;
  Stream st;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    ASSERT_EQ(g.check(st.stamp(k), k, st.rx(k)), Verdict::kAccept) << k;
    // A consistent forged stream 10^6 s ahead, one forged sample per real one.
    ASSERT_EQ(g.check(st.stamp(k) + 1'000'000 * kS, k, st.rx(k)), Verdict::kFuture) << k;
  }
  EXPECT_EQ(g.counts().epochs, 0U);
}

TEST(InputGuard, RejectLastRestoresTheReference) {
  InputGuard g;
  Stream st;
  g.check(st.stamp(0), 0, st.rx(0));
  // A sample with a plausible stamp but a NaN field: the core rejects it after the check.
  ASSERT_EQ(g.check(st.stamp(1), 1, st.rx(1)), Verdict::kAccept);
  g.reject_last(Reason::kNonFinite);
  EXPECT_EQ(g.last_stamp_ns(), st.stamp(0));
  EXPECT_EQ(g.check(st.stamp(1), 1, st.rx(1)), Verdict::kAccept);
  char buf[160];
  g.format(buf, sizeof buf);
  EXPECT_STREQ(buf, "future=0 stale=0 seq_jump=0 non_finite=1 out_of_range=0 epochs=0");
  EXPECT_EQ(g.format(buf, 8), 7);
  EXPECT_EQ(std::strlen(buf), 7U);
}

}  // namespace
}  // namespace kite::guard
