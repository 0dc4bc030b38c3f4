// Round trip of the link's conversions: sim sample -> frame -> bytes -> validator ->
// cascade measurement, equal to the sample within the frame's quantisation.
#include "hwlink/convert.hpp"
#include "hwlink/validator.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace kite::hwlink {
namespace {

TEST(Convert, SampleToFrameToMeasurementRoundTrip) {
  Validator v;
  for (int i = 0; i < 50; ++i) {
    sim::SensorSample s;
    s.sequence = static_cast<std::uint32_t>(i);
    s.stamp_ns = 10000000LL * i;
    s.theta_rad = 0.1 + 0.03 * i;
    s.phi_rad = -0.7 + 0.029 * i;
    s.r_m = 124.0 + 0.37 * i;
    s.force_n = 2500.0 + 13.1 * i;
    s.reel_speed_mps = -0.5 + 0.05 * i;
    const std::uint64_t offset = 1700000000000000000ULL;
    const Frame f = to_frame(s, offset);
    const Bytes b = encode(f);
    Sample out;
    const auto rx = offset + static_cast<std::uint64_t>(s.stamp_ns);
    ASSERT_EQ(v.accept(b.data(), b.size(), rx, &out), Reject::kNone) << i;
    cascade::MeasurementMsg m;
    m.theta_valid = false;
    to_measurement(out, 1000 + i, &m);
    EXPECT_EQ(m.header.stamp_ns, offset + static_cast<std::uint64_t>(s.stamp_ns));
    EXPECT_EQ(m.header.seq, static_cast<std::uint64_t>(1000 + i));
    EXPECT_EQ(m.frame_seq, s.sequence);
    const double count = 2.0 * M_PI / kCountsPerRev;
    EXPECT_NEAR(m.theta, s.theta_rad, count / 2 + 1e-15);
    EXPECT_NEAR(m.phi, s.phi_rad, count / 2 + 1e-15);
    EXPECT_NEAR(m.r, s.r_m, 1e-4);
    EXPECT_NEAR(m.line_force, s.force_n, 1e-3);
    EXPECT_NEAR(m.reel_speed, s.reel_speed_mps, 1e-6);
    EXPECT_TRUE(m.theta_valid && m.phi_valid && m.r_valid && m.line_force_valid &&
                m.reel_speed_valid);
  }
}

}  // namespace
}  // namespace kite::hwlink
