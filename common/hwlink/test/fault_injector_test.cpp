// The sender's fault injector against the receiver's validator: each fault does what it
// says on the wire, and the receiver's counts show it.
#include "hwlink/fault_injector.hpp"
#include "hwlink/validator.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

namespace kite::hwlink {
namespace {

constexpr double kTs = 0.01;
constexpr std::uint64_t kPeriodNs = 10000000;

Frame good(std::int64_t tick) {
  Frame f;
  f.seq = static_cast<std::uint32_t>(tick);
  f.stamp_ns = 1700000000ULL * 1000000000ULL + static_cast<std::uint64_t>(tick) * kPeriodNs;
  f.elevation_counts = angle_to_counts(0.5);
  f.line_length_m = 120.0F;
  f.line_force_n = 3000.0F;
  return f;
}

struct Flight {
  Validator v;
  std::uint64_t accepted_after = 0;  // accepted frames from the fault on
  std::uint64_t longest_gap_ns = 0;
  std::uint32_t last_seq = 0;
};

// Sends ticks 1..n through the injector into a validator; the receiver's clock is the
// tick time (no latency).
Flight fly(FaultInjector& inj, std::int64_t n, std::int64_t fault_tick) {
  Flight r;
  for (std::int64_t k = 1; k <= n; ++k) {
    const auto& t = inj.apply(k, good(k));
    for (std::size_t i = 0; i < t.n; ++i) {
      Sample s;
      const auto rx = static_cast<std::uint64_t>(k) * kPeriodNs;
      if (r.v.accept(t.out[i].bytes.data(), t.out[i].size, rx, &s) == Reject::kNone) {
        if (k >= fault_tick) ++r.accepted_after;
        r.last_seq = s.seq;
      }
    }
  }
  r.longest_gap_ns = r.v.sync().longest_gap_ns();
  return r;
}

TEST(FaultInjector, ParsesAndRangeChecks) {
  LinkFaultSpec f;
  std::string e;
  ASSERT_TRUE(parse_link_fault("restart@12.5", kTs, &f, &e)) << e;
  EXPECT_EQ(f.kind, LinkFault::kRestart);
  EXPECT_DOUBLE_EQ(f.at_s, 12.5);
  EXPECT_TRUE(parse_link_fault("forged_future@0", kTs, &f, &e));
  EXPECT_TRUE(parse_link_fault("replay@4", kTs, &f, &e));
  for (const char* bad : {"restart", "bogus@3", "restart@", "restart@abc", "restart@-1",
                          "restart@1e9", "restart@nan", "replay@3.9", "@5"}) {
    e.clear();
    EXPECT_FALSE(parse_link_fault(bad, kTs, &f, &e)) << bad;
    EXPECT_NE(e.find(bad), std::string::npos) << "the error names the culprit: " << e;
  }
}

TEST(FaultInjector, CorruptBurstRejectsEachKindOnce) {
  FaultInjector inj(kTs, 1.0);
  const Flight r = fly(inj, 300, 0);
  for (auto k : {Reject::kCrc, Reject::kLength, Reject::kNotFinite, Reject::kRange,
                 Reject::kDuplicate, Reject::kReordered}) {
    EXPECT_EQ(r.v.rejected(k), 1U) << to_string(k);
  }
  EXPECT_EQ(r.v.rejected_total(), 6U);
  EXPECT_EQ(r.v.accepted(), 299U);  // the older frame of the reordered pair is not
}

TEST(FaultInjector, ForgedFutureFrameIsRejectedAndTheStreamGoesOn) {
  FaultInjector inj(kTs, -1.0);
  ASSERT_TRUE(inj.add({LinkFault::kForgedFuture, 2.0}));
  const Flight r = fly(inj, 400, 200);
  EXPECT_EQ(r.v.rejected(Reject::kJump), 1U);
  EXPECT_EQ(r.v.rejected_total(), 1U);
  EXPECT_EQ(r.accepted_after, 201U);
  EXPECT_EQ(r.longest_gap_ns, kPeriodNs);
}

TEST(FaultInjector, RestartStartsTheSequenceAgainAndIsAdopted) {
  FaultInjector inj(kTs, -1.0);
  ASSERT_TRUE(inj.add({LinkFault::kRestart, 2.0}));
  const auto& t = inj.apply(200, good(200));
  ASSERT_EQ(t.n, 1U);
  Sample s;
  ASSERT_EQ(decode(t.out[0].bytes.data(), t.out[0].size, {}, &s), Reject::kNone);
  EXPECT_EQ(s.seq, 0U);
  EXPECT_EQ(s.stamp_ns, good(200).stamp_ns) << "stamps continue";

  FaultInjector inj2(kTs, -1.0);
  ASSERT_TRUE(inj2.add({LinkFault::kRestart, 2.0}));
  const Flight r = fly(inj2, 400, 200);
  EXPECT_EQ(r.v.sync().epochs(), 1U);
  EXPECT_EQ(r.last_seq, 200U);
  const auto n = static_cast<std::uint64_t>(LinkSettings{}.resync_frames);
  EXPECT_EQ(r.accepted_after, 201U - (n - 1));
  EXPECT_EQ(r.longest_gap_ns, n * kPeriodNs);
}

TEST(FaultInjector, ReplayedStreamIsRejectedWithoutBlinding) {
  FaultInjector inj(kTs, -1.0);
  ASSERT_TRUE(inj.add({LinkFault::kReplay, 5.0}));
  // The replayed frames are the ones of 4 s earlier.
  for (std::int64_t k = 1; k < 500; ++k) inj.apply(k, good(k));
  const auto& t = inj.apply(500, good(500));
  ASSERT_EQ(t.n, 2U);
  Sample s;
  ASSERT_EQ(decode(t.out[0].bytes.data(), t.out[0].size, {}, &s), Reject::kNone);
  EXPECT_EQ(s.seq, 100U);

  FaultInjector inj2(kTs, -1.0);
  ASSERT_TRUE(inj2.add({LinkFault::kReplay, 5.0}));
  const Flight r = fly(inj2, 800, 500);
  EXPECT_EQ(r.v.rejected_total(), 100U);
  EXPECT_EQ(r.accepted_after, 301U);
  EXPECT_EQ(r.longest_gap_ns, kPeriodNs);
  EXPECT_EQ(r.v.sync().epochs(), 0U);
}

}  // namespace
}  // namespace kite::hwlink
