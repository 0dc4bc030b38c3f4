// The Header every project sample starts with, read from its serialized form (XCDR1, the
// 4-byte encapsulation header then stamp_ns, seq, publish_stamp_ns: idl/common.idl), for
// the recorder and the replay. No DDS.
#pragma once

#include <cstddef>
#include <cstdint>

namespace kite::replay {

// Offset of header.publish_stamp_ns in a serialized sample (encapsulation 4 + stamp_ns 8
// + seq 8), and its size.
inline constexpr size_t kPublishStampOffset = 20;
inline constexpr size_t kPublishStampSize = 8;

// Equal payloads except for header.publish_stamp_ns (wall-clock diagnostics, DESIGN
// rule 2: it never feeds an algorithm, so a replay cannot and need not reproduce it).
bool same_except_publish_stamp(const uint8_t* a, size_t na, const uint8_t* b, size_t nb);

// Reads header fields from a serialized sample (little- or big-endian XCDR1).
// False if the payload is too short or its encapsulation is not XCDR1.
bool read_header(const uint8_t* data, size_t size, uint64_t* stamp_ns, uint64_t* seq,
                 uint64_t* publish_ns);

}  // namespace kite::replay
