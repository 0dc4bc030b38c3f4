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
    case Reject::kCount:
      break;
  }
  return "unknown";
}

std::uint64_t Validator::rejected_total() const {
  std::uint64_t n = 0;
  for (std::size_t i = 1; i < counts_.size(); ++i) n += counts_[i];
  return n;
}

Reject Validator::accept(const std::uint8_t* data, std::size_t size, Sample* out) noexcept {
  auto reject = [this](Reject r) {
    ++counts_[static_cast<std::size_t>(r)];
    return r;
  };
  if (data == nullptr || size != kFrameSize) return reject(Reject::kLength);
  if (get<std::uint16_t>(data) != kMagic) return reject(Reject::kBadMagic);
  if (data[2] != kVersion) return reject(Reject::kBadVersion);
  if (get<std::uint32_t>(data + 36) != frame_crc(data, 36)) return reject(Reject::kCrc);

  const auto seq = get<std::uint32_t>(data + 4);
  const auto stamp = get<std::uint64_t>(data + 8);
  const double el = counts_to_angle(get<std::int32_t>(data + 16));
  const double az = counts_to_angle(get<std::int32_t>(data + 20));
  const auto len = static_cast<double>(get<float>(data + 24));
  const auto force = static_cast<double>(get<float>(data + 28));
  const auto reel = static_cast<double>(get<float>(data + 32));
  if (!std::isfinite(len) || !std::isfinite(force) || !std::isfinite(reel)) {
    return reject(Reject::kNotFinite);
  }
  const RangeLimits& l = limits_;
  if (el < l.elevation_min_rad || el > l.elevation_max_rad ||
      std::abs(az) > l.azimuth_abs_max_rad || len < l.line_length_min_m ||
      len > l.line_length_max_m || force < l.line_force_min_n || force > l.line_force_max_n ||
      std::abs(reel) > l.reel_speed_abs_max_mps) {
    return reject(Reject::kRange);
  }
  std::uint32_t lost = 0;
  if (have_last_) {
    // Serial arithmetic on the wrapping u32 sequence (RFC 1982 style).
    const auto diff = static_cast<std::int32_t>(seq - last_seq_);
    if (diff == 0) return reject(Reject::kDuplicate);
    if (diff < 0) return reject(Reject::kReordered);
    if (stamp <= last_stamp_ns_) return reject(Reject::kStamp);
    lost = static_cast<std::uint32_t>(diff - 1);
  }
  have_last_ = true;
  last_seq_ = seq;
  last_stamp_ns_ = stamp;
  ++accepted_;
  lost_ += lost;
  out->seq = seq;
  out->stamp_ns = stamp;
  out->elevation_rad = el;
  out->azimuth_rad = az;
  out->line_length_m = len;
  out->line_force_n = force;
  out->reel_speed_mps = reel;
  out->lost_before = lost;
  return Reject::kNone;
}

}  // namespace kite::hwlink
