// kite-mcap CLI: info (text and --json), cat, export, recover, doctor on the sample
// recording; exit codes 0 / 1 (bad file) / 2 (usage) and error texts.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "mcap/reader.hpp"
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
  r = run("info " + cut);  // still shows what is readable
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos);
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
