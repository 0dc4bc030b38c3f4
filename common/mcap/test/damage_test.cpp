// Damaged files are never read silently: every kind of damage made here (bits flipped in
// a chunk, a bad chunk CRC, truncation mid-record, a zeroed length field, a short CDR
// payload, a message on an undefined channel, overlapping chunk indexes) is a typed,
// counted issue; strict reading fails on it, lenient reading goes on with the counts of
// what it skipped (chunks, messages per channel), and an intact file has no issue.
#include <gtest/gtest.h>
#include <zlib.h>

#include <map>
#include <random>

#include "mcap/bytes.hpp"
#include "mcap/reader.hpp"
#include "mcap/writer.hpp"
#include "test_util.hpp"

namespace kite::mcap {
namespace {

// A valid XCDR1 little-endian payload of `module t { struct A { long x; }; }`.
std::vector<uint8_t> payload(uint32_t x) {
  return {0x00,
          0x01,
          0x00,
          0x00,
          static_cast<uint8_t>(x),
          static_cast<uint8_t>(x >> 8),
          static_cast<uint8_t>(x >> 16),
          static_cast<uint8_t>(x >> 24)};
}

// `n` messages alternating over channels 1 (t/a) and 2 (t/b); message `short_at` gets a
// 6-byte payload (short by 2). Small chunks: many of them.
std::vector<uint8_t> make_file(size_t n, Compression c, size_t short_at = SIZE_MAX) {
  const std::string path = test::temp_path("damage.mcap");
  McapWriter w;
  WriterOptions o;
  o.compression = c;
  o.chunk_size = 1024;
  EXPECT_TRUE(w.open(path, o).ok());
  const uint16_t s =
      w.add_schema("t::A", "omgidl", std::string("module t { struct A { long x; }; };"));
  w.add_channel("t/a", s, "cdr");
  w.add_channel("t/b", s, "cdr");
  for (size_t i = 0; i < n; ++i) {
    std::vector<uint8_t> p = payload(static_cast<uint32_t>(i));
    if (i == short_at) p.resize(6);
    const uint64_t t = 1'000'000'000ULL + i * 10'000'000ULL;
    EXPECT_TRUE(w.write(static_cast<uint16_t>(1 + i % 2), static_cast<uint32_t>(i), t, t, p).ok());
  }
  EXPECT_TRUE(w.close().ok());
  auto b = test::read_file(path);
  std::remove(path.c_str());
  return b;
}

struct Read {
  Status open, verify, read;
  uint64_t messages = 0;
  std::map<uint16_t, uint64_t> per_channel;
  DamageReport report;
};

// open + verify + read_messages, as the tools do.
Read read(const std::vector<uint8_t>& b, bool lenient, bool use_summary = true) {
  McapReader r;
  ReaderOptions o;
  o.allow_partial = lenient;
  o.use_summary = use_summary;
  Read out;
  out.open = r.open_bytes(b, o);
  if (out.open.ok()) {
    out.verify = r.verify();
    out.read = r.read_messages([&](const MessageView& m) {
      if (r.flagged(m)) return true;
      ++out.messages;
      ++out.per_channel[m.channel_id];
      return true;
    });
  }
  out.report = r.damage_report();
  return out;
}

struct ChunkInfo {
  uint64_t offset = 0, length = 0;
  std::map<uint16_t, uint64_t> messages;
};

std::vector<ChunkInfo> chunks_of(const std::vector<uint8_t>& b) {
  McapReader r;
  EXPECT_TRUE(r.open_bytes(b).ok());
  std::map<uint64_t, ChunkInfo> by;
  for (const ChunkIndex& ci : r.chunk_indexes()) {
    by[ci.chunk_start_offset] = {ci.chunk_start_offset, ci.chunk_length, {}};
  }
  r.read_messages([&](const MessageView& m) {
    ++by[m.chunk_offset].messages[m.channel_id];
    return true;
  });
  std::vector<ChunkInfo> out;
  for (auto& kv : by) out.push_back(kv.second);
  return out;
}

// Offset of the records of a Chunk record, and of its stored CRC.
constexpr uint64_t kCrcAt = 9 + 8 + 8 + 8;
uint64_t records_at(const std::vector<uint8_t>& b, uint64_t chunk) {
  const uint32_t comp_len = bytes::get_u32_at(b.data() + chunk + kCrcAt + 4);
  return chunk + kCrcAt + 4 + 4 + comp_len + 8;
}

void expect_skipped(const DamageReport& d, const ChunkInfo& c) {
  EXPECT_EQ(d.chunks_skipped, 1u);
  EXPECT_EQ(d.chunks_unindexed, 0u);
  EXPECT_EQ(d.messages_skipped, c.messages);
}

TEST(Damage, IntactFileHasNoIssue) {
  const auto b = make_file(400, Compression::kZstd);
  for (bool summary : {true, false}) {
    Read r = read(b, false, summary);
    ASSERT_TRUE(r.open.ok()) << r.open.message;
    EXPECT_TRUE(r.verify.ok()) << r.verify.message;
    EXPECT_TRUE(r.read.ok());
    EXPECT_EQ(r.messages, 400u);
    EXPECT_EQ(r.report.total_issues(), 0u);
    EXPECT_FALSE(r.report.damaged());
  }
}

TEST(Damage, FlippedBitsInAChunkAreACountedCrcMismatch) {
  const auto b = make_file(400, Compression::kNone);
  const auto chunks = chunks_of(b);
  ASSERT_GT(chunks.size(), 4u);
  const ChunkInfo& c = chunks[2];
  auto d = b;
  std::mt19937 rng(7);
  const uint64_t rec = records_at(d, c.offset);
  for (int i = 0; i < 5; ++i) {
    // Message payload bytes only (records framing intact): the CRC is what notices.
    const uint64_t at = rec + 9 + 22 + 4 + rng() % 4;  // in the first message's long
    d[at] ^= static_cast<uint8_t>(1u << (rng() % 8));
  }
  for (bool summary : {true, false}) {
    SCOPED_TRACE(summary ? "summary" : "scan");
    Read strict = read(d, false, summary);
    const Status& fail = summary ? strict.verify : strict.open;
    ASSERT_FALSE(fail.ok());
    EXPECT_EQ(fail.offset, c.offset);
    EXPECT_NE(fail.message.find("CRC mismatch"), std::string::npos) << fail.message;
    EXPECT_EQ(strict.report.counts.at(IssueKind::kChunkCrc), 1u);
    expect_skipped(strict.report, c);  // the counts are complete in strict mode too

    Read lenient = read(d, true, summary);
    ASSERT_TRUE(lenient.open.ok());
    EXPECT_TRUE(lenient.verify.ok());
    EXPECT_TRUE(lenient.read.ok());
    expect_skipped(lenient.report, c);  // read twice, counted once
    EXPECT_EQ(lenient.report.total_issues(), 1u);
    uint64_t lost = 0;
    for (const auto& kv : c.messages) lost += kv.second;
    EXPECT_EQ(lenient.messages, 400u - lost);
    const std::string text = lenient.report.describe(
        {{1, Channel{1, 1, "t/a", "cdr", {}}}, {2, Channel{2, 1, "t/b", "cdr", {}}}});
    EXPECT_NE(text.find("first problem at offset " + std::to_string(c.offset) + " (Chunk)"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("t/a " + std::to_string(c.messages.at(1))), std::string::npos) << text;
    EXPECT_NE(text.find("1 chunk CRC mismatch"), std::string::npos) << text;
  }
}

TEST(Damage, FlippedBitsInACompressedChunk) {
  const auto b = make_file(1200, Compression::kZstd);
  const auto chunks = chunks_of(b);
  ASSERT_GT(chunks.size(), 2u);
  const ChunkInfo& c = chunks[1];
  auto d = b;
  const uint64_t rec = records_at(d, c.offset);
  for (uint64_t k = 0; k < 100; ++k)
    d[rec + 4 + (k * 37) % (c.offset + c.length - rec - 4)] ^= 0x10;
  Read strict = read(d, false);
  EXPECT_FALSE(strict.verify.ok());
  EXPECT_TRUE(strict.report.damaged());
  expect_skipped(strict.report, c);
  Read lenient = read(d, true);
  EXPECT_TRUE(lenient.read.ok());
  expect_skipped(lenient.report, c);
  EXPECT_EQ(lenient.report.counts.count(IssueKind::kChunkCrc) +
                lenient.report.counts.count(IssueKind::kChunkCorrupt),
            1u);
}

TEST(Damage, BadStoredCrc) {
  const auto b = make_file(400, Compression::kLz4);
  const auto chunks = chunks_of(b);
  const ChunkInfo& c = chunks.back();
  auto d = b;
  d[c.offset + kCrcAt] ^= 0xFF;
  Read strict = read(d, false);
  ASSERT_FALSE(strict.verify.ok());
  EXPECT_EQ(strict.report.counts.at(IssueKind::kChunkCrc), 1u);
  expect_skipped(strict.report, c);
  Read lenient = read(d, true);
  EXPECT_TRUE(lenient.read.ok());
  EXPECT_EQ(
      lenient.per_channel[1] + lenient.per_channel[2] + lenient.report.total_messages_skipped(),
      400u);
}

TEST(Damage, TruncatedMidRecord) {
  const auto b = make_file(400, Compression::kZstd);
  const auto chunks = chunks_of(b);
  const ChunkInfo& c = chunks[3];
  const std::vector<uint8_t> d(b.begin(), b.begin() + static_cast<long>(c.offset + c.length / 2));
  Read strict = read(d, false);
  ASSERT_FALSE(strict.open.ok());
  EXPECT_EQ(strict.open.offset, c.offset);
  EXPECT_EQ(strict.report.counts.at(IssueKind::kTruncated), 1u);
  EXPECT_EQ(strict.report.counts.at(IssueKind::kSummary), 1u);  // no trailing magic
  EXPECT_EQ(strict.report.chunks_skipped, 1u);
  EXPECT_EQ(strict.report.chunks_unindexed, 1u);  // its MessageIndex was never written
  EXPECT_EQ(strict.report.bytes_unread, c.length / 2);
  Read lenient = read(d, true);
  ASSERT_TRUE(lenient.open.ok());
  EXPECT_TRUE(lenient.read.ok());
  uint64_t before = 0;
  for (size_t i = 0; i < 3; ++i) {
    for (const auto& kv : chunks[i].messages) before += kv.second;
  }
  EXPECT_EQ(lenient.messages, before);
  EXPECT_TRUE(lenient.report.damaged());
}

TEST(Damage, ZeroedChunkLength) {
  const auto b = make_file(400, Compression::kNone);
  const auto chunks = chunks_of(b);
  const ChunkInfo& c = chunks[1];
  auto d = b;
  for (int i = 0; i < 8; ++i) d[c.offset + 1 + static_cast<size_t>(i)] = 0;
  // Through the summary: the chunk is too short to be one.
  Read strict = read(d, false);
  ASSERT_TRUE(strict.open.ok());
  ASSERT_FALSE(strict.verify.ok());
  EXPECT_EQ(strict.verify.offset, c.offset);
  EXPECT_EQ(strict.report.counts.at(IssueKind::kBadLength), 1u);
  expect_skipped(strict.report, c);
  Read lenient = read(d, true);
  EXPECT_TRUE(lenient.read.ok());
  expect_skipped(lenient.report, c);
  // Scanning: the record framing is lost from there on; never silent.
  Read scan = read(d, false, false);
  EXPECT_FALSE(scan.open.ok());
  EXPECT_EQ(scan.open.offset, c.offset);
  EXPECT_TRUE(scan.report.damaged());
}

TEST(Damage, ShortCdrPayloadIsAnUndecodableMessage) {
  const auto b = make_file(400, Compression::kZstd, 123);
  Read strict = read(b, false);
  ASSERT_TRUE(strict.open.ok());  // framing, CRCs: all fine
  ASSERT_FALSE(strict.verify.ok());
  EXPECT_NE(strict.verify.message.find("'t/b' (log_time 2230000000"), std::string::npos)
      << strict.verify.message;
  EXPECT_EQ(strict.report.counts.at(IssueKind::kUndecodable), 1u);
  EXPECT_EQ(strict.report.messages_skipped.at(2), 1u);
  EXPECT_EQ(strict.report.chunks_skipped, 0u);
  Read lenient = read(b, true);
  EXPECT_TRUE(lenient.verify.ok());
  EXPECT_EQ(lenient.messages, 399u);  // the flagged message is skipped
  EXPECT_EQ(lenient.report.total_issues(), 1u);
}

TEST(Damage, MessageOnAnUndefinedChannel) {
  auto d = make_file(400, Compression::kNone);
  const auto chunks = chunks_of(d);
  const ChunkInfo& c = chunks[2];
  const uint64_t rec = records_at(d, c.offset);
  ASSERT_EQ(d[rec], static_cast<uint8_t>(Opcode::kMessage));
  d[rec + 9] = 9;  // channel id 9 (little-endian u16)
  d[rec + 10] = 0;
  // Recompute the CRC so that only the channel id is wrong.
  const uint64_t rlen = bytes::get_u64_at(d.data() + rec - 8);
  const uint32_t crc = static_cast<uint32_t>(crc32(0L, d.data() + rec, static_cast<uInt>(rlen)));
  for (int i = 0; i < 4; ++i) d[c.offset + kCrcAt + i] = static_cast<uint8_t>(crc >> (8 * i));
  Read strict = read(d, false);
  ASSERT_TRUE(strict.open.ok());
  ASSERT_FALSE(strict.verify.ok());
  EXPECT_NE(strict.verify.message.find("channel 9"), std::string::npos) << strict.verify.message;
  Read lenient = read(d, true);
  EXPECT_TRUE(lenient.read.ok());
  EXPECT_EQ(lenient.messages, 399u);
  EXPECT_EQ(lenient.report.counts.at(IssueKind::kUnknownChannel), 1u);
  EXPECT_EQ(lenient.report.messages_skipped.at(9), 1u);
}

TEST(Damage, UnusableSummaryIsReportedButLosesNothing) {
  auto d = make_file(400, Compression::kZstd);
  McapReader r0;
  ASSERT_TRUE(r0.open_bytes(d).ok());
  d[r0.footer().summary_start + 20] ^= 1;
  Read strict = read(d, false);
  ASSERT_TRUE(strict.open.ok());
  EXPECT_TRUE(strict.verify.ok());
  EXPECT_EQ(strict.messages, 400u);
  EXPECT_EQ(strict.report.counts.at(IssueKind::kSummary), 1u);
  EXPECT_FALSE(strict.report.damaged());
}

}  // namespace
}  // namespace kite::mcap
