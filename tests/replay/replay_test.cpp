// Recorder and replay over DDS between processes: kite-recorder, kite-replay, the test
// publisher and the test "service under test" (replay_test_echo). Must run inside a
// fresh network namespace (CTest uses tests/netns/run_in_netns.sh). No timing
// assertions: counts, bytes and exit codes only.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../dds/net_args.hpp"
#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "mcap/idl.hpp"
#include "mcap/reader.hpp"
#include "mcap/writer.hpp"
#include "replay/topic_io.hpp"

namespace {

namespace mc = kite::mcap;
const std::string kBin = std::string(KITE_BINARY_DIR) + "/bin/";
const std::string kTests = std::string(KITE_BINARY_DIR) + "/tests/";

struct Child {
  pid_t pid = -1;
  std::string out_path;
};

std::string tmp(const std::string& tag) {
  return "/tmp/kite_replay_test_" + std::to_string(getpid()) + "_" + tag;
}

Child spawn(const std::string& exe, const std::vector<std::string>& args, const std::string& tag) {
  Child c;
  c.out_path = tmp(tag + ".out");
  c.pid = fork();
  if (c.pid == 0) {
    const int fd = open(c.out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    std::vector<std::string> copy = args;
    // A service (kite-recorder, kite-replay) gets the test's keystore by its --set options.
    if (exe == kBin + "kite-recorder" || exe == kBin + "kite-replay") {
      for (auto& a : kite::testprog::keystore_set_args()) copy.push_back(a);
    }
    std::string path = exe;
    std::vector<char*> argv{path.data()};
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(path.c_str(), argv.data());
    _exit(127);
  }
  return c;
}

int wait_exit(const Child& c) {
  int status = 0;
  waitpid(c.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int stop(const Child& c, int sig = SIGTERM) {
  kill(c.pid, sig);
  return wait_exit(c);
}

std::string text(const Child& c) {
  std::ifstream f(c.out_path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

long value(const Child& c, const std::string& key) {
  const std::string t = text(c);
  const auto pos = t.find("\n" + key + "=");
  const auto at =
      pos == std::string::npos ? (t.rfind(key + "=", 0) == 0 ? 0 : std::string::npos) : pos + 1;
  if (at == std::string::npos) return -1;
  return std::stol(t.substr(at + key.size() + 1));
}

// Messages of one topic in log-time order.
struct Msg {
  uint64_t log_time;
  uint64_t publish_time;
  std::vector<uint8_t> data;
};

std::map<std::string, std::vector<Msg>> read_all(const std::string& path, bool partial = false,
                                                 mc::McapReader* keep = nullptr) {
  mc::McapReader local;
  mc::McapReader& r = keep != nullptr ? *keep : local;
  mc::ReaderOptions o;
  o.allow_partial = partial;
  std::map<std::string, std::vector<Msg>> out;
  const mc::Status s = r.open(path, o);
  EXPECT_TRUE(s.ok()) << s.message;
  if (!s.ok()) return out;
  const mc::Status rs = r.read_messages(
      [&](const mc::MessageView& m) {
        out[m.channel->topic].push_back({m.log_time, m.publish_time, {m.data, m.data + m.size}});
        return true;
      },
      mc::ReadOrder::kLogTime);
  EXPECT_TRUE(rs.ok()) << rs.message;
  return out;
}

uint64_t seq_of(const std::vector<uint8_t>& d) {
  uint64_t seq = 0;
  EXPECT_TRUE(kite::replay::read_header(d.data(), d.size(), nullptr, &seq, nullptr));
  return seq;
}

// Records N measurements (+ model/parameters) of the test publisher; with_echo also
// runs the echo service so kite/state is in the recording.
std::string make_recording(const std::string& tag, int count, bool with_echo) {
  std::string file = tmp(tag + ".mcap");
  Child echo;
  if (with_echo) echo = spawn(kTests + "replay_test_echo", {}, tag + "_echo");
  Child rec = spawn(kBin + "kite-recorder", {"--out", file, "--flush-s", "0.2"}, tag + "_rec");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  Child pub =
      spawn(kTests + "replay_test_publisher",
            {"--count", std::to_string(count), "--readers", with_echo ? "2" : "1"}, tag + "_pub");
  EXPECT_EQ(wait_exit(pub), 0) << text(pub);
  EXPECT_EQ(stop(rec), 0) << text(rec);
  if (with_echo) {
    EXPECT_EQ(stop(echo), 0) << text(echo);
  }
  return file;
}

TEST(Recorder, RecordsEverySampleWithSchemasAndQos) {
  const int n = 300;
  const std::string file = make_recording("all", n, false);
  mc::McapReader r;
  auto msgs = read_all(file, false, &r);
  ASSERT_EQ(msgs["kite/measurement"].size(), static_cast<size_t>(n));
  ASSERT_EQ(msgs["model/parameters"].size(), 1u);
  std::set<uint64_t> seqs;
  for (const auto& m : msgs["kite/measurement"]) {
    seqs.insert(seq_of(m.data));
    uint64_t pub = 0;
    kite::replay::read_header(m.data.data(), m.data.size(), nullptr, nullptr, &pub);
    EXPECT_EQ(m.publish_time, pub);         // publish time = header.publish_stamp_ns
    EXPECT_GE(m.log_time, m.publish_time);  // received after it was published (same clock)
  }
  EXPECT_EQ(seqs.size(), static_cast<size_t>(n));
  EXPECT_EQ(*seqs.begin(), 0u);
  EXPECT_EQ(*seqs.rbegin(), static_cast<uint64_t>(n - 1));
  // Every registry topic has a channel; every schema is self-contained omgidl.
  EXPECT_EQ(r.channels().size(), std::size(kite::dds::kAllTopics));
  for (const auto& [id, s] : r.schemas()) {
    EXPECT_EQ(s.encoding, "omgidl");
    mc::idl::TypeLibrary lib;
    const std::string idl(s.data.begin(), s.data.end());
    EXPECT_TRUE(lib.parse(idl).ok()) << s.name;
    EXPECT_NE(lib.find_struct(s.name), nullptr) << s.name;
    EXPECT_EQ(idl.find("#include"), std::string::npos);
  }
  const auto* meas = r.channel_by_topic("kite/measurement");
  ASSERT_NE(meas, nullptr);
  EXPECT_EQ(meas->message_encoding, "cdr");
  EXPECT_EQ(meas->metadata.at("qos.reliability"), "best_effort");
  EXPECT_EQ(meas->metadata.at("type_name"), "kite_msgs::Measurement");
  EXPECT_NE(meas->metadata.at("qos.deadline_ns"), "0");
  EXPECT_EQ(r.channel_by_topic("model/parameters")->metadata.at("qos.durability"),
            "transient_local");
}

TEST(Recorder, KilledRecorderIsRecoverableToItsLastChunk) {
  const std::string file = tmp("killed.mcap");
  Child rec = spawn(kBin + "kite-recorder",
                    {"--out", file, "--chunk-duration-s", "0.1", "--flush-s", "0.1", "--topics",
                     "kite/measurement"},
                    "killed_rec");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  Child pub = spawn(kTests + "replay_test_publisher", {"--count", "200", "--linger-ms", "600"},
                    "killed_pub");
  ASSERT_EQ(wait_exit(pub), 0);
  EXPECT_EQ(stop(rec, SIGKILL), 128 + SIGKILL);
  mc::McapReader strict;
  EXPECT_FALSE(strict.open(file).ok());  // no summary, no footer
  auto partial = read_all(file, true);
  // The publisher lingered 600 ms after the last sample: more than the flush period, so
  // every sample is in a closed chunk.
  EXPECT_EQ(partial["kite/measurement"].size(), 200u);
  const std::string fixed = tmp("killed_fixed.mcap");
  Child rc = spawn(kBin + "kite-mcap", {"recover", file, fixed}, "killed_recover");
  ASSERT_EQ(wait_exit(rc), 0) << text(rc);
  auto recovered = read_all(fixed);
  EXPECT_EQ(recovered["kite/measurement"].size(), 200u);
}

// Which recorded sample a sink missed first (for the failure message).
template <class Recorded>
std::string first_difference(const std::vector<std::vector<uint8_t>>& got,
                             const std::vector<Recorded>& recorded) {
  size_t i = 0;
  while (i < got.size() && i < recorded.size() && got[i] == recorded[i].data) ++i;
  return "received " + std::to_string(got.size()) + " of " + std::to_string(recorded.size()) +
         ", the first difference at recorded sample " + std::to_string(i) + "\n";
}

// Receives a topic in this process.
struct Sink {
  std::mutex m;
  std::vector<std::vector<uint8_t>> data;
  std::unique_ptr<kite::replay::SampleReader> reader;
};

std::unique_ptr<Sink> subscribe(kite::dds::Participant& p, const kite::dds::TopicSpec& spec,
                                const std::string& name) {
  auto s = std::make_unique<Sink>();
  Sink* raw = s.get();
  auto r = kite::replay::find_type_ops(spec.type_name)
               ->make_reader(
                   p, spec,
                   [raw](const kite::replay::SampleView& v) {
                     std::lock_guard<std::mutex> l(raw->m);
                     raw->data.emplace_back(v.data, v.data + v.size);
                   },
                   name);
  EXPECT_TRUE(static_cast<bool>(r)) << r.error();
  if (r) s->reader = std::move(*r);
  return s;
}

TEST(Replay, TimedRemappedStartEnd) {
  const std::string file = make_recording("timed", 300, false);
  auto rec = read_all(file);
  const auto& meas = rec["kite/measurement"];
  ASSERT_EQ(meas.size(), 300u);

  kite::dds::DdsSettings settings;
  kite::testprog::apply_keystore(settings);
  auto p = kite::dds::Participant::create(settings, "replay_test_sink");
  ASSERT_TRUE(static_cast<bool>(p)) << p.error();
  auto sink = subscribe(**p, kite::dds::kMeasurement, "test/measurement");
  auto params = subscribe(**p, kite::dds::kModelParameters, "test/parameters");

  // Whole file at rate 2, remapped: every sample, byte-identical, in order.
  Child rp =
      spawn(kBin + "kite-replay",
            {file, "--rate", "2", "--remap", "kite/measurement=test/measurement", "--remap",
             "model/parameters=test/parameters", "--topics", "kite/measurement,model/parameters"},
            "timed_replay");
  ASSERT_EQ(wait_exit(rp), 0) << text(rp);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  {
    std::lock_guard<std::mutex> l(sink->m);
    ASSERT_EQ(sink->data.size(), meas.size()) << first_difference(sink->data, meas);
    for (size_t i = 0; i < meas.size(); ++i) EXPECT_EQ(sink->data[i], meas[i].data) << i;
    sink->data.clear();
  }
  {
    std::lock_guard<std::mutex> l(params->m);
    ASSERT_EQ(params->data.size(), 1u);
    params->data.clear();
  }
  EXPECT_GE(value(rp, "timing_n"), 300);

  // --start 1 --end 2: exactly the recorded samples with log time in [first+1 s, first+2 s],
  // and the model parameters recorded before the start, published at the start.
  mc::McapReader r;
  ASSERT_TRUE(r.open(file).ok());
  const uint64_t first = r.statistics().message_start_time;
  size_t expected = 0;
  for (const auto& m : meas) {
    expected += (m.log_time >= first + 1'000'000'000ULL && m.log_time <= first + 2'000'000'000ULL);
  }
  Child part =
      spawn(kBin + "kite-replay",
            {file, "--start", "1", "--end", "2", "--remap", "kite/measurement=test/measurement",
             "--remap", "model/parameters=test/parameters", "--topics",
             "kite/measurement,model/parameters"},
            "timed_part");
  ASSERT_EQ(wait_exit(part), 0) << text(part);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::lock_guard<std::mutex> l(sink->m);
  EXPECT_EQ(sink->data.size(), expected);
  EXPECT_GT(expected, 50u);
  std::lock_guard<std::mutex> l2(params->m);
  EXPECT_EQ(params->data.size(), 1u);
}

TEST(Replay, BadInputNamesTheCulprit) {
  Child a = spawn(kBin + "kite-replay", {"/nonexistent.mcap"}, "bad_a");
  EXPECT_EQ(wait_exit(a), 1);
  EXPECT_NE(text(a).find("/nonexistent.mcap"), std::string::npos) << text(a);
  Child b = spawn(kBin + "kite-replay", {"/dev/null", "--rate", "0"}, "bad_b");
  EXPECT_NE(wait_exit(b), 0);
  EXPECT_NE(text(b).find("--rate"), std::string::npos) << text(b);
  Child c =
      spawn(kBin + "kite-recorder", {"--out", tmp("bad.mcap"), "--topics", "no/such"}, "bad_c");
  EXPECT_EQ(wait_exit(c), 1);
  EXPECT_NE(text(c).find("no/such"), std::string::npos) << text(c);
}

// A copy of `in` in small uncompressed chunks (so that a flipped bit is a CRC mismatch);
// the `short_at`-th kite/measurement payload is cut by 8 bytes.
void rewrite(const std::string& in, const std::string& out, uint64_t short_at = UINT64_MAX) {
  mc::McapReader r;
  ASSERT_TRUE(r.open(in).ok());
  mc::McapWriter w;
  mc::WriterOptions o;
  o.compression = mc::Compression::kNone;
  o.chunk_size = 4096;
  ASSERT_TRUE(w.open(out, o).ok());
  std::map<uint16_t, uint16_t> ch;
  for (const auto& [id, c] : r.channels()) {
    const mc::Schema& s = r.schemas().at(c.schema_id);
    ch[id] = w.add_channel(c.topic, w.add_schema(s.name, s.encoding, s.data), c.message_encoding,
                           c.metadata);
  }
  uint64_t n = 0;
  ASSERT_TRUE(r.read_messages([&](const mc::MessageView& m) {
                 size_t size = static_cast<size_t>(m.size);
                 if (m.channel->topic == "kite/measurement" && n++ == short_at) size -= 8;
                 return w
                     .write(ch[m.channel_id], m.sequence, m.log_time, m.publish_time, m.data, size)
                     .ok();
               }).ok());
  ASSERT_TRUE(w.close().ok());
}

// What a lenient reader keeps of kite/measurement in `path`.
size_t readable_measurements(const std::string& path) {
  mc::McapReader r;
  mc::ReaderOptions o;
  o.allow_partial = true;
  EXPECT_TRUE(r.open(path, o).ok());
  r.verify();
  size_t n = 0;
  r.read_messages([&](const mc::MessageView& m) {
    n += m.channel->topic == "kite/measurement" && !r.flagged(m);
    return true;
  });
  return n;
}

// A damaged recording (bits flipped in a chunk, truncated mid-record, a short CDR
// payload) is refused before any DDS entity with exit 3, the file, the first problem and
// the counts; --lenient replays what is readable, with the same counts, exit 0.
TEST(Replay, DamagedRecordingIsRefusedOrReplayedLenientlyWithCounts) {
  const std::string file = make_recording("dmg", 300, false);
  const std::string intact = tmp("dmg_intact.mcap"), short_cdr = tmp("dmg_short.mcap");
  rewrite(file, intact);
  rewrite(file, short_cdr, 120);
  const auto b = [&] {
    std::ifstream f(intact, std::ios::binary);
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), {});
  }();
  mc::McapReader ir;
  ASSERT_TRUE(ir.open(intact).ok());
  ASSERT_GT(ir.chunk_indexes().size(), 3u);
  const mc::ChunkIndex c = ir.chunk_indexes().at(2);
  auto write = [&](const std::string& path, const std::vector<uint8_t>& d) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(d.data()), static_cast<std::streamsize>(d.size()));
  };
  const std::string flipped = tmp("dmg_flipped.mcap"), truncated = tmp("dmg_truncated.mcap");
  {
    auto d = b;
    for (uint64_t k = 0; k < 100; ++k) {
      const uint64_t at = c.chunk_start_offset + c.chunk_length - 1 - (k * 29) % 3000;
      d[at] ^= static_cast<uint8_t>(1u << (k % 8));
    }
    write(flipped, d);
    write(truncated, std::vector<uint8_t>(
                         b.begin(), b.begin() + static_cast<long>(c.chunk_start_offset + 100)));
  }

  kite::dds::DdsSettings settings;
  kite::testprog::apply_keystore(settings);
  auto p = kite::dds::Participant::create(settings, "replay_test_damage_sink");
  ASSERT_TRUE(static_cast<bool>(p)) << p.error();
  auto sink = subscribe(**p, kite::dds::kMeasurement, "test/measurement");
  const std::vector<std::string> common{"--rate",         "4",
                                        "--remap",        "kite/measurement=test/measurement",
                                        "--topics",       "kite/measurement",
                                        "--wait-match-s", "3"};
  for (const std::string& bad : {flipped, truncated, short_cdr}) {
    SCOPED_TRACE(bad);
    const size_t expected = readable_measurements(bad);
    EXPECT_LT(expected, 300u);
    EXPECT_GT(expected, 50u);
    std::vector<std::string> args{bad};
    args.insert(args.end(), common.begin(), common.end());
    Child strict = spawn(kBin + "kite-replay", args, "dmg_strict");
    EXPECT_EQ(wait_exit(strict), 3) << text(strict);
    const std::string st = text(strict);
    EXPECT_NE(st.find(bad + ": damaged: first problem at offset "), std::string::npos) << st;
    EXPECT_NE(st.find("skipped: "), std::string::npos) << st;
    EXPECT_NE(st.find("nothing replayed"), std::string::npos) << st;
    EXPECT_EQ(st.find("written"), std::string::npos) << st;

    args.push_back("--lenient");
    Child lenient = spawn(kBin + "kite-replay", args, "dmg_lenient");
    EXPECT_EQ(wait_exit(lenient), 0) << text(lenient);
    const std::string lt = text(lenient);
    EXPECT_NE(lt.find(bad + ": damaged, replaying leniently: first problem at offset "),
              std::string::npos)
        << lt;
    EXPECT_NE(lt.find("'test/measurement': " + std::to_string(expected) + " written"),
              std::string::npos)
        << lt;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::lock_guard<std::mutex> l(sink->m);
    EXPECT_EQ(sink->data.size(), expected);  // nothing in strict mode, the readable part lenient
    sink->data.clear();
  }
  // The intact copy replays in full, strict, without a word about damage.
  std::vector<std::string> args{intact};
  args.insert(args.end(), common.begin(), common.end());
  Child ok = spawn(kBin + "kite-replay", args, "dmg_intact");
  EXPECT_EQ(wait_exit(ok), 0) << text(ok);
  EXPECT_EQ(text(ok).find("damaged"), std::string::npos) << text(ok);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::lock_guard<std::mutex> l(sink->m);
  EXPECT_EQ(sink->data.size(), 300u);
}

// Every numeric option is range-checked by the command line: exit 2 naming it.
TEST(Replay, NumericOptionsAreRangeChecked) {
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--rate", "0"},
                                              {"--rate", "nan"},
                                              {"--start", "-1"},
                                              {"--end", "-5"},
                                              {"--lockstep-timeout-s", "0"},
                                              {"--settle-us", "-1"},
                                              {"--wait-match-s", "inf"},
                                              {"--spin-us", "2000000"}}) {
    std::vector<std::string> args{"/dev/null"};
    args.insert(args.end(), bad.begin(), bad.end());
    Child c = spawn(kBin + "kite-replay", args, "range");
    EXPECT_EQ(wait_exit(c), 2) << bad[0] << " " << bad[1] << ": " << text(c);
    EXPECT_NE(text(c).find(bad[0]), std::string::npos) << text(c);
  }
  Child c = spawn(kBin + "kite-replay", {"/dev/null", "--start", "2", "--end", "1"}, "range_rel");
  EXPECT_EQ(wait_exit(c), 2) << text(c);
  EXPECT_NE(text(c).find("--end"), std::string::npos) << text(c);
}

// Both build their participant from the config's `dds` section as every service does
// (svc::dds_settings): a bad key is refused with exit code 2 naming it, before any DDS
// entity; dds.domain_id from the config (no --domain-id) decides where they record and
// publish (before they took only --domain-id and ignored the section).
TEST(RecorderReplay, DdsSectionOfTheConfig) {
  const std::string bad_file = tmp("dds_bad.mcap");
  for (const std::string& bad :
       {std::string("dds.lease_duration_s=1000"), std::string("dds.allowed_addresses=[0.0.0.0]"),
        std::string("dds.no_such_key=1")}) {
    const std::string key = bad.substr(0, bad.find('='));
    Child r = spawn(kBin + "kite-recorder", {"--out", bad_file, "--set", bad}, "dds_bad_rec");
    EXPECT_EQ(wait_exit(r), 2) << text(r);
    EXPECT_NE(text(r).find(key), std::string::npos) << text(r);
    Child p = spawn(kBin + "kite-replay", {"/dev/null", "--set", bad}, "dds_bad_replay");
    EXPECT_EQ(wait_exit(p), 2) << text(p);
    EXPECT_NE(text(p).find(key), std::string::npos) << text(p);
  }

  const int domain = 150 + static_cast<int>(getpid() % 60);
  const std::string set_domain = "dds.domain_id=" + std::to_string(domain);
  const std::string file = tmp("dds_domain.mcap");
  Child rec = spawn(
      kBin + "kite-recorder",
      {"--out", file, "--flush-s", "0.2", "--topics", "kite/measurement", "--set", set_domain},
      "dds_domain_rec");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  Child pub = spawn(kTests + "replay_test_publisher",
                    {"--count", "100", "--domain", std::to_string(domain)}, "dds_domain_pub");
  EXPECT_EQ(wait_exit(pub), 0) << text(pub);
  EXPECT_EQ(stop(rec), 0) << text(rec);
  auto msgs = read_all(file);
  EXPECT_EQ(msgs["kite/measurement"].size(), 100u) << text(rec);

  kite::dds::DdsSettings settings;
  kite::testprog::apply_keystore(settings);
  settings.domain_id = static_cast<uint32_t>(domain);
  auto p = kite::dds::Participant::create(settings, "replay_test_dds_sink");
  ASSERT_TRUE(static_cast<bool>(p)) << p.error();
  auto sink = subscribe(**p, kite::dds::kMeasurement, "kite/measurement");
  Child rp =
      spawn(kBin + "kite-replay", {file, "--rate", "4", "--set", set_domain}, "dds_domain_replay");
  ASSERT_EQ(wait_exit(rp), 0) << text(rp);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::lock_guard<std::mutex> l(sink->m);
  EXPECT_EQ(sink->data.size(), 100u)
      << first_difference(sink->data, msgs["kite/measurement"]) << text(rp);
}

TEST(Replay, LockstepReproducesAndDetectsAChange) {
  const std::string file = make_recording("lockstep", 300, true);
  auto rec = read_all(file);
  ASSERT_EQ(rec["kite/measurement"].size(), 300u);
  if (rec["kite/state"].size() != 300u) {
    GTEST_SKIP() << "the live echo lost inputs (" << rec["kite/state"].size()
                 << " outputs for 300 inputs): the recording is no reference";
  }
  const std::vector<std::string> args{file,
                                      "--lockstep",
                                      "--topics",
                                      "kite/measurement,model/parameters",
                                      "--lockstep-output",
                                      "kite/state",
                                      "--compare"};
  std::vector<std::vector<uint8_t>> runs[2];
  for (int run = 0; run < 2; ++run) {
    Child echo = spawn(kTests + "replay_test_echo", {}, "ls_echo" + std::to_string(run));
    const std::string out = tmp("ls_out" + std::to_string(run) + ".mcap");
    std::vector<std::string> a = args;
    a.push_back("--out");
    a.push_back(out);
    Child rp = spawn(kBin + "kite-replay", a, "ls_replay" + std::to_string(run));
    const int rc = wait_exit(rp);
    stop(echo);
    ASSERT_EQ(rc, 0) << text(rp);
    EXPECT_EQ(value(rp, "compare_equal"), 300) << text(rp);
    EXPECT_EQ(value(rp, "compare_differ"), 0);
    EXPECT_EQ(value(rp, "lockstep_timeouts"), 0);
    auto outputs = read_all(out);
    for (const auto& m : outputs["kite/state"]) runs[run].push_back(m.data);
  }
  ASSERT_EQ(runs[0].size(), 300u);
  ASSERT_EQ(runs[1].size(), 300u);
  for (size_t i = 0; i < 300; ++i) {
    EXPECT_TRUE(kite::replay::same_except_publish_stamp(runs[0][i].data(), runs[0][i].size(),
                                                        runs[1][i].data(), runs[1][i].size()));
  }

  // A deliberate change in the "core": the comparison fails and says so.
  Child echo = spawn(kTests + "replay_test_echo", {"--bias", "1e-12"}, "ls_bias_echo");
  Child rp = spawn(kBin + "kite-replay", args, "ls_bias_replay");
  const int rc = wait_exit(rp);
  stop(echo);
  EXPECT_EQ(rc, 1) << text(rp);
  EXPECT_EQ(value(rp, "compare_equal"), 0) << text(rp);
  EXPECT_EQ(value(rp, "compare_differ"), 300);
}

}  // namespace
