// MCAP records and the status type shared by the writer, the reader and recover.
//
// Implements the MCAP file format, major version 0 (magic 89 4D 43 41 50 30 0D 0A):
// records are <u8 opcode><u64 content length><content>, little-endian; strings are a
// u32 byte length + UTF-8 bytes; maps are a u32 byte length + entries. Timestamps are
// u64 nanoseconds (our recordings: since the Unix epoch). See docs/mcap.md.
// No DDS here: the library only moves bytes; topic types are opaque CDR payloads.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace kite::mcap {

constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr uint64_t kMagicSize = 8;
constexpr uint64_t kRecordPrefixSize = 9;  // opcode + u64 length

enum class Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Human-readable opcode name for error messages ("Chunk", "opcode 0x83").
std::string opcode_name(uint8_t opcode);

// Result of every fallible call: empty message means success. `offset` is the byte
// offset in the file where the problem was found; the message already names it.
struct Status {
  std::string message;
  uint64_t offset = 0;

  bool ok() const { return message.empty(); }
  explicit operator bool() const { return ok(); }
  static Status success() { return {}; }
  // "offset 1234: <problem>"
  static Status at(uint64_t offset, const std::string& problem);
  // A problem not tied to a file position (I/O, usage).
  static Status error(const std::string& problem);
};

using KeyValueMap = std::map<std::string, std::string>;

struct Header {
  std::string profile;
  std::string library;
};

struct Footer {
  uint64_t summary_start = 0;
  uint64_t summary_offset_start = 0;
  uint32_t summary_crc = 0;
};

struct Schema {
  uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::vector<uint8_t> data;
  bool operator==(const Schema& o) const {
    return id == o.id && name == o.name && encoding == o.encoding && data == o.data;
  }
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  KeyValueMap metadata;
  bool operator==(const Channel& o) const {
    return id == o.id && schema_id == o.schema_id && topic == o.topic &&
           message_encoding == o.message_encoding && metadata == o.metadata;
  }
};

struct ChunkIndex {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t chunk_start_offset = 0;
  uint64_t chunk_length = 0;  // whole record incl. opcode and length prefix
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length = 0;
  std::string compression;
  uint64_t compressed_size = 0;
  uint64_t uncompressed_size = 0;
  bool operator==(const ChunkIndex& o) const {
    return message_start_time == o.message_start_time && message_end_time == o.message_end_time &&
           chunk_start_offset == o.chunk_start_offset && chunk_length == o.chunk_length &&
           message_index_offsets == o.message_index_offsets &&
           message_index_length == o.message_index_length && compression == o.compression &&
           compressed_size == o.compressed_size && uncompressed_size == o.uncompressed_size;
  }
};

struct Statistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0;
  uint32_t attachment_count = 0;
  uint32_t metadata_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
  bool operator==(const Statistics& o) const {
    return message_count == o.message_count && schema_count == o.schema_count &&
           channel_count == o.channel_count && attachment_count == o.attachment_count &&
           metadata_count == o.metadata_count && chunk_count == o.chunk_count &&
           message_start_time == o.message_start_time && message_end_time == o.message_end_time &&
           channel_message_counts == o.channel_message_counts;
  }
};

struct Metadata {
  std::string name;
  KeyValueMap metadata;
};

// One message as handed out by the reader. `data` points into a buffer owned by the
// reader, valid only during the callback.
struct MessageView {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;      // [ns]
  uint64_t publish_time = 0;  // [ns]
  const uint8_t* data = nullptr;
  uint64_t size = 0;
  const Channel* channel = nullptr;  // nullptr if the file never defined the channel
  const Schema* schema = nullptr;    // nullptr if schema id 0 or undefined
  uint64_t chunk_offset = 0;         // file offset of the enclosing Chunk record (0: loose)
  uint64_t record_offset = 0;        // offset of the Message record: in the file if loose,
                                     // else in the chunk's uncompressed records
};

}  // namespace kite::mcap
