// Writer/reader/recover tests: round trips per compression, summary == linear scan,
// statistics, log-time order, and every kind of bad input (truncation at many offsets,
// bad magic, CRC corruption, unknown compression, lengths past EOF, random mutations).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include "mcap/bytes.hpp"
#include "mcap/reader.hpp"
#include "mcap/recover.hpp"
#include "mcap/writer.hpp"
#include "test_util.hpp"

namespace kite::mcap {
namespace {

using test::read_file;
using test::temp_path;
using test::write_file;

struct Msg {
  uint16_t channel;
  uint32_t seq;
  uint64_t log_time;
  uint64_t publish_time;
  std::vector<uint8_t> data;
  bool operator==(const Msg& o) const {
    return channel == o.channel && seq == o.seq && log_time == o.log_time &&
           publish_time == o.publish_time && data == o.data;
  }
};

// Three channels at 100 Hz with payloads of varying size; log times jitter so that they
// are not monotonic (as with several DDS readers feeding one writer).
std::vector<Msg> make_messages(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Msg> out;
  uint64_t t0 = 1'765'000'000'000'000'000ULL;
  for (size_t i = 0; i < n; ++i) {
    Msg m;
    m.channel = static_cast<uint16_t>(1 + i % 3);
    m.seq = static_cast<uint32_t>(i / 3);
    m.publish_time = t0 + (i / 3) * 10'000'000ULL;
    m.log_time = m.publish_time + 100'000 + rng() % 3'000'000;
    m.data.resize(8 + rng() % 120);
    for (auto& b : m.data) b = static_cast<uint8_t>(rng() % 7);  // compressible
    out.push_back(std::move(m));
  }
  return out;
}

Status write_file_with(const std::string& path, const std::vector<Msg>& msgs, Compression c,
                       uint64_t chunk_size = 4096) {
  McapWriter w;
  WriterOptions o;
  o.compression = c;
  o.chunk_size = chunk_size;
  Status s = w.open(path, o);
  if (!s.ok()) return s;
  uint16_t sa =
      w.add_schema("test::A", "omgidl", std::string("module test { struct A { long x; }; };"));
  uint16_t sb =
      w.add_schema("test::B", "omgidl", std::string("module test { struct B { double y; }; };"));
  w.add_channel("kite/a", sa, "cdr", {{"reliability", "reliable"}, {"durability", "volatile"}});
  w.add_channel("kite/b", sb, "cdr", {{"reliability", "best_effort"}});
  w.add_channel("kite/c", sa, "cdr");
  w.write_metadata("run", {{"scenario", "test"}});
  for (const Msg& m : msgs) {
    s = w.write(m.channel, m.seq, m.log_time, m.publish_time, m.data);
    if (!s.ok()) return s;
  }
  return w.close();
}

std::vector<Msg> read_all(McapReader& r, ReadOrder order, Status* status = nullptr) {
  std::vector<Msg> out;
  Status s = r.read_messages(
      [&](const MessageView& v) {
        out.push_back({v.channel_id, v.sequence, v.log_time, v.publish_time,
                       std::vector<uint8_t>(v.data, v.data + v.size)});
        return true;
      },
      order);
  if (status != nullptr) *status = s;
  return out;
}

class RoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(RoundTrip, WritesAndReadsEveryMessageThroughTheSummary) {
  const std::string path = temp_path(std::string("rt_") + compression_name(GetParam()) + ".mcap");
  auto msgs = make_messages(3000, 1);
  ASSERT_TRUE(write_file_with(path, msgs, GetParam()).ok());

  McapReader r;
  Status s = r.open(path);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_TRUE(r.summary_used());
  EXPECT_TRUE(r.problems().empty());
  ASSERT_EQ(r.channels().size(), 3u);
  EXPECT_EQ(r.channels().at(1).topic, "kite/a");
  EXPECT_EQ(r.channels().at(1).metadata.at("reliability"), "reliable");
  EXPECT_EQ(r.schemas().at(2).name, "test::B");
  EXPECT_EQ(r.schemas().at(2).encoding, "omgidl");
  EXPECT_GT(r.chunk_indexes().size(), 10u);
  for (const ChunkIndex& ci : r.chunk_indexes()) {
    EXPECT_EQ(ci.compression, compression_name(GetParam()));
  }

  const Statistics& st = r.statistics();
  EXPECT_EQ(st.message_count, msgs.size());
  EXPECT_EQ(st.channel_count, 3u);
  EXPECT_EQ(st.schema_count, 2u);
  EXPECT_EQ(st.metadata_count, 1u);
  EXPECT_EQ(st.chunk_count, r.chunk_indexes().size());
  EXPECT_EQ(st.channel_message_counts.at(1), 1000u);
  EXPECT_EQ(st.channel_message_counts.at(2), 1000u);
  uint64_t lo = UINT64_MAX, hi = 0;
  for (const Msg& m : msgs) {
    lo = std::min(lo, m.log_time);
    hi = std::max(hi, m.log_time);
  }
  EXPECT_EQ(st.message_start_time, lo);
  EXPECT_EQ(st.message_end_time, hi);

  Status rs;
  auto got = read_all(r, ReadOrder::kFile, &rs);
  ASSERT_TRUE(rs.ok()) << rs.message;
  EXPECT_TRUE(got == msgs);

  auto by_time = read_all(r, ReadOrder::kLogTime, &rs);
  ASSERT_TRUE(rs.ok());
  ASSERT_EQ(by_time.size(), msgs.size());
  for (size_t i = 1; i < by_time.size(); ++i) {
    ASSERT_LE(by_time[i - 1].log_time, by_time[i].log_time) << i;
  }
  auto sorted = msgs;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const Msg& a, const Msg& b) { return a.log_time < b.log_time; });
  EXPECT_TRUE(by_time == sorted);

  std::vector<std::string> problems;
  ASSERT_TRUE(check_file(path, problems).ok());
  EXPECT_TRUE(problems.empty()) << problems.front();
  std::remove(path.c_str());
}

TEST_P(RoundTrip, SummaryAgreesWithLinearScan) {
  const std::string path = temp_path(std::string("scan_") + compression_name(GetParam()) + ".mcap");
  auto msgs = make_messages(1500, 2);
  ASSERT_TRUE(write_file_with(path, msgs, GetParam()).ok());
  McapReader indexed, linear;
  ASSERT_TRUE(indexed.open(path).ok());
  ReaderOptions lo;
  lo.use_summary = false;
  ASSERT_TRUE(linear.open(path, lo).ok());
  EXPECT_TRUE(indexed.summary_used());
  EXPECT_FALSE(linear.summary_used());
  EXPECT_EQ(indexed.schemas(), linear.schemas());
  EXPECT_EQ(indexed.channels(), linear.channels());
  EXPECT_TRUE(indexed.statistics() == linear.statistics());
  EXPECT_EQ(indexed.chunk_indexes(), linear.chunk_indexes());
  EXPECT_EQ(linear.scan_report().chunks_ok, indexed.chunk_indexes().size());
  EXPECT_TRUE(read_all(indexed, ReadOrder::kFile) == read_all(linear, ReadOrder::kFile));
  std::remove(path.c_str());
}

INSTANTIATE_TEST_SUITE_P(Compressions, RoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kLz4,
                                           Compression::kZstd),
                         [](const auto& p) {
                           return std::string(
                               p.param == Compression::kNone ? "none" : compression_name(p.param));
                         });

TEST(Writer, EmptyRecordingIsValid) {
  const std::string path = temp_path("empty.mcap");
  McapWriter w;
  ASSERT_TRUE(w.open(path).ok());
  ASSERT_TRUE(w.close().ok());
  McapReader r;
  ASSERT_TRUE(r.open(path).ok());
  EXPECT_EQ(r.statistics().message_count, 0u);
  std::vector<std::string> problems;
  ASSERT_TRUE(check_file(path, problems).ok());
  EXPECT_TRUE(problems.empty());
  std::remove(path.c_str());
}

TEST(Writer, RejectsBadOptionsAndUnknownIds) {
  WriterOptions o;
  o.chunk_size = 10;
  EXPECT_NE(o.validate().find("chunk_size"), std::string::npos);
  McapWriter w;
  EXPECT_FALSE(w.open(temp_path("bad.mcap"), o).ok());
  ASSERT_TRUE(w.open(temp_path("bad.mcap")).ok());
  EXPECT_EQ(w.add_channel("x", 7, "cdr"), 0);  // schema 7 does not exist
  EXPECT_NE(w.last_error().message.find("unknown schema id 7"), std::string::npos);
  std::remove(temp_path("bad.mcap").c_str());
}

TEST(Writer, ChunkDurationBoundsWhatACrashLoses) {
  const std::string path = temp_path("dur.mcap");
  McapWriter w;
  WriterOptions o;
  o.chunk_duration_ns = 500'000'000;  // 0.5 s
  ASSERT_TRUE(w.open(path, o).ok());
  uint16_t ch = w.add_channel("t", 0, "cdr");
  std::vector<uint8_t> d(16, 1);
  for (int i = 0; i < 300; ++i) {
    ASSERT_TRUE(w.write(ch, static_cast<uint32_t>(i), i * 10'000'000ULL, 0, d).ok());
  }
  ASSERT_TRUE(w.close().ok());
  McapReader r;
  ASSERT_TRUE(r.open(path).ok());
  // 3 s of data in chunks of <= 0.5 s.
  EXPECT_GE(r.chunk_indexes().size(), 6u);
  for (const ChunkIndex& ci : r.chunk_indexes()) {
    EXPECT_LE(ci.message_end_time - ci.message_start_time, 500'000'000u);
  }
  std::remove(path.c_str());
}

// Offset of the first Chunk record (from the summary).
uint64_t first_chunk(const std::string& path, uint64_t* second = nullptr) {
  McapReader r;
  EXPECT_TRUE(r.open(path).ok());
  if (second != nullptr) *second = r.chunk_indexes().at(1).chunk_start_offset;
  return r.chunk_indexes().at(0).chunk_start_offset;
}

// Chunk boundaries and message counts of an intact file, to predict what survives a cut.
std::vector<std::pair<uint64_t, uint64_t>> chunk_ends_and_counts(const std::string& path) {
  McapReader r;
  EXPECT_TRUE(r.open(path).ok());
  std::map<uint64_t, uint64_t> per_chunk;
  r.read_messages([&](const MessageView& v) {
    ++per_chunk[v.chunk_offset];
    return true;
  });
  std::vector<std::pair<uint64_t, uint64_t>> out;
  for (const ChunkIndex& ci : r.chunk_indexes()) {
    out.emplace_back(ci.chunk_start_offset + ci.chunk_length, per_chunk[ci.chunk_start_offset]);
  }
  return out;
}

TEST(BadInput, TruncatedAtManyOffsetsGivesCleanErrorsAndRecoverSalvagesEveryCompleteChunk) {
  for (Compression c : {Compression::kNone, Compression::kZstd}) {
    const std::string path = temp_path("trunc.mcap");
    const std::string cut = temp_path("trunc_cut.mcap");
    const std::string fixed = temp_path("trunc_fixed.mcap");
    auto msgs = make_messages(900, 3);
    ASSERT_TRUE(write_file_with(path, msgs, c).ok());
    const auto full = read_file(path);
    const auto chunks = chunk_ends_and_counts(path);
    ASSERT_GT(chunks.size(), 3u);
    const uint64_t c0 = first_chunk(path);
    const uint64_t step = std::max<uint64_t>(1, full.size() / 97);
    for (uint64_t n = 0; n < full.size(); n += (n < 64 ? 1 : step)) {
      SCOPED_TRACE("cut at " + std::to_string(n) + " of " + std::to_string(full.size()));
      write_file(cut, std::vector<uint8_t>(full.begin(), full.begin() + static_cast<long>(n)));
      McapReader strict;
      Status s = strict.open(cut);
      Status rs;
      if (s.ok()) {
        // Opening can succeed when only the summary is cut (then a scan is complete up to
        // DataEnd) - reading must then still give the full data or a clean error.
        auto got = read_all(strict, ReadOrder::kFile, &rs);
        if (rs.ok()) {
          EXPECT_TRUE(got == msgs);
        }
      } else {
        EXPECT_NE(s.message.find("offset "), std::string::npos) << s.message;
      }
      McapReader partial;
      ReaderOptions po;
      po.allow_partial = true;
      Status ps = partial.open(cut, po);
      if (n < 8 + 9 + 21) {  // magic + Header("", "kite_mcap 0.1")
        EXPECT_FALSE(ps.ok());
        continue;
      }
      ASSERT_TRUE(ps.ok()) << ps.message;
      uint64_t expected = 0;
      for (const auto& ec : chunks) expected += ec.first <= n ? ec.second : 0;
      auto got = read_all(partial, ReadOrder::kFile, &rs);
      ASSERT_TRUE(rs.ok()) << rs.message;
      ASSERT_GE(got.size(), expected);
      ASSERT_TRUE(std::equal(got.begin(), got.end(), msgs.begin()));

      RecoverReport rep;
      Status r = recover(cut, fixed, WriterOptions{}, &rep);
      ASSERT_TRUE(r.ok()) << r.message;
      EXPECT_EQ(rep.messages, got.size());
      std::vector<std::string> problems;
      ASSERT_TRUE(check_file(fixed, problems).ok());
      EXPECT_TRUE(problems.empty()) << problems.front();
      McapReader rr;
      ASSERT_TRUE(rr.open(fixed).ok());
      EXPECT_TRUE(rr.summary_used());
      if (n >= c0) {
        EXPECT_EQ(rr.channels().size(), 3u);  // written before the first chunk
      }
      auto rec = read_all(rr, ReadOrder::kFile);
      ASSERT_EQ(rec.size(), got.size());
      EXPECT_TRUE(std::equal(rec.begin(), rec.end(), msgs.begin()));
    }
    std::remove(path.c_str());
    std::remove(cut.c_str());
    std::remove(fixed.c_str());
  }
}

TEST(BadInput, KilledWriterLeavesEveryClosedChunkReadable) {
  const std::string path = temp_path("killed.mcap");
  const std::string snap = temp_path("killed_snapshot.mcap");
  const std::string fixed = temp_path("killed_fixed.mcap");
  auto msgs = make_messages(1000, 4);
  McapWriter w;
  WriterOptions o;
  o.compression = Compression::kLz4;
  o.chunk_size = 4096;
  ASSERT_TRUE(w.open(path, o).ok());
  uint16_t s =
      w.add_schema("test::A", "omgidl", std::string("module test { struct A { long x; }; };"));
  for (int i = 0; i < 3; ++i) w.add_channel("kite/" + std::to_string(i), s, "cdr");
  size_t written = 0;
  for (const Msg& m : msgs) {
    ASSERT_TRUE(w.write(m.channel, m.seq, m.log_time, m.publish_time, m.data).ok());
    ++written;
    if (written == 700) break;
  }
  // The file as a SIGKILL would leave it now: what the kernel has (the writer flushed
  // each closed chunk), nothing of the open chunk, no summary.
  const uint64_t closed = w.statistics().chunk_count;
  ASSERT_GT(closed, 3u);
  write_file(snap, read_file(path));
  RecoverReport rep;
  Status r = recover(snap, fixed, WriterOptions{}, &rep);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(rep.chunks_salvaged, closed);
  EXPECT_EQ(rep.chunks_dropped, 0u);
  McapReader rr;
  ASSERT_TRUE(rr.open(fixed).ok());
  auto rec = read_all(rr, ReadOrder::kFile);
  ASSERT_GT(rec.size(), 500u);
  ASSERT_LE(rec.size(), 700u);
  EXPECT_TRUE(std::equal(rec.begin(), rec.end(), msgs.begin()));
  ASSERT_TRUE(w.close().ok());
  for (const auto& p : {path, snap, fixed}) std::remove(p.c_str());
}

TEST(BadInput, BadMagicNamesOffsetZero) {
  McapReader r;
  Status s = r.open_bytes({'P', 'K', 3, 4, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message.find("offset 0: bad magic"), std::string::npos) << s.message;
  EXPECT_FALSE(r.open_bytes({0x89, 'M'}).ok());
  EXPECT_FALSE(r.open(temp_path("does_not_exist.mcap")).ok());
}

TEST(BadInput, CrcCorruptionIsDetectedWithTheChunkOffset) {
  const std::string path = temp_path("crc.mcap");
  const std::string fixed = temp_path("crc_fixed.mcap");
  auto msgs = make_messages(600, 5);
  ASSERT_TRUE(write_file_with(path, msgs, Compression::kNone).ok());
  uint64_t second = 0;
  first_chunk(path, &second);
  auto b = read_file(path);
  b[second + 9 + 8 + 8 + 8 + 4 + 4 + 8 + 40] ^= 0x5A;  // inside the records of chunk 2
  write_file(path, b);

  McapReader r;
  ASSERT_TRUE(r.open(path).ok());  // the summary is intact
  Status rs;
  read_all(r, ReadOrder::kFile, &rs);
  ASSERT_FALSE(rs.ok());
  EXPECT_EQ(rs.offset, second);
  EXPECT_NE(rs.message.find("CRC mismatch"), std::string::npos) << rs.message;
  EXPECT_NE(rs.message.find("offset " + std::to_string(second)), std::string::npos) << rs.message;

  ReaderOptions lo;
  lo.use_summary = false;
  McapReader linear;
  Status ls = linear.open(path, lo);
  ASSERT_FALSE(ls.ok());
  EXPECT_EQ(ls.offset, second);

  std::vector<std::string> problems;
  ASSERT_TRUE(check_file(path, problems).ok());
  EXPECT_FALSE(problems.empty());

  RecoverReport rep;
  ASSERT_TRUE(recover(path, fixed, WriterOptions{}, &rep).ok());
  EXPECT_EQ(rep.chunks_dropped, 1u);
  EXPECT_GT(rep.chunks_salvaged, 3u);
  EXPECT_LT(rep.messages, msgs.size());
  std::remove(path.c_str());
  std::remove(fixed.c_str());
}

TEST(BadInput, UnknownCompressionIsNamed) {
  const std::string path = temp_path("comp.mcap");
  ASSERT_TRUE(write_file_with(path, make_messages(300, 6), Compression::kZstd).ok());
  const uint64_t c0 = first_chunk(path);
  auto b = read_file(path);
  const uint64_t name_at = c0 + 9 + 8 + 8 + 8 + 4 + 4;
  ASSERT_EQ(std::string(b.begin() + static_cast<long>(name_at),
                        b.begin() + static_cast<long>(name_at) + 4),
            "zstd");
  std::memcpy(b.data() + name_at, "brot", 4);
  write_file(path, b);
  McapReader r;
  ASSERT_TRUE(r.open(path).ok());
  Status rs;
  read_all(r, ReadOrder::kFile, &rs);
  ASSERT_FALSE(rs.ok());
  EXPECT_EQ(rs.offset, c0);
  EXPECT_NE(rs.message.find("unknown compression 'brot'"), std::string::npos) << rs.message;
  std::remove(path.c_str());
}

TEST(BadInput, RecordLengthPastEndOfFileIsReportedWithoutAllocatingIt) {
  const std::string path = temp_path("len.mcap");
  ASSERT_TRUE(write_file_with(path, make_messages(300, 7), Compression::kNone).ok());
  const uint64_t c0 = first_chunk(path);
  auto b = read_file(path);
  for (int i = 0; i < 8; ++i) b[c0 + 1 + static_cast<size_t>(i)] = 0xFF;  // length 2^64-1
  McapReader r;
  ReaderOptions lo;
  lo.use_summary = false;
  Status s = r.open_bytes(b, lo);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.offset, c0);
  EXPECT_NE(s.message.find("Chunk record length 18446744073709551615 runs past end of file"),
            std::string::npos)
      << s.message;
  // Through the summary the same chunk fails when read, with the same offset.
  ASSERT_TRUE(r.open_bytes(b).ok());
  Status rs;
  read_all(r, ReadOrder::kFile, &rs);
  ASSERT_FALSE(rs.ok());
  EXPECT_EQ(rs.offset, c0);
  // A bogus uncompressed_size is capped, not allocated.
  auto b2 = read_file(path);
  for (int i = 0; i < 8; ++i) b2[c0 + 9 + 16 + static_cast<size_t>(i)] = 0x7F;
  ASSERT_TRUE(r.open_bytes(b2).ok());
  read_all(r, ReadOrder::kFile, &rs);
  ASSERT_FALSE(rs.ok());
  EXPECT_NE(rs.message.find("uncompressed_size"), std::string::npos) << rs.message;
  std::remove(path.c_str());
}

TEST(BadInput, CorruptSummaryFallsBackToScan) {
  const std::string path = temp_path("sum.mcap");
  auto msgs = make_messages(300, 8);
  ASSERT_TRUE(write_file_with(path, msgs, Compression::kLz4).ok());
  McapReader r0;
  ASSERT_TRUE(r0.open(path).ok());
  auto b = read_file(path);
  b[r0.footer().summary_start + 20] ^= 1;
  McapReader r;
  ASSERT_TRUE(r.open_bytes(b).ok());
  EXPECT_FALSE(r.summary_used());
  ASSERT_FALSE(r.problems().empty());
  EXPECT_NE(r.problems()[0].message.find("summary CRC mismatch"), std::string::npos);
  EXPECT_TRUE(read_all(r, ReadOrder::kFile) == msgs);
  std::remove(path.c_str());
}

// A file made of loose records only (as a non-chunking writer makes it), no summary.
TEST(Reader, LooseMessagesAreReadAndRecovered) {
  using namespace bytes;
  std::vector<uint8_t> f(kMagic, kMagic + 8);
  size_t a = begin_record(f, 0x01);
  put_string(f, "");
  put_string(f, "hand");
  end_record(f, a);
  a = begin_record(f, 0x03);
  put_u16(f, 1);
  put_string(f, "m::T");
  put_string(f, "omgidl");
  put_u32(f, 0);
  end_record(f, a);
  a = begin_record(f, 0x04);
  put_u16(f, 1);
  put_u16(f, 1);
  put_string(f, "loose");
  put_string(f, "cdr");
  put_u32(f, 0);
  end_record(f, a);
  for (uint32_t i = 0; i < 5; ++i) {
    a = begin_record(f, 0x05);
    put_u16(f, 1);
    put_u32(f, i);
    put_u64(f, 100 - i);
    put_u64(f, 7);
    put_u8(f, static_cast<uint8_t>(i));
    end_record(f, a);
  }
  a = begin_record(f, 0x0F);
  put_u32(f, 0);
  end_record(f, a);
  a = begin_record(f, 0x02);
  put_u64(f, 0);
  put_u64(f, 0);
  put_u32(f, 0);
  end_record(f, a);
  put_raw(f, kMagic, 8);
  McapReader r;
  ASSERT_TRUE(r.open_bytes(f).ok());
  EXPECT_FALSE(r.summary_used());
  EXPECT_EQ(r.header().library, "hand");
  EXPECT_EQ(r.statistics().message_count, 5u);
  auto msgs = read_all(r, ReadOrder::kLogTime);
  ASSERT_EQ(msgs.size(), 5u);
  EXPECT_EQ(msgs[0].log_time, 96u);
  EXPECT_EQ(msgs[0].seq, 4u);
  const std::string in = temp_path("loose.mcap"), out = temp_path("loose_fixed.mcap");
  write_file(in, f);
  RecoverReport rep;
  ASSERT_TRUE(recover(in, out, WriterOptions{}, &rep).ok());
  EXPECT_EQ(rep.loose_messages, 5u);
  McapReader rr;
  ASSERT_TRUE(rr.open(out).ok());
  EXPECT_TRUE(rr.summary_used());
  EXPECT_EQ(rr.statistics().message_count, 5u);
  EXPECT_EQ(rr.channel_by_topic("loose")->schema_id, 1);
  std::remove(in.c_str());
  std::remove(out.c_str());
}

TEST(BadInput, RandomMutationsNeverCrash) {
  const std::string path = temp_path("mut.mcap");
  ASSERT_TRUE(write_file_with(path, make_messages(200, 9), Compression::kLz4, 2048).ok());
  const auto good = read_file(path);
  std::mt19937 rng(42);
  int opened = 0;
  for (int it = 0; it < 1500; ++it) {
    auto b = good;
    int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      size_t at = rng() % b.size();
      switch (rng() % 3) {
        case 0:
          b[at] = static_cast<uint8_t>(rng());
          break;
        case 1:
          b.resize(at);
          break;
        default:
          b[at] = 0xFF;
          break;
      }
      if (b.empty()) break;
    }
    ReaderOptions o;
    o.allow_partial = (it % 2) == 0;
    McapReader r;
    if (!r.open_bytes(b, o).ok()) continue;
    ++opened;
    r.read_messages([](const MessageView& v) { return v.size < (1u << 30); },
                    it % 3 == 0 ? ReadOrder::kLogTime : ReadOrder::kFile);
  }
  EXPECT_GT(opened, 0);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace kite::mcap
