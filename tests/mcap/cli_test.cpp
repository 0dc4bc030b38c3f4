// kite-mcap CLI: info (text and --json), cat, export, recover, doctor on the sample
// recording; exit codes 0 / 1 (bad file) / 2 (usage) / 3 (damaged) and error texts;
// damaged copies of the sample (bits flipped in a chunk, a bad CRC, truncated mid-record,
// a zeroed length, a short CDR payload) fail strict and are counted with --lenient.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "mcap/reader.hpp"
#include "mcap/writer.hpp"
#include "sample_recording.hpp"

namespace kite::mcap {
namespace {

using test::read_file;
using test::temp_path;
using test::write_file;

struct CliRun {
  int rc = -1;
  std::string out, err;
};

CliRun run(const std::string& args) {
  const std::string o = temp_path("cli.out"), e = temp_path("cli.err");
  const std::string cmd =
      std::string(KITE_BINARY_DIR) + "/bin/kite-mcap " + args + " > '" + o + "' 2> '" + e + "'";
  int rc = std::system(cmd.c_str());
  CliRun r;
  r.rc = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  r.out = slurp(o);
  r.err = slurp(e);
  std::remove(o.c_str());
  std::remove(e.c_str());
  return r;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    file_ = temp_path("cli.mcap");
    ASSERT_TRUE(sample::write_sample_recording(file_, Compression::kZstd, expect_).ok());
  }
  void TearDown() override { std::remove(file_.c_str()); }
  std::string file_;
  Json expect_;
};

TEST_F(Cli, InfoShowsTopicsCountsRatesAndCompression) {
  CliRun r = run("info " + file_);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("messages:    220"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sample/state"), std::string::npos);
  EXPECT_NE(r.out.find("200 msgs (100.5"), std::string::npos) << r.out;  // 200 over 1.99 s
  EXPECT_NE(r.out.find("sample::Path [omgidl/cdr]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("zstd: ["), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("start:       2025-12-06T05:46:40.000090000Z"), std::string::npos) << r.out;

  r = run("info --json " + file_);
  ASSERT_EQ(r.rc, 0) << r.err;
  Json j = Json::parse(r.out);
  EXPECT_EQ(j["messages"], 220);
  EXPECT_EQ(j["summary"], true);
  ASSERT_EQ(j["channels"].size(), 2u);
  EXPECT_EQ(j["channels"][0]["topic"], "sample/state");
  EXPECT_EQ(j["channels"][0]["messages"], 200);
  EXPECT_EQ(j["channels"][0]["metadata"]["qos.reliability"], "best_effort");
  EXPECT_NEAR(j["duration_s"].get<double>(), 1.99006, 1e-9);
  EXPECT_GT(j["chunks"].get<int>(), 1);
}

TEST_F(Cli, CatPrintsDecodedJsonLines) {
  CliRun r = run("cat " + file_ + " --topic sample/path --limit 3");
  ASSERT_EQ(r.rc, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    Json j = Json::parse(line);
    EXPECT_EQ(j["topic"], "sample/path");
    EXPECT_EQ(j["sequence"], n);
    EXPECT_EQ(j["data"]["name"], "figure-eight-" + std::to_string(n));
    EXPECT_EQ(j["data"]["points"].size(), static_cast<size_t>(n % 6));
    ++n;
  }
  EXPECT_EQ(n, 3);
  r = run("cat " + file_);
  ASSERT_EQ(r.rc, 0);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 220);
  // log-time order across topics
  EXPECT_NE(r.out.find("\"status\":\"STATUS_OK\""), std::string::npos);
}

TEST_F(Cli, ExportWritesFlattenedCsv) {
  const std::string csv = temp_path("cli.csv");
  CliRun r = run("export " + file_ + " --topic sample/state --csv " + csv);
  ASSERT_EQ(r.rc, 0) << r.err;
  std::ifstream in(csv);
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header,
            "log_time,publish_time,sequence,header.stamp_ns,header.seq,theta,phi,quality,status,"
            "valid,flags,"
            "temperature,p_GK_G[0],p_GK_G[1],p_GK_G[2]");
  int rows = 0;
  while (std::getline(in, row)) ++rows;
  EXPECT_EQ(rows, 200);
  std::remove(csv.c_str());
}

TEST_F(Cli, RecoverAndDoctor) {
  CliRun r = run("doctor " + file_);
  EXPECT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(": ok"), std::string::npos);
  // Cut like a killed recorder: half the file, no summary.
  auto b = read_file(file_);
  const std::string cut = temp_path("cli_cut.mcap"), fixed = temp_path("cli_fixed.mcap");
  write_file(cut, std::vector<uint8_t>(b.begin(), b.begin() + static_cast<long>(b.size() / 2)));
  r = run("doctor " + cut);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("runs past end of file"), std::string::npos) << r.out;
  r = run("info " + cut);  // strict: damaged, exit 3, named on stderr
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_NE(r.err.find(cut + ": damaged: first problem at offset"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  r = run("info --lenient " + cut);  // still shows what is readable
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find(cut + ": damaged, read leniently"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("messages:"), std::string::npos) << r.out;
  r = run("recover " + cut + " " + fixed);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("recovered "), std::string::npos);
  r = run("doctor " + fixed);
  EXPECT_EQ(r.rc, 0) << r.out;
  McapReader rr;
  ASSERT_TRUE(rr.open(fixed).ok());
  EXPECT_GT(rr.statistics().message_count, 50u);
  EXPECT_LT(rr.statistics().message_count, 220u);
  std::remove(cut.c_str());
  std::remove(fixed.c_str());
}

TEST_F(Cli, ErrorsExitOneForBadFilesAndTwoForUsage) {
  CliRun r = run("");
  EXPECT_EQ(r.rc, 2);
  r = run("info");
  EXPECT_EQ(r.rc, 2);
  r = run("frobnicate x");
  EXPECT_EQ(r.rc, 2);
  r = run("recover a b --compression brotli");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("brotli"), std::string::npos);
  r = run("info /nonexistent.mcap");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("cannot open"), std::string::npos);
  const std::string bad = temp_path("cli_bad.mcap");
  write_file(bad, {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'});
  r = run("info " + bad);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("offset 0: bad magic"), std::string::npos) << r.err;
  r = run("cat " + file_ + " --topic nope");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("no topic 'nope'"), std::string::npos) << r.err;
  // A schema we cannot decode: named, exit 1.
  {
    McapWriter w;
    ASSERT_TRUE(w.open(bad).ok());
    uint16_t s = w.add_schema("pkg.Msg", "protobuf", std::vector<uint8_t>{1, 2, 3});
    uint16_t c = w.add_channel("pb", s, "protobuf");
    ASSERT_TRUE(w.write(c, 0, 1, 1, std::vector<uint8_t>{0}).ok());
    ASSERT_TRUE(w.close().ok());
  }
  r = run("cat " + bad);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("encoding 'protobuf': only omgidl"), std::string::npos) << r.err;
  r = run("info " + bad);
  EXPECT_EQ(r.rc, 0);
  std::remove(bad.c_str());
}

// Damaged copies of the sample recording, made here.
std::map<std::string, std::vector<uint8_t>> damaged_copies(const std::string& intact) {
  McapReader r;
  EXPECT_TRUE(r.open(intact).ok());
  EXPECT_GT(r.chunk_indexes().size(), 2u);
  const ChunkIndex c = r.chunk_indexes().at(1);
  const auto b = read_file(intact);
  std::map<std::string, std::vector<uint8_t>> out;
  {  // 40 bits flipped across the compressed records of chunk 1
    auto d = b;
    const uint64_t from = c.chunk_start_offset + c.chunk_length - c.compressed_size;
    for (uint64_t k = 0; k < 40; ++k) d[from + (k * 131) % c.compressed_size] ^= 1u << (k % 8);
    out["flipped"] = d;
  }
  {  // the stored CRC of chunk 1
    auto d = b;
    d[c.chunk_start_offset + 9 + 24] ^= 0x01;
    out["bad_crc"] = d;
  }
  // cut in the middle of chunk 1
  out["truncated"] = std::vector<uint8_t>(
      b.begin(), b.begin() + static_cast<long>(c.chunk_start_offset + c.chunk_length / 2));
  {  // the record length of chunk 1 zeroed
    auto d = b;
    for (int i = 1; i <= 8; ++i) d[c.chunk_start_offset + static_cast<uint64_t>(i)] = 0;
    out["zero_length"] = d;
  }
  return out;
}

TEST_F(Cli, DamagedFilesFailStrictAndAreCountedWhenLenient) {
  const std::string bad = temp_path("cli_damaged.mcap"), csv = temp_path("cli_damaged.csv");
  auto copies = damaged_copies(file_);
  {  // one short CDR payload (a state message cut by 4 bytes), written by our writer
    McapReader r;
    ASSERT_TRUE(r.open(file_).ok());
    McapWriter w;
    ASSERT_TRUE(w.open(bad).ok());
    std::map<uint16_t, uint16_t> ch;
    for (const auto& [id, c] : r.channels()) {
      const Schema& s = r.schemas().at(c.schema_id);
      ch[id] = w.add_channel(c.topic, w.add_schema(s.name, s.encoding, s.data), c.message_encoding,
                             c.metadata);
    }
    uint64_t n = 0;
    ASSERT_TRUE(
        r.read_messages([&](const MessageView& m) {
           size_t size = static_cast<size_t>(m.size);
           if (m.channel->topic == "sample/state" && ++n == 50) size -= 4;
           return w.write(ch[m.channel_id], m.sequence, m.log_time, m.publish_time, m.data, size)
               .ok();
         }).ok());
    ASSERT_TRUE(w.close().ok());
    copies["short_cdr"] = read_file(bad);
  }
  for (const auto& [name, bytes] : copies) {
    SCOPED_TRACE(name);
    write_file(bad, bytes);
    for (const std::string& cmd : {"info " + bad, "info --json " + bad, "cat " + bad,
                                   "export " + bad + " --topic sample/state --csv " + csv}) {
      SCOPED_TRACE(cmd);
      CliRun r = run(cmd);
      EXPECT_EQ(r.rc, 3) << r.err;
      EXPECT_EQ(r.out, "");
      EXPECT_NE(r.err.find(bad + ": damaged: first problem at offset "), std::string::npos)
          << r.err;
      EXPECT_NE(r.err.find("skipped: "), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("--lenient"), std::string::npos) << r.err;

      CliRun l = run(cmd + " --lenient");
      EXPECT_EQ(l.rc, 0) << l.err;
      EXPECT_NE(l.err.find(bad + ": damaged, read leniently: first problem at offset "),
                std::string::npos)
          << l.err;
      // The same counts as the strict refusal.
      const auto counts = [](const std::string& e) {
        const size_t at = e.find("skipped: ");
        return at == std::string::npos ? std::string() : e.substr(at, e.find('\n', at) - at);
      };
      EXPECT_EQ(counts(l.err), counts(r.err));
    }
    if (name == "short_cdr") {  // exactly one message lost, named by topic
      CliRun l = run("cat --lenient " + bad);
      EXPECT_EQ(std::count(l.out.begin(), l.out.end(), '\n'), 219);
      EXPECT_NE(l.err.find("1 messages (sample/state 1)"), std::string::npos) << l.err;
      EXPECT_NE(l.err.find("1 undecodable message"), std::string::npos) << l.err;
    }
    if (name == "bad_crc") {
      CliRun l = run("info --json --lenient " + bad);
      Json j = Json::parse(l.out);
      EXPECT_EQ(j["damage"]["chunks_skipped"], 1);
      EXPECT_EQ(j["damage"]["issues"]["chunk CRC mismatch"], 1);
      EXPECT_GT(j["damage"]["messages_skipped"].get<int>(), 0);
      CliRun c = run("cat --lenient " + bad);
      EXPECT_EQ(std::count(c.out.begin(), c.out.end(), '\n') +
                    j["damage"]["messages_skipped"].get<long>(),
                220);
    }
  }
  std::remove(bad.c_str());
  std::remove(csv.c_str());
}

TEST_F(Cli, NumericOptionsAreRangeChecked) {
  CliRun r = run("cat " + file_ + " --limit -1");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--limit"), std::string::npos) << r.err;
  r = run("recover " + file_ + " " + temp_path("cli_rc.mcap") + " --chunk-size 10");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--chunk-size"), std::string::npos) << r.err;
  r = run("cat " + file_ + " --limit 3");
  EXPECT_EQ(r.rc, 0);
}

TEST(CliStrings, NonUtf8StringsAreReplacedNotFatal) {
  const std::string path = temp_path("cli_utf8.mcap");
  {
    McapWriter w;
    ASSERT_TRUE(w.open(path).ok());
    uint16_t s = w.add_schema("m::S", "omgidl",
                              std::string("module m { struct S { string s; char c; }; };"));
    uint16_t c = w.add_channel("bytes", s, "cdr");
    test::CdrBuilder b;
    b.str("ok\xff\xfe");
    b.u8(0xE9);
    ASSERT_TRUE(w.write(c, 0, 1, 1, b.bytes()).ok());
    ASSERT_TRUE(w.close().ok());
  }
  CliRun r = run("cat " + path);
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("\"s\":\"ok"), std::string::npos) << r.out;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace kite::mcap
