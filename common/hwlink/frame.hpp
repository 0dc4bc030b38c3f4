// The ground hardware link: one binary frame per sensor sample, 100 Hz, standing in for
// the serial link of the paper's hardware-in-the-loop set-up (section 4). In simulation
// kite_sim sends these as UDP datagrams on loopback; sensor_acquisition validates them.
// Format (docs/hardware-link.md), little-endian, 40 bytes:
//
//   off size field
//   0   2    magic 0x4B46 ("FK" on the wire)
//   2   1    version (kVersion)
//   3   1    flags (bit 0: winch brake engaged; others 0)
//   4   4    sequence number, u32, +1 per frame, wraps
//   8   8    sensor stamp [ns] of the sampling instant, u64
//   16  4    elevation encoder, i32 counts, kCountsPerRev per revolution, 0 = horizon
//   20  4    azimuth encoder, i32 counts, 0 = wind direction, positive towards +y
//   24  4    line length [m], float32
//   28  4    line force [N], float32
//   32  4    reel-out speed [m/s], float32 (positive = reel out)
//   36  4    CRC-32 (zlib polynomial) of bytes 0..35
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace kite::hwlink {

constexpr std::uint16_t kMagic = 0x4B46;
constexpr std::uint8_t kVersion = 1;
constexpr std::size_t kFrameSize = 40;
constexpr std::int32_t kCountsPerRev = 1 << 20;  // ~6 urad per count

struct Frame {
  std::uint8_t flags = 0;
  std::uint32_t seq = 0;
  std::uint64_t stamp_ns = 0;
  std::int32_t elevation_counts = 0;
  std::int32_t azimuth_counts = 0;
  float line_length_m = 0.0F;
  float line_force_n = 0.0F;
  float reel_speed_mps = 0.0F;
};

using Bytes = std::array<std::uint8_t, kFrameSize>;

// Serialises a frame and appends its CRC.
Bytes encode(const Frame& f);

// CRC-32 (zlib) of n bytes, as stored in the last field of a frame.
std::uint32_t frame_crc(const std::uint8_t* data, std::size_t n);

// Angle <-> encoder counts (round to nearest count).
std::int32_t angle_to_counts(double rad);
double counts_to_angle(std::int32_t counts);

// Why a frame was rejected. The first six are checks of the datagram alone (decode()), the
// others of the frame against the stream (StreamSync, validator.hpp).
enum class Reject : std::uint8_t {
  kNone = 0,
  kLength,      // datagram size != kFrameSize
  kBadMagic,    // wrong magic
  kBadVersion,  // unsupported version
  kCrc,         // CRC mismatch
  kNotFinite,   // NaN or infinity in a float field
  kRange,       // a value outside its physical range (RangeLimits)
  kDuplicate,   // sequence number equal to the last accepted one
  kReordered,   // sequence number older than the last accepted one, within the gap bound
  kStamp,       // sensor stamp not increasing, or less than the sequence step allows
  kJump,        // sequence or stamp step beyond the gap bound (LinkSettings::max_gap_s)
  kClock,       // stamp step disagrees with the receiver's clock (clock_tolerance_s)
  kResync,      // a frame of a new lineage, held until resync_frames consistent frames
  kCount
};
const char* to_string(Reject r);
constexpr std::size_t kRejectCount = static_cast<std::size_t>(Reject::kCount);

// Physical ranges outside which a value is a sensor fault, not a measurement.
struct RangeLimits {
  double elevation_min_rad = -0.2;
  double elevation_max_rad = 1.75;
  double azimuth_abs_max_rad = 1.75;
  double line_length_min_m = 1.0;
  double line_length_max_m = 2000.0;
  double line_force_min_n = -100.0;
  double line_force_max_n = 1.0e6;
  double reel_speed_abs_max_mps = 30.0;
};

// A validated sample in SI units.
struct Sample {
  std::uint32_t seq = 0;
  std::uint64_t stamp_ns = 0;
  double elevation_rad = 0.0;
  double azimuth_rad = 0.0;
  double line_length_m = 0.0;
  double line_force_n = 0.0;
  double reel_speed_mps = 0.0;
  std::uint32_t lost_before = 0;  // frames missing between the previous accepted one and this
  bool new_epoch = false;         // first frame of an adopted new lineage (sender restart)
};

// The checks of one datagram on its own (length, magic, version, CRC, finiteness, ranges),
// in that order; fills *out (lost_before = 0) when they pass. Stateless, noexcept, no
// allocation: the fuzzing target of the link.
Reject decode(const std::uint8_t* data, std::size_t size, const RangeLimits& limits,
              Sample* out) noexcept;

}  // namespace kite::hwlink
