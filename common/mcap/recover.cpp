#include "mcap/recover.hpp"

#include <zlib.h>

#include <map>

#include "mcap/bytes.hpp"
#include "mcap/reader.hpp"

namespace kite::mcap {

Status recover(const std::string& in_path, const std::string& out_path,
               const WriterOptions& options, RecoverReport* report) {
  RecoverReport local;
  RecoverReport& rep = report != nullptr ? *report : local;
  rep = {};
  if (in_path == out_path) {
    return Status::error("recover: output must differ from input " + in_path);
  }
  McapReader reader;
  ReaderOptions ro;
  ro.use_summary = false;
  ro.allow_partial = true;
  Status s = reader.open(in_path, ro);
  if (!s.ok()) return s;
  for (const Status& p : reader.problems()) rep.problems.push_back(p.message);
  rep.chunks_salvaged = reader.scan_report().chunks_ok;
  rep.chunks_dropped = reader.scan_report().chunks_bad;
  rep.bytes_dropped = reader.file_size() - reader.scan_report().readable_end;

  McapWriter w;
  WriterOptions wo = options;
  wo.profile = reader.header().profile;
  s = w.open(out_path, wo);
  if (!s.ok()) return s;
  std::map<uint16_t, uint16_t> schema_map, channel_map;
  for (const auto& kv : reader.schemas()) {
    uint16_t id = w.add_schema(kv.second.name, kv.second.encoding, kv.second.data);
    if (id == 0) return w.last_error();
    schema_map[kv.first] = id;
  }
  for (const auto& kv : reader.channels()) {
    auto it = schema_map.find(kv.second.schema_id);
    uint16_t sid = it == schema_map.end() ? 0 : it->second;
    uint16_t id =
        w.add_channel(kv.second.topic, sid, kv.second.message_encoding, kv.second.metadata);
    if (id == 0) return w.last_error();
    channel_map[kv.first] = id;
  }
  for (const Metadata& md : reader.metadata()) {
    s = w.write_metadata(md.name, md.metadata);
    if (!s.ok()) return s;
  }
  Status werr;
  s = reader.read_messages([&](const MessageView& m) {
    auto it = channel_map.find(m.channel_id);
    if (it == channel_map.end()) return true;  // message on a channel never defined: lost
    werr = w.write(it->second, m.sequence, m.log_time, m.publish_time, m.data,
                   static_cast<size_t>(m.size));
    if (!werr.ok()) return false;
    ++rep.messages;
    if (m.chunk_offset == 0) ++rep.loose_messages;
    return true;
  });
  if (!s.ok()) return s;
  if (!werr.ok()) return werr;
  return w.close();
}

namespace {
std::string describe(const ChunkIndex& c) {
  return "chunk@" + std::to_string(c.chunk_start_offset) + " [" +
         std::to_string(c.message_start_time) + ".." + std::to_string(c.message_end_time) +
         "] len " + std::to_string(c.chunk_length) + " idxlen " +
         std::to_string(c.message_index_length) + " " + c.compression + " " +
         std::to_string(c.compressed_size) + "/" + std::to_string(c.uncompressed_size);
}
}  // namespace

Status check_file(const std::string& path, std::vector<std::string>& problems) {
  problems.clear();
  McapReader linear;
  ReaderOptions lo;
  lo.use_summary = false;
  lo.allow_partial = true;
  Status s = linear.open(path, lo);
  if (!s.ok()) return s;
  for (const Status& p : linear.problems()) problems.push_back(p.message);

  McapReader indexed;
  s = indexed.open(path);
  if (!s.ok()) {
    problems.push_back(s.message);
    return {};
  }
  for (const Status& p : indexed.problems()) problems.push_back("summary: " + p.message);
  if (!indexed.summary_used()) {
    problems.push_back("no usable summary section (run kite-mcap recover)");
  } else {
    if (indexed.schemas() != linear.schemas()) {
      problems.push_back("summary Schemas differ from the data section");
    }
    if (indexed.channels() != linear.channels()) {
      problems.push_back("summary Channels differ from the data section");
    }
    if (!(indexed.statistics() == linear.statistics())) {
      problems.push_back("summary Statistics differ from the counts in the data section");
    }
    if (indexed.chunk_indexes().size() != linear.chunk_indexes().size()) {
      problems.push_back("summary has " + std::to_string(indexed.chunk_indexes().size()) +
                         " ChunkIndexes, data section has " +
                         std::to_string(linear.chunk_indexes().size()) + " chunks");
    } else {
      for (size_t i = 0; i < indexed.chunk_indexes().size(); ++i) {
        if (!(indexed.chunk_indexes()[i] == linear.chunk_indexes()[i])) {
          problems.push_back("ChunkIndex " + std::to_string(i) + " differs: summary " +
                             describe(indexed.chunk_indexes()[i]) + " vs data " +
                             describe(linear.chunk_indexes()[i]));
        }
      }
    }
  }
  // Message indexes: every entry points at a Message of that channel with that log time,
  // and every message of the chunk is indexed.
  std::vector<uint8_t> records, raw;
  for (const ChunkIndex& ci : linear.chunk_indexes()) {
    if (!linear.load_chunk(ci.chunk_start_offset, records).ok()) continue;
    uint64_t indexed_entries = 0;
    for (const auto& kv : ci.message_index_offsets) {
      Status r = linear.read_raw(kv.second, kRecordPrefixSize, raw);
      if (!r.ok()) {
        problems.push_back(r.message);
        continue;
      }
      uint64_t len = bytes::get_u64_at(raw.data() + 1);
      if (raw[0] != static_cast<uint8_t>(Opcode::kMessageIndex) || len > (64ULL << 20) ||
          !linear.read_raw(kv.second + kRecordPrefixSize, len, raw).ok()) {
        problems.push_back(Status::at(kv.second, "bad MessageIndex record").message);
        continue;
      }
      bytes::Cursor c(raw.data(), raw.size());
      uint16_t ch = 0;
      uint32_t n = 0;
      if (!c.u16(ch) || !c.u32(n) || n % 16 != 0 || n > c.remaining() || ch != kv.first) {
        problems.push_back(Status::at(kv.second, "malformed MessageIndex record").message);
        continue;
      }
      for (uint32_t k = 0; k < n / 16; ++k) {
        uint64_t t = 0, o = 0;
        c.u64(t);
        c.u64(o);
        ++indexed_entries;
        if (o > records.size() || records.size() - o < kRecordPrefixSize + 22 ||
            records[o] != static_cast<uint8_t>(Opcode::kMessage) ||
            bytes::get_u16_at(records.data() + o + 9) != ch ||
            bytes::get_u64_at(records.data() + o + 15) != t) {
          problems.push_back(Status::at(kv.second, "MessageIndex entry " + std::to_string(k) +
                                                       " of channel " + std::to_string(ch) +
                                                       " does not point at its message")
                                 .message);
          break;
        }
      }
    }
    uint64_t in_chunk = 0;
    bytes::Cursor c(records.data(), records.size());
    while (c.remaining() >= kRecordPrefixSize) {
      uint8_t op = 0;
      uint64_t len = 0;
      c.u8(op);
      c.u64(len);
      if (op == static_cast<uint8_t>(Opcode::kMessage)) ++in_chunk;
      if (!c.skip(len)) break;
    }
    if (!ci.message_index_offsets.empty() && in_chunk != indexed_entries) {
      problems.push_back(
          Status::at(ci.chunk_start_offset, "chunk has " + std::to_string(in_chunk) +
                                                " messages but its MessageIndexes list " +
                                                std::to_string(indexed_entries))
              .message);
    }
  }
  // Data-section CRC (from byte 0 to the DataEnd record).
  if (linear.data_end_offset() != 0) {
    if (linear.read_raw(linear.data_end_offset(), kRecordPrefixSize + 4, raw).ok()) {
      uint32_t stored = bytes::get_u32_at(raw.data() + kRecordPrefixSize);
      if (stored != 0) {
        uLong crc = crc32(0L, Z_NULL, 0);
        const uint64_t step = 1 << 20;
        for (uint64_t off = 0; off < linear.data_end_offset(); off += step) {
          uint64_t n = std::min(step, linear.data_end_offset() - off);
          linear.read_raw(off, n, raw);
          crc = crc32(crc, raw.data(), static_cast<uInt>(n));
        }
        if (static_cast<uint32_t>(crc) != stored) {
          problems.push_back(Status::at(linear.data_end_offset(),
                                        "data section CRC mismatch (stored " +
                                            std::to_string(stored) + ", computed " +
                                            std::to_string(static_cast<uint32_t>(crc)) + ")")
                                 .message);
        }
      }
    }
  }
  return {};
}

}  // namespace kite::mcap
