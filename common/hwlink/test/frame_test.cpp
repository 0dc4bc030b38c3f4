#include "hwlink/frame.hpp"
#include "hwlink/validator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace kite::hwlink {
namespace {

Frame good(std::uint32_t seq) {
  Frame f;
  f.seq = seq;
  f.stamp_ns = 1'000'000'000ULL + seq * 10'000'000ULL;
  f.elevation_counts = angle_to_counts(0.6);
  f.azimuth_counts = angle_to_counts(-0.3);
  f.line_length_m = 150.25F;
  f.line_force_n = 4200.0F;
  f.reel_speed_mps = 0.4F;
  return f;
}

// Restores a valid CRC after tampering with a field, so that the check under test is reached.
void fix_crc(Bytes* b) {
  const std::uint32_t c = frame_crc(b->data(), 36);
  std::memcpy(b->data() + 36, &c, 4);
}

TEST(HwLink, RoundTripConvertsToSi) {
  Validator v;
  Sample s;
  const Bytes b = encode(good(7));
  ASSERT_EQ(v.accept(b.data(), b.size(), &s), Reject::kNone);
  EXPECT_EQ(s.seq, 7U);
  EXPECT_NEAR(s.elevation_rad, 0.6, 1e-5);
  EXPECT_NEAR(s.azimuth_rad, -0.3, 1e-5);
  EXPECT_NEAR(s.line_length_m, 150.25, 1e-4);
  EXPECT_EQ(v.accepted(), 1U);
}

TEST(HwLink, RejectsEachCorruptionByReason) {
  Validator v;
  Sample s;
  Bytes b = encode(good(1));
  ASSERT_EQ(v.accept(b.data(), b.size(), &s), Reject::kNone);

  Bytes crc = encode(good(2));
  crc[17] ^= 0x01;
  EXPECT_EQ(v.accept(crc.data(), crc.size(), &s), Reject::kCrc);
  const Bytes trunc = encode(good(2));
  EXPECT_EQ(v.accept(trunc.data(), kFrameSize - 3, &s), Reject::kLength);
  Bytes magic = encode(good(2));
  magic[0] = 0;
  fix_crc(&magic);
  EXPECT_EQ(v.accept(magic.data(), magic.size(), &s), Reject::kBadMagic);
  Bytes ver = encode(good(2));
  ver[2] = 9;
  fix_crc(&ver);
  EXPECT_EQ(v.accept(ver.data(), ver.size(), &s), Reject::kBadVersion);
  Frame nan = good(2);
  nan.line_force_n = std::numeric_limits<float>::quiet_NaN();
  const Bytes bn = encode(nan);
  EXPECT_EQ(v.accept(bn.data(), bn.size(), &s), Reject::kNotFinite);
  Frame range = good(2);
  range.elevation_counts = angle_to_counts(2.5);
  const Bytes br = encode(range);
  EXPECT_EQ(v.accept(br.data(), br.size(), &s), Reject::kRange);
  const Bytes dup = encode(good(1));
  EXPECT_EQ(v.accept(dup.data(), dup.size(), &s), Reject::kDuplicate);
  const Bytes old = encode(good(0));
  EXPECT_EQ(v.accept(old.data(), old.size(), &s), Reject::kReordered);
  Frame stale = good(3);
  stale.stamp_ns = good(1).stamp_ns;
  const Bytes bs = encode(stale);
  EXPECT_EQ(v.accept(bs.data(), bs.size(), &s), Reject::kStamp);

  for (auto r :
       {Reject::kCrc, Reject::kLength, Reject::kBadMagic, Reject::kBadVersion, Reject::kNotFinite,
        Reject::kRange, Reject::kDuplicate, Reject::kReordered, Reject::kStamp}) {
    EXPECT_EQ(v.rejected(r), 1U) << to_string(r);
  }
  EXPECT_EQ(v.rejected_total(), 9U);
  // Nothing rejected changed the state: the next good frame is accepted as seq 2.
  const Bytes next = encode(good(2));
  ASSERT_EQ(v.accept(next.data(), next.size(), &s), Reject::kNone);
  EXPECT_EQ(s.lost_before, 0U);
}

TEST(HwLink, CountsGapsAndHandlesWrap) {
  Validator v;
  Sample s;
  Frame a = good(0);
  a.seq = 0xFFFFFFFEU;
  Bytes b = encode(a);
  ASSERT_EQ(v.accept(b.data(), b.size(), &s), Reject::kNone);
  Frame c = good(5);
  c.seq = 2;  // wrapped: 0xFFFFFFFF, 0, 1 lost
  b = encode(c);
  ASSERT_EQ(v.accept(b.data(), b.size(), &s), Reject::kNone);
  EXPECT_EQ(s.lost_before, 3U);
  EXPECT_EQ(v.lost(), 3U);
}

TEST(HwLink, EncoderResolution) {
  for (double a = -1.5; a < 1.5; a += 0.01) {
    EXPECT_NEAR(counts_to_angle(angle_to_counts(a)), a, M_PI / kCountsPerRev + 1e-15);
  }
}

}  // namespace
}  // namespace kite::hwlink
