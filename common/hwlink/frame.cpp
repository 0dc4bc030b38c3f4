#include "hwlink/frame.hpp"

#include <zlib.h>

#include <cmath>
#include <cstring>

namespace kite::hwlink {
namespace {

template <typename T>
void put(std::uint8_t* p, T v) {
  // Little-endian on the wire; the targets of this project are little-endian hosts, and
  // the static_assert below keeps it honest.
  static_assert(sizeof(T) <= 8);
  std::memcpy(p, &v, sizeof(T));
}

template <typename T>
T get(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "frame codec assumes little-endian");

constexpr double kTwoPi = 2.0 * M_PI;

}  // namespace

std::uint32_t frame_crc(const std::uint8_t* data, std::size_t n) {
  return static_cast<std::uint32_t>(crc32(0L, data, static_cast<uInt>(n)));
}

Bytes encode(const Frame& f) {
  Bytes b{};
  put<std::uint16_t>(&b[0], kMagic);
  b[2] = kVersion;
  b[3] = f.flags;
  put<std::uint32_t>(&b[4], f.seq);
  put<std::uint64_t>(&b[8], f.stamp_ns);
  put<std::int32_t>(&b[16], f.elevation_counts);
  put<std::int32_t>(&b[20], f.azimuth_counts);
  put<float>(&b[24], f.line_length_m);
  put<float>(&b[28], f.line_force_n);
  put<float>(&b[32], f.reel_speed_mps);
  put<std::uint32_t>(&b[36], frame_crc(b.data(), 36));
  return b;
}

std::int32_t angle_to_counts(double rad) {
  return static_cast<std::int32_t>(std::lround(rad / kTwoPi * kCountsPerRev));
}

double counts_to_angle(std::int32_t counts) {
  return static_cast<double>(counts) * kTwoPi / kCountsPerRev;
}

const char* to_string(Reject r) {
  switch (r) {
    case Reject::kNone:
      return "none";
    case Reject::kLength:
      return "length";
    case Reject::kBadMagic:
      return "magic";
    case Reject::kBadVersion:
      return "version";
    case Reject::kCrc:
      return "crc";
    case Reject::kNotFinite:
      return "not_finite";
    case Reject::kRange:
      return "range";
    case Reject::kDuplicate:
      return "duplicate";
    case Reject::kReordered:
      return "reordered";
    case Reject::kStamp:
      return "stamp";
    case Reject::kJump:
      return "jump";
    case Reject::kClock:
      return "clock";
    case Reject::kResync:
      return "resync";
    case Reject::kCount:
      break;
  }
  return "unknown";
}

Reject decode(const std::uint8_t* data, std::size_t size, const RangeLimits& l,
              Sample* out) noexcept {
  if (data == nullptr || size != kFrameSize) return Reject::kLength;
  if (get<std::uint16_t>(data) != kMagic) return Reject::kBadMagic;
  if (data[2] != kVersion) return Reject::kBadVersion;
  if (get<std::uint32_t>(data + 36) != frame_crc(data, 36)) return Reject::kCrc;

  const double el = counts_to_angle(get<std::int32_t>(data + 16));
  const double az = counts_to_angle(get<std::int32_t>(data + 20));
  const auto len = static_cast<double>(get<float>(data + 24));
  const auto force = static_cast<double>(get<float>(data + 28));
  const auto reel = static_cast<double>(get<float>(data + 32));
  if (!std::isfinite(len) || !std::isfinite(force) || !std::isfinite(reel)) {
    return Reject::kNotFinite;
  }
  if (el < l.elevation_min_rad || el > l.elevation_max_rad ||
      std::abs(az) > l.azimuth_abs_max_rad || len < l.line_length_min_m ||
      len > l.line_length_max_m || force < l.line_force_min_n || force > l.line_force_max_n ||
      std::abs(reel) > l.reel_speed_abs_max_mps) {
    return Reject::kRange;
  }
  out->seq = get<std::uint32_t>(data + 4);
  out->stamp_ns = get<std::uint64_t>(data + 8);
  out->elevation_rad = el;
  out->azimuth_rad = az;
  out->line_length_m = len;
  out->line_force_n = force;
  out->reel_speed_mps = reel;
  out->lost_before = 0;
  out->new_epoch = false;
  return Reject::kNone;
}

}  // namespace kite::hwlink
