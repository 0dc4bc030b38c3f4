// libFuzzer target: the hardware-link validator (hwlink::Validator = decode() + StreamSync),
// the system's real untrusted input (docs/hardware-link.md).
//
// Input: a stream of datagrams, each "[ctl u8][rx step u16 LE][len u8][len bytes]":
//   rx step x 100 us advances the receiver's clock before the datagram;
//   ctl bit 0: the harness rewrites the CRC of a 40-byte datagram (so that the fuzzer
//   reaches the range checks and the stream synchroniser behind the CRC).
// Checked on every datagram, a violation is a crash (__builtin_trap): an accepted sample is
// finite and inside RangeLimits, decode() alone accepts it too, and the counters add up
// (accepted + rejected = datagrams seen).
#include "hwlink/frame.hpp"
#include "hwlink/validator.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace {

using kite::hwlink::RangeLimits;
using kite::hwlink::Reject;
using kite::hwlink::Sample;

void check(bool ok) {
  if (!ok) __builtin_trap();
}

bool inside(const Sample& s, const RangeLimits& l) {
  return std::isfinite(s.elevation_rad) && std::isfinite(s.azimuth_rad) &&
         std::isfinite(s.line_length_m) && std::isfinite(s.line_force_n) &&
         std::isfinite(s.reel_speed_mps) && s.elevation_rad >= l.elevation_min_rad &&
         s.elevation_rad <= l.elevation_max_rad &&
         std::fabs(s.azimuth_rad) <= l.azimuth_abs_max_rad &&
         s.line_length_m >= l.line_length_min_m && s.line_length_m <= l.line_length_max_m &&
         s.line_force_n >= l.line_force_min_n && s.line_force_n <= l.line_force_max_n &&
         std::fabs(s.reel_speed_mps) <= l.reel_speed_abs_max_mps;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const RangeLimits limits;
  kite::hwlink::Validator v(limits);
  std::uint64_t rx_ns = 1'000'000'000;
  std::uint64_t seen = 0;
  std::array<std::uint8_t, 256> buf{};
  std::size_t at = 0;
  while (at + 4 <= size) {
    const std::uint8_t ctl = data[at];
    const unsigned step = data[at + 1] | (static_cast<unsigned>(data[at + 2]) << 8);
    std::size_t n = data[at + 3];
    at += 4;
    if (n > size - at) n = size - at;
    std::memcpy(buf.data(), data + at, n);
    at += n;
    if ((ctl & 1) != 0 && n == kite::hwlink::kFrameSize) {
      const std::uint32_t crc = kite::hwlink::frame_crc(buf.data(), kite::hwlink::kFrameSize - 4);
      for (int b = 0; b < 4; ++b)
        buf[36 + static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(crc >> (8 * b));
    }
    rx_ns += static_cast<std::uint64_t>(step) * 100'000;
    Sample s;
    const Reject r = v.accept(buf.data(), n, rx_ns, &s);
    ++seen;
    if (r == Reject::kNone) {
      check(inside(s, limits));
      Sample alone;
      check(kite::hwlink::decode(buf.data(), n, limits, &alone) == Reject::kNone);
      check(alone.seq == s.seq && alone.stamp_ns == s.stamp_ns);
    }
    check(v.accepted() + v.rejected_total() == seen);
  }
  return 0;
}
