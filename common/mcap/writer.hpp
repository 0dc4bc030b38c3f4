// McapWriter: writes a chunked, indexed MCAP file with a summary section.
//
// Layout written: magic, Header, then for each schema/channel a loose Schema/Channel
// record at the moment it is added (so every later chunk can be decoded even if an
// earlier chunk is damaged), Chunks each followed by their MessageIndex records,
// Metadata records, DataEnd (with the data-section CRC), summary (Schemas, Channels,
// Statistics, ChunkIndexes, MetadataIndexes), SummaryOffsets, Footer, magic.
//
// Durability: each chunk is written and fflush()ed to the kernel when it closes, so a
// writer process killed at any point leaves a file readable up to its last complete
// chunk (`kite-mcap recover` adds the summary). With `sync_each_chunk` the chunk is also
// fsync()ed, which survives a power loss at the cost of a disk flush per chunk. close()
// always fsyncs. A chunk closes when its uncompressed size reaches `chunk_size` or its
// messages span more than `chunk_duration_ns` of log time, whichever comes first: this
// bounds what a crash can lose in both bytes and seconds.
//
// Threading: not thread-safe; call from one (non real-time) thread. Allocation happens
// when a chunk's buffer first grows and at add_*; write() itself reuses buffers.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "mcap/compression.hpp"
#include "mcap/types.hpp"

namespace kite::mcap {

struct WriterOptions {
  std::string profile;                    // "" : our files follow the profile in docs/mcap.md
  std::string library = "kite_mcap 0.1";  // written into the Header
  Compression compression = Compression::kZstd;
  static constexpr uint64_t kMinChunkSize = 1024;        // [bytes]
  static constexpr uint64_t kMaxChunkSize = 1ULL << 30;  // [bytes]
  uint64_t chunk_size = 1024 * 1024;  // [bytes] uncompressed, kMinChunkSize .. kMaxChunkSize
  uint64_t chunk_duration_ns = 1'000'000'000;  // [ns] log-time span of a chunk; 0 = no limit
  bool sync_each_chunk = false;                // fsync every chunk (power-loss safe)

  // Empty when fine, else names the field and its allowed range.
  std::string validate() const;
};

class McapWriter {
 public:
  McapWriter();
  ~McapWriter();  // closes the file if still open (errors are lost: call close())
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Creates (truncates) `path` and writes magic + Header.
  Status open(const std::string& path, const WriterOptions& options = {});

  // Returns the new schema id (1, 2, ...), or 0 on error (see last_error()).
  uint16_t add_schema(const std::string& name, const std::string& encoding,
                      const std::vector<uint8_t>& data);
  uint16_t add_schema(const std::string& name, const std::string& encoding,
                      const std::string& text);
  // Returns the new channel id (1, 2, ...), or 0 on error. schema_id 0 = no schema.
  uint16_t add_channel(const std::string& topic, uint16_t schema_id,
                       const std::string& message_encoding, const KeyValueMap& metadata = {});

  // Appends one message to the current chunk. `log_time_ns` is the reception time,
  // `publish_time_ns` the sender's stamp. Messages need not come in log-time order.
  Status write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns,
               uint64_t publish_time_ns, const uint8_t* data, size_t size);
  Status write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns,
               uint64_t publish_time_ns, const std::vector<uint8_t>& data) {
    return write(channel_id, sequence, log_time_ns, publish_time_ns, data.data(), data.size());
  }

  // A Metadata record (e.g. run configuration), written in the data section.
  Status write_metadata(const std::string& name, const KeyValueMap& metadata);

  // Closes the open chunk now (e.g. on a timer so a quiet recording still reaches disk).
  Status flush();

  // Closes the last chunk, writes DataEnd, summary, footer and magic; fsyncs; closes.
  Status close();

  bool is_open() const { return file_ != nullptr; }
  const Status& last_error() const { return error_; }
  const Statistics& statistics() const { return stats_; }
  uint64_t bytes_written() const { return pos_; }

 private:
  struct ChannelIndex {             // message index of one channel for the open chunk
    std::vector<uint64_t> entries;  // interleaved (log_time, offset)
  };

  Status write_bytes(const uint8_t* p, size_t n);
  Status write_buffer(const std::vector<uint8_t>& b) { return write_bytes(b.data(), b.size()); }
  Status close_chunk();
  Status fail(const std::string& problem);

  WriterOptions options_;
  std::FILE* file_ = nullptr;
  std::string path_;
  uint64_t pos_ = 0;       // bytes written so far
  uint32_t data_crc_ = 0;  // running zlib crc32 of the data section (from byte 0)
  Status error_;

  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<std::pair<uint64_t, uint64_t>> metadata_index_;  // offset, length
  std::vector<std::string> metadata_names_;
  Statistics stats_;

  // Open chunk.
  std::vector<uint8_t> chunk_records_;
  std::vector<ChannelIndex> chunk_channel_index_;  // indexed by channel id
  std::vector<uint16_t> chunk_channels_used_;
  uint64_t chunk_start_time_ = 0;
  uint64_t chunk_end_time_ = 0;
  uint64_t chunk_messages_ = 0;

  // Scratch buffers reused across chunks.
  std::vector<uint8_t> compressed_;
  std::vector<uint8_t> scratch_;
  Compressor compressor_;
};

}  // namespace kite::mcap
