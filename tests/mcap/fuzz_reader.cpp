// libFuzzer target: the MCAP reader on arbitrary bytes, in strict and partial mode, both
// read orders, verify() and the damage report, and every message decoded through its
// channel's omgidl schema.
// Built and run by tests/mcap/fuzz.sh (clang -fsanitize=fuzzer,address,undefined).
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>

#include "mcap/cdr.hpp"
#include "mcap/reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace kite::mcap;
  for (int mode = 0; mode < 2; ++mode) {
    ReaderOptions o;
    o.allow_partial = mode == 1;
    o.use_summary = (size % 3) != 0;  // exercise both paths on every corpus entry
    o.max_chunk_bytes = 4u << 20;
    o.max_record_bytes = 1u << 20;
    McapReader r;
    if (!r.open_bytes(std::vector<uint8_t>(data, data + size), o).ok()) continue;
    if (mode == 1) {
      // The pre-scan of the tools (every chunk, every payload), then the report's text.
      r.verify();
      (void)r.damage_report().describe(r.channels());
    }
    std::map<uint16_t, std::unique_ptr<ChannelDecoder>> dec;
    uint64_t n = 0;
    r.read_messages(
        [&](const MessageView& m) {
          if (++n > 5000) return false;
          if (m.channel == nullptr || m.schema == nullptr) return true;
          auto it = dec.find(m.channel_id);
          if (it == dec.end()) {
            auto d = std::make_unique<ChannelDecoder>();
            if (!d->init(*m.schema, m.channel->message_encoding).ok()) d.reset();
            it = dec.emplace(m.channel_id, std::move(d)).first;
          }
          if (it->second) {
            Json j;
            it->second->decode(m.data, static_cast<size_t>(m.size), j);
          }
          return true;
        },
        mode == 0 ? ReadOrder::kFile : ReadOrder::kLogTime);
  }
  return 0;
}
