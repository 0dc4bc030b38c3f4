// libFuzzer target: the MCAP reader (mcap::McapReader) on an in-memory file, strict and
// lenient, summary and linear scan, both read orders, then verify() (which decodes every
// payload with its channel's omgidl schema: the IDL parser and the CDR decoder too).
// Bad input must give a Status, never a crash, a sanitizer report or a hang; a message handed
// out with a channel the reader does not list, or bytes outside its buffer, is a crash (__builtin_trap).
// Small caps on chunk and record sizes keep one input's allocations small.
#include "mcap/reader.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  for (int mode = 0; mode < 4; ++mode) {
    kite::mcap::ReaderOptions o;
    o.allow_partial = (mode & 1) != 0;
    o.use_summary = (mode & 2) == 0;
    o.max_chunk_bytes = 1 << 20;
    o.max_record_bytes = 1 << 20;
    kite::mcap::McapReader r;
    if (!r.open_bytes(std::vector<std::uint8_t>(data, data + size), o).ok() && !o.allow_partial) {
      continue;
    }
    std::uint64_t n = 0;
    unsigned sum = 0;
    const auto order =
        (mode & 2) != 0 ? kite::mcap::ReadOrder::kLogTime : kite::mcap::ReadOrder::kFile;
    (void)r.read_messages(
        [&](const kite::mcap::MessageView& m) {
          if (m.channel != nullptr && r.channels().count(m.channel_id) == 0) __builtin_trap();
          if (m.size > 0 && m.data == nullptr) __builtin_trap();
          for (std::uint64_t i = 0; i < m.size; ++i) sum += m.data[i];  // ASan checks the view
          return ++n < 100000;
        },
        order);
    (void)r.verify();
    if (sum == 0xFFFFFFFFu) return 1;  // keeps the loop over the bytes
  }
  return 0;
}
