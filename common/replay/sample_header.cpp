#include "replay/sample_header.hpp"

#include <cstring>

namespace kite::replay {
namespace {

uint64_t load_u64(const uint8_t* p, bool little) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) {
    const int shift = little ? 8 * i : 8 * (7 - i);
    v |= static_cast<uint64_t>(p[i]) << shift;
  }
  return v;
}

}  // namespace

bool same_except_publish_stamp(const uint8_t* a, size_t na, const uint8_t* b, size_t nb) {
  if (na != nb) return false;
  if (na < kPublishStampOffset + kPublishStampSize) return std::memcmp(a, b, na) == 0;
  return std::memcmp(a, b, kPublishStampOffset) == 0 &&
         std::memcmp(a + kPublishStampOffset + kPublishStampSize,
                     b + kPublishStampOffset + kPublishStampSize,
                     na - kPublishStampOffset - kPublishStampSize) == 0;
}

bool read_header(const uint8_t* data, size_t size, uint64_t* stamp_ns, uint64_t* seq,
                 uint64_t* publish_ns) {
  if (size < kPublishStampOffset + kPublishStampSize) return false;
  if (data[0] != 0x00 || (data[1] != 0x00 && data[1] != 0x01)) return false;  // CDR_BE/CDR_LE
  const bool little = data[1] == 0x01;
  if (stamp_ns != nullptr) *stamp_ns = load_u64(data + 4, little);
  if (seq != nullptr) *seq = load_u64(data + 12, little);
  if (publish_ns != nullptr) *publish_ns = load_u64(data + kPublishStampOffset, little);
  return true;
}

}  // namespace kite::replay
