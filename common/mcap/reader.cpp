#include "mcap/reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "mcap/bytes.hpp"
#include "mcap/cdr.hpp"
#include "mcap/compression.hpp"

namespace kite::mcap {

using bytes::Cursor;

// ---------------------------------------------------------------------------------------
std::string opcode_name(uint8_t op) {
  switch (static_cast<Opcode>(op)) {
    case Opcode::kHeader:
      return "Header";
    case Opcode::kFooter:
      return "Footer";
    case Opcode::kSchema:
      return "Schema";
    case Opcode::kChannel:
      return "Channel";
    case Opcode::kMessage:
      return "Message";
    case Opcode::kChunk:
      return "Chunk";
    case Opcode::kMessageIndex:
      return "MessageIndex";
    case Opcode::kChunkIndex:
      return "ChunkIndex";
    case Opcode::kAttachment:
      return "Attachment";
    case Opcode::kAttachmentIndex:
      return "AttachmentIndex";
    case Opcode::kStatistics:
      return "Statistics";
    case Opcode::kMetadata:
      return "Metadata";
    case Opcode::kMetadataIndex:
      return "MetadataIndex";
    case Opcode::kSummaryOffset:
      return "SummaryOffset";
    case Opcode::kDataEnd:
      return "DataEnd";
  }
  char buf[24];
  std::snprintf(buf, sizeof(buf), "opcode 0x%02x", op);
  return buf;
}

Status Status::at(uint64_t offset, const std::string& problem) {
  Status s;
  s.offset = offset;
  s.message = "offset " + std::to_string(offset) + ": " + problem;
  return s;
}

Status Status::error(const std::string& problem) {
  Status s;
  s.message = problem;
  return s;
}

// ---------------------------------------------------------------------------------------
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual uint64_t size() const = 0;
  // Reads exactly n bytes at off; false on I/O error (bounds are checked by callers).
  virtual bool read(uint64_t off, uint64_t n, uint8_t* dst) const = 0;
};

namespace {

class FileSource : public ByteSource {
 public:
  explicit FileSource(int fd, uint64_t size) : fd_(fd), size_(size) {}
  ~FileSource() override { ::close(fd_); }
  uint64_t size() const override { return size_; }
  bool read(uint64_t off, uint64_t n, uint8_t* dst) const override {
    while (n > 0) {
      ssize_t r = ::pread(fd_, dst, static_cast<size_t>(n), static_cast<off_t>(off));
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) return false;
      dst += r;
      off += static_cast<uint64_t>(r);
      n -= static_cast<uint64_t>(r);
    }
    return true;
  }

 private:
  int fd_;
  uint64_t size_;
};

class MemorySource : public ByteSource {
 public:
  explicit MemorySource(std::vector<uint8_t> b) : b_(std::move(b)) {}
  uint64_t size() const override { return b_.size(); }
  bool read(uint64_t off, uint64_t n, uint8_t* dst) const override {
    if (off > b_.size() || n > b_.size() - off) return false;
    if (n > 0) std::memcpy(dst, b_.data() + off, static_cast<size_t>(n));
    return true;
  }

 private:
  std::vector<uint8_t> b_;
};

bool parse_schema(Cursor& c, Schema& s) {
  return c.u16(s.id) && c.string(s.name) && c.string(s.encoding) && c.bytes32(s.data);
}
bool parse_channel(Cursor& c, Channel& ch) {
  return c.u16(ch.id) && c.u16(ch.schema_id) && c.string(ch.topic) &&
         c.string(ch.message_encoding) && c.string_map(ch.metadata);
}
bool parse_statistics(Cursor& c, Statistics& s) {
  return c.u64(s.message_count) && c.u16(s.schema_count) && c.u32(s.channel_count) &&
         c.u32(s.attachment_count) && c.u32(s.metadata_count) && c.u32(s.chunk_count) &&
         c.u64(s.message_start_time) && c.u64(s.message_end_time) &&
         c.u16_u64_map(s.channel_message_counts);
}
bool parse_chunk_index(Cursor& c, ChunkIndex& ci) {
  return c.u64(ci.message_start_time) && c.u64(ci.message_end_time) &&
         c.u64(ci.chunk_start_offset) && c.u64(ci.chunk_length) &&
         c.u16_u64_map(ci.message_index_offsets) && c.u64(ci.message_index_length) &&
         c.string(ci.compression) && c.u64(ci.compressed_size) && c.u64(ci.uncompressed_size);
}

constexpr uint64_t kMessageHeaderSize = 2 + 4 + 8 + 8;
constexpr uint64_t kFooterRecordSize = kRecordPrefixSize + 20;
// Keys of McapReader::reported_: (chunk offset, kChunkKey) for a chunk, (chunk offset or 0,
// record offset) for a message, (record offset, kRedefineKey - id) for a redefinition.
constexpr uint64_t kChunkKey = UINT64_MAX;
constexpr uint64_t kRedefineKey = UINT64_MAX - 1;

// "offset 12: what" -> "what"
std::string what_of(const Status& s) {
  const size_t at = s.message.find(": ");
  return at == std::string::npos ? s.message : s.message.substr(at + 2);
}

std::pair<uint64_t, uint64_t> message_key(const MessageView& m) {
  return {m.chunk_offset, m.record_offset};
}

}  // namespace

// ---------------------------------------------------------------------------------------
McapReader::McapReader() = default;
McapReader::~McapReader() = default;

void McapReader::reset() {
  header_ = {};
  footer_ = {};
  summary_used_ = false;
  schemas_.clear();
  channels_.clear();
  stats_ = {};
  chunk_indexes_.clear();
  metadata_.clear();
  units_.clear();
  scan_ = {};
  damage_ = {};
  problems_.clear();
  report_ = {};
  reported_.clear();
  data_end_offset_ = 0;
}

Status McapReader::open(const std::string& path, const ReaderOptions& options) {
  reset();
  src_.reset();
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Status::error(path + ": cannot open: " + std::strerror(errno));
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return Status::error(path + ": not a regular file");
  }
  src_ = std::make_unique<FileSource>(fd, static_cast<uint64_t>(st.st_size));
  Status s = start(options);
  if (!s.ok()) s.message = path + ": " + s.message;
  return s;
}

Status McapReader::open_bytes(std::vector<uint8_t> b, const ReaderOptions& options) {
  reset();
  src_ = std::make_unique<MemorySource>(std::move(b));
  return start(options);
}

Status McapReader::problem(IssueKind kind, uint64_t offset, const std::string& record,
                           const std::string& what, uint16_t channel_id) {
  Status s = Status::at(offset, what);
  problems_.push_back(s);
  if (damage_.ok() && issue_loses_data(kind)) damage_ = s;
  report_.add(Issue{kind, offset, record, s.message, channel_id});
  return damage_status();
}

// The one place that decides strict against lenient reading.
Status McapReader::damage_status() const {
  if (options_.allow_partial || damage_.ok()) return {};
  return damage_;
}

bool McapReader::index_record_at(uint64_t off, uint64_t* record_size, uint16_t* channel_id,
                                 uint64_t* entries) const {
  std::vector<uint8_t> b;
  if (!read_raw(off, kRecordPrefixSize + 6, b).ok()) return false;
  if (b[0] != static_cast<uint8_t>(Opcode::kMessageIndex)) return false;
  const uint64_t len = bytes::get_u64_at(b.data() + 1);
  const uint32_t n = bytes::get_u32_at(b.data() + 11);
  if (len < 6 || len > size_ - off - kRecordPrefixSize || n > len - 6 || n % 16 != 0) {
    return false;
  }
  *record_size = kRecordPrefixSize + len;
  *channel_id = bytes::get_u16_at(b.data() + 9);
  *entries = n / 16;
  return true;
}

void McapReader::count_skipped_chunk(uint64_t chunk_offset, uint64_t scan_next) {
  ++report_.chunks_skipped;
  bool indexed = false;
  uint64_t size = 0, n = 0;
  uint16_t ch = 0;
  if (scan_next != 0) {  // scan: the MessageIndex records right after the chunk
    uint64_t p = scan_next;
    while (p < size_ && index_record_at(p, &size, &ch, &n)) {
      report_.messages_skipped[ch] += n;
      indexed = true;
      p += size;
    }
  } else {  // summary: the chunk's ChunkIndex names its MessageIndex records
    for (const ChunkIndex& ci : chunk_indexes_) {
      if (ci.chunk_start_offset != chunk_offset) continue;
      for (const auto& kv : ci.message_index_offsets) {
        if (index_record_at(kv.second, &size, &ch, &n) && ch == kv.first) {
          report_.messages_skipped[ch] += n;
          indexed = true;
        }
      }
      break;
    }
  }
  if (!indexed) ++report_.chunks_unindexed;
}

Status McapReader::report_undecodable(const MessageView& m, const std::string& why) {
  if (!reported_.insert(message_key(m)).second) return damage_status();
  ++report_.messages_skipped[m.channel_id];
  const std::string topic = m.channel != nullptr ? "'" + m.channel->topic + "'"
                                                 : "channel " + std::to_string(m.channel_id);
  return problem(
      IssueKind::kUndecodable, m.chunk_offset != 0 ? m.chunk_offset : m.record_offset,
      m.chunk_offset != 0 ? "Chunk" : "Message",
      "message of " + topic + " (log_time " + std::to_string(m.log_time) +
          (m.chunk_offset != 0 ? ", record " + std::to_string(m.record_offset) + " of the chunk"
                               : std::string()) +
          ") does not decode: " + why,
      m.channel_id);
}

bool McapReader::flagged(const MessageView& m) const { return reported_.count(message_key(m)) > 0; }

Status McapReader::verify(const VerifyOptions& vo) {
  if (!src_) return Status::error("reader not open");
  std::map<uint16_t, std::unique_ptr<ChannelDecoder>> decoders;
  Status s = read_units(
      [&](const MessageView& m) {
        if (!vo.decode_payloads || m.channel == nullptr || m.schema == nullptr) return true;
        auto it = decoders.find(m.channel_id);
        if (it == decoders.end()) {
          // A schema we cannot decode (another encoding) is a limit of the tools, not
          // damage: its payloads are not checked.
          auto d = std::make_unique<ChannelDecoder>();
          if (!d->init(*m.schema, m.channel->message_encoding).ok()) d.reset();
          it = decoders.emplace(m.channel_id, std::move(d)).first;
        }
        if (it->second) {
          Json j;
          Status ds = it->second->decode(m.data, static_cast<size_t>(m.size), j);
          if (!ds.ok()) report_undecodable(m, ds.message);
        }
        return true;
      },
      ReadOrder::kFile, vo.channel_ids, /*stop_on_damage=*/false);
  if (!s.ok()) return s;
  return damage_status();
}

Status McapReader::read_raw(uint64_t offset, uint64_t n, std::vector<uint8_t>& out) const {
  if (!src_) return Status::error("reader not open");
  if (offset > size_ || n > size_ - offset) {
    return Status::at(offset, "read of " + std::to_string(n) + " bytes runs past end of file (" +
                                  std::to_string(size_) + " bytes)");
  }
  out.resize(static_cast<size_t>(n));
  if (!src_->read(offset, n, out.data())) return Status::at(offset, "I/O error");
  return {};
}

Status McapReader::start(const ReaderOptions& options) {
  options_ = options;
  size_ = src_->size();
  std::vector<uint8_t> b;
  if (size_ < kMagicSize) {
    return Status::at(0, "file is " + std::to_string(size_) +
                             " bytes, too short for the MCAP magic (truncated or not MCAP)");
  }
  if (!read_raw(0, kMagicSize, b).ok() || std::memcmp(b.data(), kMagic, kMagicSize) != 0) {
    return Status::at(0, "bad magic: not an MCAP file (expected 89 4D 43 41 50 30 0D 0A)");
  }
  // Header record at offset 8.
  if (size_ < kMagicSize + kRecordPrefixSize) {
    return Status::at(kMagicSize, "file ends before the Header record (truncated)");
  }
  read_raw(kMagicSize, kRecordPrefixSize, b);
  if (b[0] != static_cast<uint8_t>(Opcode::kHeader)) {
    return Status::at(kMagicSize, "first record is " + opcode_name(b[0]) + ", expected Header");
  }
  uint64_t hlen = bytes::get_u64_at(b.data() + 1);
  if (hlen > size_ - kMagicSize - kRecordPrefixSize || hlen > options_.max_record_bytes) {
    return Status::at(kMagicSize, "Header record length " + std::to_string(hlen) +
                                      " runs past end of file (" + std::to_string(size_) +
                                      " bytes)");
  }
  read_raw(kMagicSize + kRecordPrefixSize, hlen, b);
  {
    Cursor c(b.data(), b.size());
    if (!c.string(header_.profile) || !c.string(header_.library)) {
      return Status::at(kMagicSize, "malformed Header record");
    }
  }
  header_end_ = kMagicSize + kRecordPrefixSize + hlen;
  if (options_.use_summary && read_summary()) {
    summary_used_ = true;
    return {};
  }
  return scan();
}

// Fast path: trailing magic, Footer, summary CRC, then the summary records. Any
// inconsistency is noted as a problem (not fatal) and the caller falls back to a scan.
bool McapReader::read_summary() {
  std::vector<uint8_t> b;
  const uint64_t min_size = kMagicSize * 2 + kRecordPrefixSize + kFooterRecordSize;
  if (size_ < min_size) return false;
  const uint64_t footer_off = size_ - kMagicSize - kFooterRecordSize;
  if (!read_raw(footer_off, kFooterRecordSize + kMagicSize, b).ok()) return false;
  if (std::memcmp(b.data() + kFooterRecordSize, kMagic, kMagicSize) != 0) {
    note_summary(size_ - kMagicSize,
                 "no trailing magic: file was not closed (writer killed?); "
                 "scanning the data section");
    return false;
  }
  if (b[0] != static_cast<uint8_t>(Opcode::kFooter) || bytes::get_u64_at(b.data() + 1) != 20) {
    note_summary(footer_off, "malformed Footer record; scanning");
    return false;
  }
  footer_.summary_start = bytes::get_u64_at(b.data() + 9);
  footer_.summary_offset_start = bytes::get_u64_at(b.data() + 17);
  footer_.summary_crc = bytes::get_u32_at(b.data() + 25);
  if (footer_.summary_start == 0) return false;  // no summary: scan
  if (footer_.summary_start < kMagicSize + kRecordPrefixSize ||
      footer_.summary_start > footer_off ||
      (footer_.summary_offset_start != 0 && (footer_.summary_offset_start < footer_.summary_start ||
                                             footer_.summary_offset_start > footer_off))) {
    note_summary(footer_off, "Footer summary offsets out of range; scanning");
    return false;
  }
  // Summary + summary offsets + footer fields before summary_crc.
  const uint64_t crc_len = footer_off + kRecordPrefixSize + 16 - footer_.summary_start;
  if (crc_len > options_.max_chunk_bytes) {
    note_summary(footer_.summary_start, "summary larger than the limit; scanning");
    return false;
  }
  if (!read_raw(footer_.summary_start, crc_len, b).ok()) return false;
  if (options_.verify_crcs && footer_.summary_crc != 0) {
    uint32_t crc = static_cast<uint32_t>(crc32(0L, b.data(), static_cast<uInt>(b.size())));
    if (crc != footer_.summary_crc) {
      note_summary(footer_.summary_start, "summary CRC mismatch (stored " +
                                              std::to_string(footer_.summary_crc) + ", computed " +
                                              std::to_string(crc) + "); scanning");
      return false;
    }
  }
  const uint64_t end =
      (footer_.summary_offset_start != 0 ? footer_.summary_offset_start : footer_off) -
      footer_.summary_start;
  Cursor c(b.data(), end);
  bool have_stats = false;
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  std::vector<ChunkIndex> chunks;
  while (c.remaining() > 0) {
    const uint64_t rec_off = footer_.summary_start + c.pos();
    uint8_t op = 0;
    uint64_t len = 0;
    if (!c.u8(op) || !c.u64(len) || len > c.remaining()) {
      note_summary(rec_off, "summary record runs past the summary; scanning");
      return false;
    }
    Cursor rc(c.here(), len);
    bool ok = true;
    switch (static_cast<Opcode>(op)) {
      case Opcode::kSchema: {
        Schema s;
        ok = parse_schema(rc, s);
        if (ok && s.id != 0) schemas[s.id] = std::move(s);
        break;
      }
      case Opcode::kChannel: {
        Channel ch;
        ok = parse_channel(rc, ch);
        if (ok) channels[ch.id] = std::move(ch);
        break;
      }
      case Opcode::kChunkIndex: {
        ChunkIndex ci;
        ok = parse_chunk_index(rc, ci);
        if (ok) chunks.push_back(std::move(ci));
        break;
      }
      case Opcode::kStatistics:
        ok = parse_statistics(rc, stats_);
        have_stats = ok;
        break;
      default:
        break;  // indexes we do not use, unknown records: skipped as the spec asks
    }
    if (!ok) {
      note_summary(rec_off, "malformed " + opcode_name(op) + " record in summary; scanning");
      return false;
    }
    c.skip(len);
  }
  // Loose messages or missing statistics cannot be served from the summary.
  for (const ChunkIndex& ci : chunks) {
    if (ci.chunk_start_offset > footer_.summary_start ||
        ci.chunk_length > footer_.summary_start - ci.chunk_start_offset) {
      note_summary(ci.chunk_start_offset, "ChunkIndex points outside the data section; scanning");
      return false;
    }
  }
  if (!have_stats || (stats_.message_count > 0 && chunks.empty())) {
    stats_ = {};
    return false;
  }
  schemas_ = std::move(schemas);
  channels_ = std::move(channels);
  std::sort(chunks.begin(), chunks.end(), [](const ChunkIndex& a, const ChunkIndex& x) {
    return a.chunk_start_offset < x.chunk_start_offset;
  });
  for (size_t i = 1; i < chunks.size(); ++i) {
    const ChunkIndex& prev = chunks[i - 1];
    if (prev.chunk_start_offset + prev.chunk_length > chunks[i].chunk_start_offset) {
      note_summary(chunks[i].chunk_start_offset, "ChunkIndex entries overlap (chunk at " +
                                                     std::to_string(prev.chunk_start_offset) +
                                                     " runs into this one); scanning");
      stats_ = {};
      return false;
    }
  }
  chunk_indexes_ = std::move(chunks);
  for (const ChunkIndex& ci : chunk_indexes_) {
    units_.push_back({ci.chunk_start_offset, ci.message_start_time, ci.message_end_time, true});
  }
  scan_.readable_end = size_;
  scan_.found_data_end = true;
  scan_.found_footer = true;
  return true;
}

bool McapReader::add_schema(const Schema& s, uint64_t offset) {
  if (s.id == 0) return true;  // id 0 is invalid and ignored (spec)
  auto it = schemas_.find(s.id);
  if (it == schemas_.end()) {
    schemas_[s.id] = s;
  } else if (!(it->second == s) && reported_.insert({offset, kRedefineKey - s.id}).second) {
    problem(IssueKind::kInconsistent, offset, "Schema",
            "Schema " + std::to_string(s.id) + " redefined differently; keeping the first");
  }
  return true;
}

bool McapReader::add_channel(const Channel& c, uint64_t offset) {
  auto it = channels_.find(c.id);
  if (it == channels_.end()) {
    channels_[c.id] = c;
  } else if (!(it->second == c) &&
             reported_.insert({offset, kRedefineKey - 0x10000 - c.id}).second) {
    problem(IssueKind::kInconsistent, offset, "Channel",
            "Channel " + std::to_string(c.id) + " redefined differently; keeping the first");
  }
  return true;
}

// Walks the records of one uncompressed chunk: registers Schemas/Channels, counts and
// optionally hands out Messages.
Status McapReader::parse_chunk_records(uint64_t chunk_offset, const std::vector<uint8_t>& records,
                                       const std::function<void(const MessageView&)>* on_message,
                                       Statistics* stats) {
  Cursor c(records.data(), records.size());
  while (c.remaining() > 0) {
    const uint64_t rec = c.pos();
    uint8_t op = 0;
    uint64_t len = 0;
    if (!c.u8(op) || !c.u64(len) || len > c.remaining()) {
      return Status::at(chunk_offset, "chunk record at uncompressed offset " + std::to_string(rec) +
                                          " runs past the end of the chunk");
    }
    Cursor rc(c.here(), len);
    switch (static_cast<Opcode>(op)) {
      case Opcode::kSchema: {
        Schema s;
        if (!parse_schema(rc, s)) {
          return Status::at(chunk_offset,
                            "malformed Schema at uncompressed offset " + std::to_string(rec));
        }
        add_schema(s, chunk_offset);
        break;
      }
      case Opcode::kChannel: {
        Channel ch;
        if (!parse_channel(rc, ch)) {
          return Status::at(chunk_offset,
                            "malformed Channel at uncompressed offset " + std::to_string(rec));
        }
        add_channel(ch, chunk_offset);
        break;
      }
      case Opcode::kMessage: {
        MessageView m;
        if (len < kMessageHeaderSize) {
          return Status::at(chunk_offset, "Message at uncompressed offset " + std::to_string(rec) +
                                              " shorter than its fixed fields");
        }
        rc.u16(m.channel_id);
        rc.u32(m.sequence);
        rc.u64(m.log_time);
        rc.u64(m.publish_time);
        m.data = rc.here();
        m.size = len - kMessageHeaderSize;
        m.chunk_offset = chunk_offset;
        m.record_offset = rec;
        if (stats != nullptr) {
          if (stats->message_count == 0) {
            stats->message_start_time = stats->message_end_time = m.log_time;
          } else {
            stats->message_start_time = std::min(stats->message_start_time, m.log_time);
            stats->message_end_time = std::max(stats->message_end_time, m.log_time);
          }
          ++stats->message_count;
          ++stats->channel_message_counts[m.channel_id];
        }
        if (on_message != nullptr) (*on_message)(m);
        break;
      }
      default:
        break;
    }
    c.skip(len);
  }
  return {};
}

Status McapReader::load_chunk(uint64_t off, std::vector<uint8_t>& records) const {
  IssueKind kind;
  return load_chunk(off, records, &kind);
}

Status McapReader::load_chunk(uint64_t off, std::vector<uint8_t>& records, IssueKind* kind) const {
  std::vector<uint8_t> b;
  *kind = IssueKind::kBadLength;
  if (off > size_ || size_ - off < kRecordPrefixSize) {
    return Status::at(off, "Chunk record header runs past end of file");
  }
  read_raw(off, kRecordPrefixSize, b);
  if (b[0] != static_cast<uint8_t>(Opcode::kChunk)) {
    *kind = IssueKind::kChunkCorrupt;
    return Status::at(off, "expected a Chunk record, found " + opcode_name(b[0]));
  }
  const uint64_t len = bytes::get_u64_at(b.data() + 1);
  if (len > size_ - off - kRecordPrefixSize) {
    return Status::at(off, "Chunk record length " + std::to_string(len) +
                               " runs past end of file (" + std::to_string(size_) + " bytes)");
  }
  const uint64_t fixed = 8 + 8 + 8 + 4 + 4;
  if (len < fixed + 8) {
    return Status::at(off, "Chunk record too short (" + std::to_string(len) + " bytes)");
  }
  Status s = read_raw(off + kRecordPrefixSize, len, b);
  if (!s.ok()) return s;
  Cursor c(b.data(), b.size());
  uint64_t t0 = 0, t1 = 0, usize = 0, rlen = 0;
  uint32_t crc = 0;
  std::string comp;
  if (!c.u64(t0) || !c.u64(t1) || !c.u64(usize) || !c.u32(crc) || !c.string(comp) || !c.u64(rlen)) {
    *kind = IssueKind::kChunkCorrupt;
    return Status::at(off, "malformed Chunk record header");
  }
  if (rlen != c.remaining()) {
    return Status::at(off, "Chunk records length " + std::to_string(rlen) +
                               " does not match the record (" + std::to_string(c.remaining()) +
                               " bytes left)");
  }
  if (usize > options_.max_chunk_bytes) {
    return Status::at(off, "Chunk uncompressed_size " + std::to_string(usize) +
                               " exceeds the limit of " + std::to_string(options_.max_chunk_bytes) +
                               " bytes");
  }
  std::string err = decompress(comp, c.here(), static_cast<size_t>(rlen), usize, records);
  if (!err.empty()) {
    *kind = IssueKind::kChunkCorrupt;
    return Status::at(off, "Chunk: " + err);
  }
  if (options_.verify_crcs && crc != 0) {
    uint32_t got =
        static_cast<uint32_t>(crc32(0L, records.data(), static_cast<uInt>(records.size())));
    if (got != crc) {
      *kind = IssueKind::kChunkCrc;
      return Status::at(off, "Chunk CRC mismatch (stored " + std::to_string(crc) + ", computed " +
                                 std::to_string(got) + "): chunk corrupt");
    }
  }
  return {};
}

Status McapReader::scan() {
  // Anything the summary attempt left behind is replaced by what the scan finds.
  schemas_.clear();
  channels_.clear();
  chunk_indexes_.clear();
  units_.clear();
  stats_ = {};
  std::vector<uint8_t> b, records;
  uint64_t off = header_end_;
  scan_.readable_end = off;
  bool after_chunk = false;  // MessageIndex records belong to the chunk just before them
  while (true) {
    if (off == size_) {
      problem(IssueKind::kTruncated, off, "DataEnd",
              "file ends without DataEnd or Footer (truncated: writer killed?)");
      break;
    }
    if (size_ - off < kRecordPrefixSize) {
      problem(IssueKind::kTruncated, off, "record",
              "truncated record header (" + std::to_string(size_ - off) + " bytes left)");
      break;
    }
    read_raw(off, kRecordPrefixSize, b);
    const uint8_t op = b[0];
    const uint64_t len = bytes::get_u64_at(b.data() + 1);
    const uint64_t content = off + kRecordPrefixSize;
    if (len > size_ - content) {
      problem(IssueKind::kTruncated, off, opcode_name(op),
              opcode_name(op) + " record length " + std::to_string(len) +
                  " runs past end of file (" + std::to_string(size_) +
                  " bytes): file truncated or length damaged");
      if (op == static_cast<uint8_t>(Opcode::kChunk)) count_skipped_chunk(off, 0);
      break;
    }
    const uint64_t next = content + len;
    const bool small = op == static_cast<uint8_t>(Opcode::kSchema) ||
                       op == static_cast<uint8_t>(Opcode::kChannel) ||
                       op == static_cast<uint8_t>(Opcode::kMetadata) ||
                       op == static_cast<uint8_t>(Opcode::kMessageIndex);
    if (small && len > options_.max_record_bytes) {
      problem(IssueKind::kBadLength, off, opcode_name(op),
              opcode_name(op) + " record length " + std::to_string(len) + " exceeds the limit");
      off = next;
      continue;
    }
    bool was_chunk = false;
    switch (static_cast<Opcode>(op)) {
      case Opcode::kSchema: {
        read_raw(content, len, b);
        Cursor c(b.data(), b.size());
        Schema sc;
        if (!parse_schema(c, sc)) {
          problem(IssueKind::kMalformedRecord, off, "Schema", "malformed Schema record");
        } else {
          add_schema(sc, off);
        }
        break;
      }
      case Opcode::kChannel: {
        read_raw(content, len, b);
        Cursor c(b.data(), b.size());
        Channel ch;
        if (!parse_channel(c, ch)) {
          problem(IssueKind::kMalformedRecord, off, "Channel", "malformed Channel record");
        } else {
          add_channel(ch, off);
        }
        break;
      }
      case Opcode::kMessage: {
        if (len < kMessageHeaderSize) {
          problem(IssueKind::kMalformedRecord, off, "Message",
                  "Message record shorter than its fixed fields");
          break;
        }
        read_raw(content, kMessageHeaderSize, b);
        const uint16_t ch = bytes::get_u16_at(b.data());
        const uint64_t t = bytes::get_u64_at(b.data() + 6);
        if (stats_.message_count == 0) {
          stats_.message_start_time = stats_.message_end_time = t;
        } else {
          stats_.message_start_time = std::min(stats_.message_start_time, t);
          stats_.message_end_time = std::max(stats_.message_end_time, t);
        }
        ++stats_.message_count;
        ++stats_.channel_message_counts[ch];
        ++scan_.loose_messages;
        units_.push_back({off, t, t, false});
        break;
      }
      case Opcode::kChunk: {
        IssueKind kind = IssueKind::kChunkCorrupt;
        Status s = load_chunk(off, records, &kind);
        Statistics chunk_stats;
        if (s.ok()) {
          s = parse_chunk_records(off, records, nullptr, &chunk_stats);
          kind = IssueKind::kChunkCorrupt;
        }
        if (!s.ok()) {
          ++scan_.chunks_bad;
          reported_.insert({off, kChunkKey});
          count_skipped_chunk(off, next);
          problem(kind, s.offset, "Chunk", what_of(s));
          break;
        }
        ++scan_.chunks_ok;
        ChunkIndex ci;
        read_raw(content, 28, b);
        ci.message_start_time = bytes::get_u64_at(b.data());
        ci.message_end_time = bytes::get_u64_at(b.data() + 8);
        ci.uncompressed_size = bytes::get_u64_at(b.data() + 16);
        ci.chunk_start_offset = off;
        ci.chunk_length = kRecordPrefixSize + len;
        {
          std::vector<uint8_t> cs;
          read_raw(content + 28, 4, cs);
          uint32_t n = bytes::get_u32_at(cs.data());
          read_raw(content + 32, n, cs);  // bounded: load_chunk parsed it already
          ci.compression.assign(cs.begin(), cs.end());
          ci.compressed_size = len - 32 - n - 8;
        }
        chunk_indexes_.push_back(ci);
        units_.push_back({off, ci.message_start_time, ci.message_end_time, true});
        if (chunk_stats.message_count > 0) {
          if (stats_.message_count == 0) {
            stats_.message_start_time = chunk_stats.message_start_time;
            stats_.message_end_time = chunk_stats.message_end_time;
          } else {
            stats_.message_start_time =
                std::min(stats_.message_start_time, chunk_stats.message_start_time);
            stats_.message_end_time =
                std::max(stats_.message_end_time, chunk_stats.message_end_time);
          }
        }
        stats_.message_count += chunk_stats.message_count;
        for (const auto& kv : chunk_stats.channel_message_counts) {
          stats_.channel_message_counts[kv.first] += kv.second;
        }
        was_chunk = true;
        break;
      }
      case Opcode::kMessageIndex: {
        if (after_chunk && !chunk_indexes_.empty() && len >= 2) {
          read_raw(content, 2, b);
          ChunkIndex& ci = chunk_indexes_.back();
          ci.message_index_offsets[bytes::get_u16_at(b.data())] = off;
          ci.message_index_length += kRecordPrefixSize + len;
          was_chunk = true;  // further MessageIndex records still belong to the chunk
        }
        break;
      }
      case Opcode::kAttachment:
        ++stats_.attachment_count;
        break;
      case Opcode::kMetadata: {
        read_raw(content, len, b);
        Cursor c(b.data(), b.size());
        Metadata md;
        if (!c.string(md.name) || !c.string_map(md.metadata)) {
          problem(IssueKind::kMalformedRecord, off, "Metadata", "malformed Metadata record");
        } else {
          metadata_.push_back(std::move(md));
          ++stats_.metadata_count;
        }
        break;
      }
      case Opcode::kDataEnd:
        data_end_offset_ = off;
        scan_.found_data_end = true;
        break;
      case Opcode::kFooter:
        scan_.found_footer = true;
        break;
      case Opcode::kHeader:
        problem(IssueKind::kMalformedRecord, off, "Header", "second Header record");
        break;
      default:
        break;  // unknown or summary-only records: skipped
    }
    after_chunk = was_chunk;
    off = next;
    scan_.readable_end = off;
    if (scan_.found_data_end || scan_.found_footer) break;
  }
  stats_.schema_count = static_cast<uint16_t>(schemas_.size());
  stats_.channel_count = static_cast<uint32_t>(channels_.size());
  stats_.chunk_count = static_cast<uint32_t>(chunk_indexes_.size());
  for (const auto& kv : channels_) stats_.channel_message_counts.emplace(kv.first, 0);
  report_.bytes_unread = size_ - scan_.readable_end;
  return damage_status();
}

const Channel* McapReader::channel_by_topic(const std::string& topic) const {
  for (const auto& kv : channels_) {
    if (kv.second.topic == topic) return &kv.second;
  }
  return nullptr;
}

Status McapReader::read_messages(const MessageCallback& cb, ReadOrder order,
                                 const std::set<uint16_t>* channel_ids) {
  return read_units(cb, order, channel_ids, /*stop_on_damage=*/true);
}

Status McapReader::read_units(const MessageCallback& cb, ReadOrder order,
                              const std::set<uint16_t>* channel_ids, bool stop_on_damage) {
  if (!src_) return Status::error("reader not open");
  auto resolve = [this](MessageView& m) {
    auto ch = channels_.find(m.channel_id);
    m.channel = ch == channels_.end() ? nullptr : &ch->second;
    m.schema = nullptr;
    if (m.channel != nullptr && m.channel->schema_id != 0) {
      auto sc = schemas_.find(m.channel->schema_id);
      if (sc != schemas_.end()) m.schema = &sc->second;
    }
  };
  auto wanted = [channel_ids](uint16_t id) {
    return channel_ids == nullptr || channel_ids->count(id) > 0;
  };
  // A message on a channel the file never defines is damage: counted once, never handed out.
  auto unknown = [this](const MessageView& m) {
    if (channels_.count(m.channel_id) > 0) return false;
    if (reported_.insert(message_key(m)).second) {
      ++report_.messages_skipped[m.channel_id];
      problem(IssueKind::kUnknownChannel, m.chunk_offset != 0 ? m.chunk_offset : m.record_offset,
              m.chunk_offset != 0 ? "Chunk" : "Message",
              "message on channel " + std::to_string(m.channel_id) +
                  ", which the file never defines" +
                  (m.chunk_offset != 0
                       ? " (record " + std::to_string(m.record_offset) + " of the chunk)"
                       : std::string()));
    }
    return true;
  };

  // Units grouped so that no message of a later group precedes one of an earlier group
  // in log time; in file order every unit is its own group.
  std::vector<size_t> idx(units_.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  if (order == ReadOrder::kLogTime) {
    std::stable_sort(idx.begin(), idx.end(),
                     [this](size_t a, size_t x) { return units_[a].start < units_[x].start; });
  }
  std::vector<std::vector<uint8_t>> buffers;
  std::vector<MessageView> pending;
  size_t gi = 0;
  while (gi < idx.size()) {
    size_t ge = gi + 1;
    if (order == ReadOrder::kLogTime) {
      uint64_t end = units_[idx[gi]].end;
      while (ge < idx.size() && units_[idx[ge]].start <= end) {
        end = std::max(end, units_[idx[ge]].end);
        ++ge;
      }
    }
    buffers.resize(ge - gi);
    pending.clear();
    for (size_t k = gi; k < ge; ++k) {
      const Unit& u = units_[idx[k]];
      std::vector<uint8_t>& buf = buffers[k - gi];
      if (u.is_chunk) {
        const size_t before = pending.size();
        IssueKind kind = IssueKind::kChunkCorrupt;
        Status s = load_chunk(u.offset, buf, &kind);
        if (s.ok()) {
          std::function<void(const MessageView&)> collect = [&](const MessageView& m) {
            if (unknown(m)) return;
            if (wanted(m.channel_id)) pending.push_back(m);
          };
          s = parse_chunk_records(u.offset, buf, &collect, nullptr);
          kind = IssueKind::kChunkCorrupt;
        }
        if (!s.ok()) {
          pending.resize(before);  // nothing of a chunk whose records do not frame
          if (reported_.insert({u.offset, kChunkKey}).second) {
            count_skipped_chunk(u.offset, 0);
            problem(kind, s.offset, "Chunk", what_of(s));
          }
          if (stop_on_damage && !damage_status().ok()) return s;
          continue;
        }
        if (stop_on_damage && !damage_status().ok()) return damage_status();
      } else {
        std::vector<uint8_t> hdr;
        Status s = read_raw(u.offset, kRecordPrefixSize, hdr);
        if (!s.ok()) return s;
        const uint64_t len = bytes::get_u64_at(hdr.data() + 1);
        s = read_raw(u.offset + kRecordPrefixSize, len, buf);
        if (!s.ok()) return s;
        MessageView m;
        m.channel_id = bytes::get_u16_at(buf.data());
        m.sequence = bytes::get_u32_at(buf.data() + 2);
        m.log_time = bytes::get_u64_at(buf.data() + 6);
        m.publish_time = bytes::get_u64_at(buf.data() + 14);
        m.data = buf.data() + kMessageHeaderSize;
        m.size = len - kMessageHeaderSize;
        m.record_offset = u.offset;
        if (unknown(m)) {
          if (stop_on_damage && !damage_status().ok()) return damage_status();
          continue;
        }
        if (wanted(m.channel_id)) pending.push_back(m);
      }
    }
    if (order == ReadOrder::kLogTime) {
      std::stable_sort(
          pending.begin(), pending.end(),
          [](const MessageView& a, const MessageView& x) { return a.log_time < x.log_time; });
    }
    for (MessageView& m : pending) {
      resolve(m);
      if (!cb(m)) return {};
    }
    gi = ge;
  }
  return {};
}

}  // namespace kite::mcap
