// Ecosystem check: recordings written by our C++ McapWriter are opened and decoded by
// the MCAP project's TypeScript reader and Foxglove's OMG IDL CDR decoder (Node, from
// tests/node, installed by deploy/setup.sh). Skips when node or node_modules is missing.
// The same expectations are also checked against our own C++ reader + CDR decoder.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>

#include "mcap/reader.hpp"
#include "sample_recording.hpp"

namespace kite::mcap {

#ifdef KITE_HAVE_KITE_MSGS
// kite_msgs_sample.cpp: a recording of real project types serialized by the generated
// PubSubTypes, with the IDL bundled from idl/.
Status write_kite_msgs_recording(const std::string& path, const std::string& idl_dir, Json& expect);
#endif

namespace {

using test::temp_path;

bool exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

std::string node_dir() { return std::string(KITE_SOURCE_DIR) + "/tests/node"; }

// Skips unless the ecosystem packages are installed.
bool node_available(std::string& why) {
  if (std::system("node --version > /dev/null 2>&1") != 0) {
    why = "node is not installed";
    return false;
  }
  for (const char* pkg : {"@mcap/core", "@mcap/nodejs", "@mcap/support", "@foxglove/omgidl-parser",
                          "@foxglove/omgidl-serialization"}) {
    if (!exists(node_dir() + "/node_modules/" + pkg)) {
      why = std::string("tests/node/node_modules/") + pkg +
            " missing (run deploy/setup.sh or npm install in tests/node)";
      return false;
    }
  }
  return true;
}

int run_node_check(const std::string& file, const std::string& expect_file, std::string& output) {
  const std::string out = file + ".node.txt";
  const std::string cmd = "cd '" + node_dir() + "' && node check_mcap.mjs '" + file + "' '" +
                          expect_file + "' > '" + out + "' 2>&1";
  int rc = std::system(cmd.c_str());
  auto bytes = test::read_file(out);
  output.assign(bytes.begin(), bytes.end());
  std::remove(out.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// The C++ twin of check_mcap.mjs's comparison, for our decoder's JSON.
void match(const Json& a, const Json& e, const std::string& path, std::vector<std::string>& bad) {
  if (e.is_object() && e.contains("enum")) {
    if (a != e["enum"]) bad.push_back(path + ": " + a.dump() + " != " + e["enum"].dump());
  } else if (e.is_string()) {
    std::string got = a.is_string() ? a.get<std::string>() : a.dump();
    if (got != e.get<std::string>()) {
      bad.push_back(path + ": " + got + " != " + e.get<std::string>());
    }
  } else if (e.is_number()) {
    if (!a.is_number() || std::abs(a.get<double>() - e.get<double>()) >
                              1e-9 * std::max(1.0, std::abs(e.get<double>()))) {
      bad.push_back(path + ": " + a.dump() + " != " + e.dump());
    }
  } else if (e.is_boolean()) {
    if (a != e) bad.push_back(path + ": " + a.dump() + " != " + e.dump());
  } else if (e.is_array()) {
    if (!a.is_array() || a.size() != e.size()) {
      bad.push_back(path + ": array " + a.dump() + " != " + e.dump());
      return;
    }
    for (size_t i = 0; i < e.size(); ++i) {
      match(a[i], e[i], path + "[" + std::to_string(i) + "]", bad);
    }
  } else if (e.is_object()) {
    for (auto it = e.begin(); it != e.end(); ++it) {
      if (!a.is_object() || !a.contains(it.key())) {
        bad.push_back(path + "." + it.key() + ": missing");
      } else {
        match(a[it.key()], it.value(), path + "." + it.key(), bad);
      }
    }
  }
}

// Our own reader and decoder must find exactly what the expectations say.
void check_with_cpp(const std::string& file, const Json& expect) {
  McapReader r;
  Status s = r.open(file);
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_TRUE(r.summary_used());
  EXPECT_EQ(r.statistics().message_count, expect["message_count"].get<uint64_t>());
  std::map<uint16_t, ChannelDecoder> dec;
  for (const auto& kv : r.channels()) {
    ASSERT_TRUE(
        dec[kv.first].init(r.schemas().at(kv.second.schema_id), kv.second.message_encoding).ok());
  }
  std::map<uint16_t, uint32_t> index;
  std::vector<std::string> bad;
  uint64_t matched = 0;
  s = r.read_messages(
      [&](const MessageView& m) {
        const uint32_t i = index[m.channel_id]++;
        Json d;
        Status ds = dec[m.channel_id].decode(m.data, static_cast<size_t>(m.size), d);
        if (!ds.ok()) {
          bad.push_back(m.channel->topic + ": " + ds.message);
          return true;
        }
        for (const Json& smp : expect["channels"][m.channel->topic]["samples"]) {
          if (smp["index"] == i) {
            match(d, smp["data"], m.channel->topic + "[" + std::to_string(i) + "]", bad);
            match(std::to_string(m.log_time), smp["log_time"], "log_time", bad);
            ++matched;
          }
        }
        return true;
      },
      ReadOrder::kLogTime);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_GT(matched, 5u);
  EXPECT_TRUE(bad.empty()) << bad.size() << " mismatches, first: " << bad.front();
  for (const auto& kv : r.channels()) {
    EXPECT_EQ(index[kv.first], expect["channels"][kv.second.topic]["count"].get<uint32_t>())
        << kv.second.topic;
  }
}

class NodeCheck : public ::testing::TestWithParam<Compression> {};

TEST_P(NodeCheck, HandWrittenIdlAndHandSerializedCdrDecodeInTheEcosystem) {
  const std::string name =
      std::string("node_") +
      (GetParam() == Compression::kNone ? "none" : compression_name(GetParam()));
  const std::string file = temp_path(name + ".mcap"), expect_file = temp_path(name + ".json");
  Json expect;
  Status s = sample::write_sample_recording(file, GetParam(), expect);
  ASSERT_TRUE(s.ok()) << s.message;
  std::ofstream(expect_file) << expect.dump(2);
  check_with_cpp(file, expect);
  std::string why;
  if (!node_available(why)) {
    std::remove(file.c_str());
    std::remove(expect_file.c_str());
    GTEST_SKIP() << why;
  }
  std::string output;
  int rc = run_node_check(file, expect_file, output);
  EXPECT_EQ(rc, 0) << output;
  EXPECT_NE(output.find(": ok:"), std::string::npos) << output;
  // The check must be able to fail: a wrong expectation is reported.
  expect["channels"]["sample/state"]["samples"][1]["data"]["theta"] = 42.0;
  expect["channels"]["sample/path"]["count"] = 999;
  std::ofstream(expect_file) << expect.dump(2);
  rc = run_node_check(file, expect_file, output);
  EXPECT_EQ(rc, 1) << output;
  EXPECT_NE(output.find("theta: "), std::string::npos) << output;
  EXPECT_NE(output.find("expected 999"), std::string::npos) << output;
  std::remove(file.c_str());
  std::remove(expect_file.c_str());
}

INSTANTIATE_TEST_SUITE_P(Compressions, NodeCheck,
                         ::testing::Values(Compression::kNone, Compression::kLz4,
                                           Compression::kZstd),
                         [](const auto& p) {
                           return std::string(
                               p.param == Compression::kNone ? "none" : compression_name(p.param));
                         });

#ifdef KITE_HAVE_KITE_MSGS
TEST(NodeCheck, ProjectTypesSerializedByGeneratedCodeDecodeInTheEcosystem) {
  const std::string file = temp_path("node_kite_msgs.mcap"),
                    expect_file = temp_path("node_kite_msgs.json");
  Json expect;
  Status s = write_kite_msgs_recording(file, std::string(KITE_SOURCE_DIR) + "/idl", expect);
  ASSERT_TRUE(s.ok()) << s.message;
  std::ofstream(expect_file) << expect.dump(2);
  check_with_cpp(file, expect);
  std::string why;
  if (!node_available(why)) GTEST_SKIP() << why;
  std::string output;
  EXPECT_EQ(run_node_check(file, expect_file, output), 0) << output;
  std::remove(file.c_str());
  std::remove(expect_file.c_str());
}
#endif

}  // namespace
}  // namespace kite::mcap
