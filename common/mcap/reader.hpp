// McapReader: opens an MCAP file, reads its summary (fast path) or scans it linearly,
// and hands out messages in file order or log-time order.
//
// Bad input never crashes and never throws: every problem is a Status naming the byte
// offset and what is wrong (bad magic, truncated record, record length past the end of
// the file, chunk CRC mismatch, unknown compression, malformed field). Allocations are
// bounded by the file size, and decompressed chunks by ReaderOptions::max_chunk_bytes.
//
// Every problem is also a typed, counted Issue in damage_report() (mcap/damage.hpp): a
// scan goes on over damage to count it all, read_messages() counts every chunk it skips
// (with the messages lost per channel, from the chunk's MessageIndex records) and every
// message on an undefined channel; verify() reads the whole file, payloads included.
// Strict (default) or lenient (allow_partial) is decided in one place, damage_status():
// strict, the first issue that loses data makes open()/read_messages()/verify() fail;
// lenient, everything readable is kept and the report says what was lost. A summary that
// cannot be used is an issue that loses nothing (the data section is scanned instead).
// recover(), `kite-mcap ... --lenient` and `kite-replay --lenient` read leniently.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "mcap/damage.hpp"
#include "mcap/types.hpp"

namespace kite::mcap {

struct ReaderOptions {
  bool use_summary = true;                  // false: ignore the summary and scan the data section
  bool allow_partial = false;               // lenient: keep what is readable of a damaged file
  bool verify_crcs = true;                  // check chunk CRCs (and the summary CRC) when non-zero
  uint64_t max_chunk_bytes = 256ULL << 20;  // [bytes] cap on one uncompressed chunk
  uint64_t max_record_bytes = 64ULL << 20;  // [bytes] cap on a Schema/Channel/Metadata record
};

enum class ReadOrder { kFile, kLogTime };

// What a linear scan found (all zero when the summary was used).
struct ScanReport {
  uint64_t chunks_ok = 0;
  uint64_t chunks_bad = 0;      // CRC mismatch, corrupt compression, malformed records
  uint64_t loose_messages = 0;  // Message records outside chunks
  uint64_t readable_end = 0;    // offset after the last record that could be framed
  bool found_data_end = false;
  bool found_footer = false;
};

class ByteSource;  // file or memory, defined in reader.cpp

struct VerifyOptions {
  bool decode_payloads = true;  // decode each message with its channel's omgidl schema
  // Only these channels (nullptr: all). Chunks are checked whatever they hold.
  const std::set<uint16_t>* channel_ids = nullptr;
};

class McapReader {
 public:
  // Returns false to stop the iteration early (read_messages then returns success).
  using MessageCallback = std::function<bool(const MessageView&)>;

  McapReader();
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  Status open(const std::string& path, const ReaderOptions& options = {});
  // Same over an in-memory copy of a file (tests, fuzzer).
  Status open_bytes(std::vector<uint8_t> bytes, const ReaderOptions& options = {});

  const Header& header() const { return header_; }
  bool summary_used() const { return summary_used_; }
  const std::map<uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<uint16_t, Channel>& channels() const { return channels_; }
  // From the summary, else computed by the scan (then counts only readable messages).
  const Statistics& statistics() const { return stats_; }
  // In file order. From the summary, else reconstructed by the scan.
  const std::vector<ChunkIndex>& chunk_indexes() const { return chunk_indexes_; }
  const std::vector<Metadata>& metadata() const { return metadata_; }  // scan only
  const ScanReport& scan_report() const { return scan_; }
  // First problem found (ok when the file is intact); all of them in problems().
  const Status& damage() const { return damage_; }
  const std::vector<Status>& problems() const { return problems_; }
  // Every issue so far, typed and counted, with what it cost (chunks, messages per channel).
  const DamageReport& damage_report() const { return report_; }
  // Strict: the first issue that loses data (error); lenient, or no such issue: ok.
  Status damage_status() const;
  uint64_t file_size() const { return size_; }
  // Offset of the DataEnd record (0 if none was found).
  uint64_t data_end_offset() const { return data_end_offset_; }
  const Footer& footer() const { return footer_; }

  const Channel* channel_by_topic(const std::string& topic) const;

  // Calls `cb` for every message (of `channel_ids`, if given) in the requested order.
  // Log-time order is exact: chunks with overlapping time ranges are merged.
  Status read_messages(const MessageCallback& cb, ReadOrder order = ReadOrder::kFile,
                       const std::set<uint16_t>* channel_ids = nullptr);

  // Reads the whole file as read_messages() would, going on over damage, and checks every
  // payload (options): a pre-scan before any output. Returns damage_status() (I/O errors
  // always fail). A second read skips what verify() found without counting it again.
  Status verify(const VerifyOptions& options = {});
  // For a caller that could not decode `m` (or verify() itself): counted once per message
  // as kUndecodable; returns damage_status(). Lenient callers skip the message.
  Status report_undecodable(const MessageView& m, const std::string& why);
  // True if `m` was reported (undecodable): a lenient reader skips it.
  bool flagged(const MessageView& m) const;

  // Reads, decompresses and CRC-checks the chunk at `chunk_offset`.
  Status load_chunk(uint64_t chunk_offset, std::vector<uint8_t>& records) const;
  // Reads `n` raw bytes at `offset` (bounds-checked).
  Status read_raw(uint64_t offset, uint64_t n, std::vector<uint8_t>& out) const;

 private:
  struct Unit {  // a chunk or a loose message, the unit of iteration
    uint64_t offset = 0;
    uint64_t start = 0;
    uint64_t end = 0;
    bool is_chunk = true;
  };

  Status start(const ReaderOptions& options);
  bool read_summary();
  Status scan();
  // Records one issue; returns damage_status().
  Status problem(IssueKind kind, uint64_t offset, const std::string& record,
                 const std::string& what, uint16_t channel_id = 0);
  void note_summary(uint64_t offset, const std::string& what) {
    problem(IssueKind::kSummary, offset, "Summary", what);
  }
  Status load_chunk(uint64_t chunk_offset, std::vector<uint8_t>& records, IssueKind* kind) const;
  Status read_units(const MessageCallback& cb, ReadOrder order,
                    const std::set<uint16_t>* channel_ids, bool stop_on_damage);
  // A MessageIndex record at `off`: its size, channel and entry count; false if it is not one.
  bool index_record_at(uint64_t off, uint64_t* record_size, uint16_t* channel_id,
                       uint64_t* entries) const;
  // A skipped chunk: counts it and its messages (scan: the MessageIndex records from
  // `scan_next`; 0: those the ChunkIndex names).
  void count_skipped_chunk(uint64_t chunk_offset, uint64_t scan_next);
  Status parse_chunk_records(uint64_t chunk_offset, const std::vector<uint8_t>& records,
                             const std::function<void(const MessageView&)>* on_message,
                             Statistics* stats);
  bool add_schema(const Schema& s, uint64_t offset);
  bool add_channel(const Channel& c, uint64_t offset);
  void reset();

  std::unique_ptr<ByteSource> src_;
  ReaderOptions options_;
  uint64_t size_ = 0;
  Header header_;
  Footer footer_;
  bool summary_used_ = false;
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
  Statistics stats_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<Metadata> metadata_;
  std::vector<Unit> units_;  // file order
  ScanReport scan_;
  Status damage_;
  std::vector<Status> problems_;
  DamageReport report_;
  std::set<std::pair<uint64_t, uint64_t>> reported_;  // chunks/messages already counted
  uint64_t data_end_offset_ = 0;
  uint64_t header_end_ = 0;
};

}  // namespace kite::mcap
