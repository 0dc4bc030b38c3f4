// Fixed sequences of frames through the Validator (decode + StreamSync), with the
// receiver's clock given per frame: forged frames, a sender restart, a replayed stream,
// the u32 wrap, garbage, a stalled sender (docs/hardware-link.md, "Resynchronisation").
#include "hwlink/validator.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

namespace kite::hwlink {
namespace {

constexpr std::uint64_t kMs = 1000000;
constexpr std::uint64_t kS = 1000 * kMs;
constexpr std::uint64_t kPeriod = 10 * kMs;

Frame frame(std::uint32_t seq, std::uint64_t stamp_ns) {
  Frame f;
  f.seq = seq;
  f.stamp_ns = stamp_ns;
  f.elevation_counts = angle_to_counts(0.6);
  f.azimuth_counts = angle_to_counts(-0.3);
  f.line_length_m = 150.0F;
  f.line_force_n = 4000.0F;
  f.reel_speed_mps = 0.4F;
  return f;
}

// A sender at 100 Hz whose clock runs 5000 s ahead of the receiver's (the clocks need not
// agree, only their rates), received 0.3 ms after sending.
class Link : public ::testing::Test {
 protected:
  static constexpr std::uint64_t kSenderOffset = 5000 * kS;
  static constexpr std::uint64_t kLatency = 300000;

  Reject send(std::uint32_t seq, std::uint64_t sampled_rx_ns, Sample* s = nullptr) {
    return send_at(seq, sampled_rx_ns + kSenderOffset, sampled_rx_ns + kLatency, s);
  }
  Reject send_at(std::uint32_t seq, std::uint64_t stamp, std::uint64_t rx, Sample* s = nullptr) {
    Sample tmp;
    const Bytes b = encode(frame(seq, stamp));
    return v.accept(b.data(), b.size(), rx, s != nullptr ? s : &tmp);
  }
  // n genuine frames from (seq, time); returns how many were accepted.
  int run(std::uint32_t seq, std::uint64_t t, int n) {
    int ok = 0;
    for (int i = 0; i < n; ++i) {
      ok += send(seq + static_cast<std::uint32_t>(i),
                 t + static_cast<std::uint64_t>(i) * kPeriod) == Reject::kNone;
    }
    return ok;
  }

  Validator v{RangeLimits{}, LinkSettings{}};
};

TEST_F(Link, SteadyStreamIsAcceptedAndCountsNothing) {
  EXPECT_EQ(run(0, 1 * kS, 500), 500);
  EXPECT_EQ(v.rejected_total(), 0U);
  EXPECT_EQ(v.lost(), 0U);
  EXPECT_EQ(v.sync().epochs(), 0U);
  EXPECT_LE(v.sync().longest_gap_ns(), kPeriod);
}

TEST_F(Link, ForgedFutureFrameIsRejectedWithoutBlinding) {
  ASSERT_EQ(run(0, 1 * kS, 100), 100);
  const std::uint64_t t = 1 * kS + 100 * kPeriod;
  // seq +1000, stamp +1000 s, correct CRC, just before the genuine frame 100.
  EXPECT_EQ(send_at(99 + 1000, t + kSenderOffset + 1000 * kS, t), Reject::kJump);
  EXPECT_EQ(run(100, t, 100), 100) << "the next genuine frame is accepted";
  EXPECT_EQ(v.rejected(Reject::kJump), 1U);
  EXPECT_EQ(v.sync().epochs(), 0U);
  // A forged frame within the sequence bound but with a stamp far ahead of the clock.
  const std::uint64_t t2 = t + 100 * kPeriod;
  EXPECT_EQ(send_at(200 + 5, t2 + kSenderOffset + 2 * kS, t2), Reject::kClock);
  EXPECT_EQ(run(200, t2, 10), 10);
  EXPECT_EQ(v.rejected_total(), 2U);
}

TEST_F(Link, ForgedOldFrameIsRejectedWithoutBlinding) {
  ASSERT_EQ(run(5000, 100 * kS, 100), 100);
  const std::uint64_t t = 100 * kS + 100 * kPeriod;
  EXPECT_EQ(send_at(5099 - 1000, t + kSenderOffset - 1000 * kS, t), Reject::kJump);
  // Within the sequence window: an old frame is "reordered", whatever its stamp.
  EXPECT_EQ(send_at(5050, t + kSenderOffset - 50 * kPeriod, t), Reject::kReordered);
  EXPECT_EQ(send_at(5099, t + kSenderOffset - kPeriod, t), Reject::kDuplicate);
  EXPECT_EQ(run(5100, t, 100), 100);
  EXPECT_EQ(v.rejected_total(), 3U);
}

TEST_F(Link, SenderRestartIsAdoptedAfterResyncFrames) {
  // The old sender ran 16 s; the new one starts again at 0, its stamps continue.
  ASSERT_EQ(run(0, 1 * kS, 1600), 1600);
  const std::uint64_t t = 1 * kS + 1600 * kPeriod;
  const int n = LinkSettings{}.resync_frames;
  Sample s;
  for (int i = 0; i < n - 1; ++i) {
    EXPECT_NE(send(static_cast<std::uint32_t>(i), t + static_cast<std::uint64_t>(i) * kPeriod),
              Reject::kNone)
        << i;
  }
  ASSERT_EQ(
      send(static_cast<std::uint32_t>(n - 1), t + static_cast<std::uint64_t>(n - 1) * kPeriod, &s),
      Reject::kNone)
      << "adopted on the resync_frames-th consistent frame";
  EXPECT_TRUE(s.new_epoch);
  EXPECT_EQ(s.seq, static_cast<std::uint32_t>(n - 1));
  EXPECT_EQ(v.sync().epochs(), 1U);
  EXPECT_EQ(v.rejected(Reject::kJump), 1U);  // the first frame of the new epoch
  EXPECT_EQ(v.rejected(Reject::kResync), static_cast<std::uint64_t>(n - 2));
  // The new epoch goes on normally.
  EXPECT_EQ(run(static_cast<std::uint32_t>(n), t + static_cast<std::uint64_t>(n) * kPeriod, 100),
            100);
  // Blind for resync_frames periods (the frames held while confirming).
  EXPECT_EQ(v.sync().longest_gap_ns(), static_cast<std::uint64_t>(n) * kPeriod);
}

TEST_F(Link, ShortRunThenRestartNearZero) {
  // Restart after 30 frames: the new frames look reordered at first.
  ASSERT_EQ(run(0, 1 * kS, 30), 30);
  const std::uint64_t t = 1 * kS + 30 * kPeriod;
  EXPECT_EQ(send(0, t), Reject::kReordered);
  const int n = LinkSettings{}.resync_frames;
  // seq 0 started the candidate; 1 .. n-2 confirm it, n-1 is adopted.
  EXPECT_EQ(run(1, t + kPeriod, 100), 100 - (n - 2));
  EXPECT_EQ(v.sync().epochs(), 1U);
}

TEST_F(Link, ReplayedOldStreamIsRejectedAndDoesNotBlind) {
  // A recorded stream of 4 s earlier, injected again alongside the live one, then alone
  // (the attacker keeps sending after the live sender paused for 1 s).
  ASSERT_EQ(run(0, 1 * kS, 600), 600);
  const std::uint64_t t = 1 * kS + 600 * kPeriod;
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t ti = t + static_cast<std::uint64_t>(i) * kPeriod;
    const std::uint32_t old = 200 + static_cast<std::uint32_t>(i);
    EXPECT_NE(send_at(old, kSenderOffset + 1 * kS + old * kPeriod, ti), Reject::kNone);
    EXPECT_EQ(send(600 + static_cast<std::uint32_t>(i), ti), Reject::kNone) << i;
  }
  EXPECT_EQ(v.sync().epochs(), 0U);
  // Old stream alone for 1 s (the live lineage is silent but fresh): still not adopted.
  const std::uint64_t t2 = t + 100 * kPeriod;
  for (int i = 0; i < 100; ++i) {
    const std::uint32_t old = 300 + static_cast<std::uint32_t>(i);
    EXPECT_NE(send_at(old, kSenderOffset + 1 * kS + old * kPeriod,
                      t2 + static_cast<std::uint64_t>(i) * kPeriod),
              Reject::kNone);
  }
  EXPECT_EQ(v.sync().epochs(), 0U);
  EXPECT_EQ(v.rejected_total(), 200U);
  // The live stream resumes after the 1 s pause: accepted at once (a gap within max_gap_s).
  const std::uint64_t t3 = t2 + 100 * kPeriod;
  EXPECT_EQ(send(800, t3), Reject::kNone);
  EXPECT_EQ(v.lost(), 100U);
}

TEST_F(Link, SequenceWrapsAround) {
  Sample s;
  const std::uint32_t start = 0xFFFFFFFFU - 49;
  ASSERT_EQ(run(start, 1 * kS, 100), 100);
  EXPECT_EQ(v.rejected_total(), 0U);
  // A gap of 3 frames after the wrap: counted, accepted at once.
  const std::uint64_t t = 1 * kS + 100 * kPeriod;
  ASSERT_EQ(send(start + 103, t + 3 * kPeriod, &s), Reject::kNone);
  EXPECT_EQ(s.lost_before, 3U);
  EXPECT_EQ(send(start + 102, t + 2 * kPeriod), Reject::kReordered);
}

TEST_F(Link, BurstOfGarbageChangesNothing) {
  ASSERT_EQ(run(0, 1 * kS, 100), 100);
  std::uint64_t x = 0x9E3779B97F4A7C15ULL;
  auto next = [&x] {  // xorshift64: a fixed, reproducible garbage sequence
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    return x;
  };
  const std::uint64_t t = 1 * kS + 100 * kPeriod;
  int genuine_ok = 0;
  for (int i = 0; i < 200; ++i) {
    const std::uint64_t ti = t + static_cast<std::uint64_t>(i) * kPeriod;
    for (int k = 0; k < 5; ++k) {
      // Random bytes (CRC fails) and random frames with a valid CRC.
      Bytes b{};
      for (auto& byte : b) byte = static_cast<std::uint8_t>(next());
      Sample s;
      EXPECT_NE(v.accept(b.data(), 1 + next() % kFrameSize, ti, &s), Reject::kNone);
      EXPECT_NE(v.accept(b.data(), b.size(), ti, &s), Reject::kNone);
      EXPECT_NE(send_at(static_cast<std::uint32_t>(next()), next(), ti), Reject::kNone);
    }
    genuine_ok += send(100 + static_cast<std::uint32_t>(i), ti) == Reject::kNone;
  }
  EXPECT_EQ(genuine_ok, 200);
  EXPECT_EQ(v.rejected_total(), 3000U);
  EXPECT_EQ(v.sync().epochs(), 0U);
}

TEST_F(Link, StalledSenderContinuesAtOnce) {
  ASSERT_EQ(run(0, 1 * kS, 100), 100);
  // 2 s of nothing, then the frames continue: as the same sequence (a paused sender) and
  // with the frames of the pause missing (a link outage).
  const std::uint64_t t = 1 * kS + 100 * kPeriod + 2 * kS;
  Sample s;
  ASSERT_EQ(send(100, t, &s), Reject::kNone);
  EXPECT_EQ(s.lost_before, 0U);
  ASSERT_EQ(send(101 + 200, t + 2 * kS + kPeriod, &s), Reject::kNone);
  EXPECT_EQ(s.lost_before, 200U);
  EXPECT_EQ(v.rejected_total(), 0U);
}

TEST_F(Link, OutageLongerThanMaxGapResynchronises) {
  ASSERT_EQ(run(0, 1 * kS, 100), 100);
  const std::uint64_t t = 1 * kS + 100 * kPeriod + 10 * kS;  // 10 s of nothing
  const int n = LinkSettings{}.resync_frames;
  EXPECT_EQ(send(100 + 1000, t), Reject::kJump);
  EXPECT_EQ(run(101 + 1000, t + kPeriod, 100), 100 - (n - 2));
  EXPECT_EQ(v.sync().epochs(), 1U);
}

TEST_F(Link, StaleFramesAfterAReceiverStallAreRejectedThenLiveOnesAccepted) {
  ASSERT_EQ(run(0, 1 * kS, 100), 100);
  // The receiver was stopped for 2 s: 200 frames queued, read at once, then live frames.
  const std::uint64_t t = 1 * kS + 100 * kPeriod;
  const std::uint64_t rx = t + 2 * kS;
  int accepted = 0;
  for (std::uint32_t i = 0; i < 200; ++i) {
    accepted += send_at(100 + i, t + i * kPeriod + kSenderOffset, rx) == Reject::kNone;
  }
  // Only those within clock_tolerance_s of the receiver's clock.
  const auto tol = static_cast<int>(LinkSettings{}.clock_tolerance_s / 0.01);
  EXPECT_NEAR(accepted, tol, 2);
  EXPECT_GT(v.rejected(Reject::kClock), 150U);
  EXPECT_EQ(run(300, rx, 50), 50);
}

TEST(LinkSettings, ValidateNamesTheKeyAndRange) {
  LinkSettings s;
  EXPECT_EQ(s.validate(), "");
  EXPECT_EQ(s.max_step_frames(), 300U);
  s.resync_frames = 1;
  EXPECT_NE(s.validate().find("resync_frames = 1: must be in [2, 100] frames"), std::string::npos)
      << s.validate();
  s = LinkSettings{};
  s.max_gap_s = 0.01;
  EXPECT_NE(s.validate().find("max_gap_s"), std::string::npos) << s.validate();
  s = LinkSettings{};
  s.clock_tolerance_s = 5.0;
  EXPECT_NE(s.validate().find("clock_tolerance_s = 5: must be < max_gap_s"), std::string::npos)
      << s.validate();
}

}  // namespace
}  // namespace kite::hwlink
