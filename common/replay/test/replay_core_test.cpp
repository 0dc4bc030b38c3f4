// kite_replay_core on in-memory recordings: the replay window (--start/--end, the latest
// config before the start), the timed schedule, the sample header and the --compare
// engine (equal but for publish_stamp_ns, a differing byte, missing, unmatched, repeated
// seqs, --compare-ignore through the topic's schema).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "mcap/cdr.hpp"
#include "mcap/reader.hpp"
#include "mcap/writer.hpp"
#include "replay/compare.hpp"
#include "replay/sample_header.hpp"
#include "replay/schedule.hpp"
#include "test_samples.hpp"

namespace kite::replay {
namespace {

using test::kIdl;
using test::sample;

TEST(SampleHeader, ReadsLittleAndBigEndianAndRejectsShortOrOtherEncodings) {
  const auto s = sample(42, 77);
  uint64_t stamp = 0, seq = 0, pub = 0;
  ASSERT_TRUE(read_header(s.data(), s.size(), &stamp, &seq, &pub));
  EXPECT_EQ(stamp, 1042u);
  EXPECT_EQ(seq, 42u);
  EXPECT_EQ(pub, 77u);
  std::vector<uint8_t> be{0x00, 0x00, 0x00, 0x00};
  for (int i = 7; i >= 0; --i) be.push_back(static_cast<uint8_t>(5u >> (8 * i)));
  for (int i = 7; i >= 0; --i) be.push_back(static_cast<uint8_t>(9u >> (8 * i)));
  for (int i = 0; i < 8; ++i) be.push_back(0);
  ASSERT_TRUE(read_header(be.data(), be.size(), &stamp, &seq, nullptr));
  EXPECT_EQ(stamp, 5u);
  EXPECT_EQ(seq, 9u);
  EXPECT_FALSE(read_header(s.data(), 27, nullptr, &seq, nullptr));  // short
  auto pl = s;
  pl[1] = 0x03;  // PL_CDR_LE
  EXPECT_FALSE(read_header(pl.data(), pl.size(), nullptr, &seq, nullptr));
  const auto a = sample(1, 100), b = sample(1, 200);
  EXPECT_TRUE(same_except_publish_stamp(a.data(), a.size(), b.data(), b.size()));
  const auto c = sample(1, 100, 1.5);
  EXPECT_FALSE(same_except_publish_stamp(a.data(), a.size(), c.data(), c.size()));
  EXPECT_FALSE(same_except_publish_stamp(a.data(), a.size(), a.data(), a.size() - 1));
}

TEST(Schedule, WindowAndTargets) {
  const Window all = replay_window(5'000'000'000ULL, 0.0, -1.0);
  EXPECT_EQ(all.origin, 5'000'000'000ULL);
  EXPECT_EQ(all.end, UINT64_MAX);
  const Window w = replay_window(5'000'000'000ULL, 1.5, 2.0);
  EXPECT_EQ(w.origin, 6'500'000'000ULL);
  EXPECT_EQ(w.end, 7'000'000'000ULL);
  // Absolute schedule: t0 + (log_time - origin) / rate.
  EXPECT_EQ(schedule_target(100, w.origin, w, 1.0), 100u);
  EXPECT_EQ(schedule_target(100, w.origin + 10'000'000, w, 1.0), 10'000'100u);
  EXPECT_EQ(schedule_target(100, w.origin + 10'000'000, w, 2.0), 5'000'100u);
  EXPECT_EQ(schedule_target(0, w.origin + 3, w, 0.5), 6u);
}

// An in-memory recording: a periodic input at 100 Hz (seq 0..299, 3 s), a config topic
// published at 0.2 s, 1.2 s and 2.5 s, and the output topic recorded for --compare.
struct Recording {
  std::vector<uint8_t> bytes;
  uint64_t start = 0;
};

Recording make_recording() {
  const std::string path = ::testing::TempDir() + "replay_core_rec.mcap";
  mcap::McapWriter w;
  EXPECT_TRUE(w.open(path).ok());
  const uint16_t sc = w.add_schema("s::Out", "omgidl", std::string(kIdl));
  const uint16_t in = w.add_channel("in", sc, "cdr");
  const uint16_t cfg = w.add_channel("cfg", sc, "cdr");
  const uint16_t out = w.add_channel("out", sc, "cdr");
  const uint64_t t0 = 1'700'000'000'000'000'000ULL;
  for (uint64_t i = 0; i < 300; ++i) {
    const uint64_t t = t0 + i * 10'000'000ULL;
    EXPECT_TRUE(w.write(in, static_cast<uint32_t>(i), t, t, sample(i, t)).ok());
    EXPECT_TRUE(w.write(out, static_cast<uint32_t>(i), t + 1000, t, sample(i, t + 500)).ok());
    if (i == 20 || i == 120 || i == 250) {
      EXPECT_TRUE(w.write(cfg, static_cast<uint32_t>(i), t, t, sample(i, t)).ok());
    }
  }
  EXPECT_TRUE(w.close().ok());
  Recording r;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  int c = 0;
  while ((c = std::fgetc(f)) != EOF) r.bytes.push_back(static_cast<uint8_t>(c));
  std::fclose(f);
  std::remove(path.c_str());
  r.start = t0;
  return r;
}

// What the replay of inputs {in, cfg} with --start/--end does with each message.
struct Plan {
  std::vector<uint64_t> replayed_seqs;              // of "in" and "cfg", in log-time order
  std::map<std::string, uint64_t> config_at_start;  // topic -> seq of the latest before start
  RecordedOutputs recorded;
  uint64_t dropped = 0;
};

Plan plan(const Recording& rec, double start_s, double end_s) {
  mcap::McapReader r;
  EXPECT_TRUE(r.open_bytes(rec.bytes).ok());
  const Window w = replay_window(r.statistics().message_start_time, start_s, end_s);
  Plan p;
  EXPECT_TRUE(r.read_messages(
                   [&](const mcap::MessageView& m) {
                     const std::string& topic = m.channel->topic;
                     uint64_t seq = 0;
                     read_header(m.data, static_cast<size_t>(m.size), nullptr, &seq, nullptr);
                     switch (classify(m.log_time, topic != "out", topic == "cfg", w)) {
                       case Role::kRecordedOutput:
                         p.recorded.add(m.data, static_cast<size_t>(m.size));
                         break;
                       case Role::kConfigAtStart:
                         p.config_at_start[topic] = seq;
                         break;
                       case Role::kDropped:
                         ++p.dropped;
                         break;
                       case Role::kReplay:
                         p.replayed_seqs.push_back(seq);
                         break;
                     }
                     return true;
                   },
                   mcap::ReadOrder::kLogTime)
                  .ok());
  return p;
}

TEST(Schedule, WholeRecordingReplaysEveryInputAndRecordsEveryOutput) {
  const Recording rec = make_recording();
  const Plan p = plan(rec, 0.0, -1.0);
  EXPECT_EQ(p.replayed_seqs.size(), 303u);  // 300 inputs + 3 config samples
  EXPECT_TRUE(p.config_at_start.empty());
  EXPECT_EQ(p.dropped, 0u);
  EXPECT_EQ(p.recorded.by_seq().size(), 300u);
}

TEST(Schedule, StartAndEndKeepTheWindowAndTheLatestConfigBeforeIt) {
  const Recording rec = make_recording();
  const Plan p = plan(rec, 1.5, 2.0);
  // Inputs with log time in [1.5 s, 2.0 s]: seq 150..200 (the end is inclusive).
  ASSERT_EQ(p.replayed_seqs.size(), 51u);
  EXPECT_EQ(p.replayed_seqs.front(), 150u);
  EXPECT_EQ(p.replayed_seqs.back(), 200u);
  // Config: published at 0.2 s and 1.2 s before the start, the latest (120) goes out at
  // t0; the one at 2.5 s is after the end.
  ASSERT_EQ(p.config_at_start.count("cfg"), 1u);
  EXPECT_EQ(p.config_at_start.at("cfg"), 120u);
  EXPECT_EQ(p.dropped, 150u + 99u + 1u);  // inputs before the start and after the end, cfg 250
  // Outputs are recorded whatever the window (compared by seq).
  EXPECT_EQ(p.recorded.by_seq().size(), 300u);
}

std::vector<const std::vector<uint8_t>*> ptrs(const std::vector<std::vector<uint8_t>>& v) {
  std::vector<const std::vector<uint8_t>*> out;
  for (const auto& x : v) out.push_back(&x);
  return out;
}

TEST(Compare, EqualButForThePublishStamp) {
  const Recording rec = make_recording();
  const Plan p = plan(rec, 0.0, -1.0);
  std::vector<std::vector<uint8_t>> replayed;
  std::set<uint64_t> triggered;
  for (uint64_t i = 0; i < 300; ++i) {
    replayed.push_back(sample(i, 42));  // other publish stamps: wall clock of the replay
    triggered.insert(i);
  }
  const CompareResult r = compare_outputs(p.recorded, ptrs(replayed), triggered, {});
  EXPECT_EQ(r.equal, 300u);
  EXPECT_EQ(r.differ + r.missing + r.unmatched, 0u);
  EXPECT_TRUE(r.passed());
}

TEST(Compare, ADifferenceMissingAndUnmatchedSamples) {
  const Recording rec = make_recording();
  const Plan p = plan(rec, 0.0, -1.0);
  std::vector<std::vector<uint8_t>> replayed;
  std::set<uint64_t> triggered;
  for (uint64_t i = 0; i < 300; ++i) {
    triggered.insert(i);
    if (i == 7) continue;  // never came: missing
    replayed.push_back(sample(i, 42, 1.0, i == 11 ? 2.5 : 2.0));
  }
  replayed.push_back(sample(1000, 42));  // not in the recording
  const CompareResult r = compare_outputs(p.recorded, ptrs(replayed), triggered, {});
  EXPECT_EQ(r.equal, 298u);
  EXPECT_EQ(r.differ, 1u);
  EXPECT_EQ(r.missing, 1u);
  EXPECT_EQ(r.unmatched, 1u);
  EXPECT_FALSE(r.passed());
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].seq, 11u);
  EXPECT_EQ(r.differences[0].first_byte, 4u + 24u + 8u + 6u);  // a high byte of solver.cost
  // A recorded seq that was not triggered is not missing.
  triggered.erase(7);
  EXPECT_EQ(compare_outputs(p.recorded, ptrs(replayed), triggered, {}).missing, 0u);
  // Nothing equal is not a pass.
  EXPECT_FALSE(compare_outputs(p.recorded, {}, {}, {}).passed());
}

TEST(Compare, IgnoredMembersThroughTheSchema) {
  const Recording rec = make_recording();
  const Plan p = plan(rec, 0.0, -1.0);
  std::vector<std::vector<uint8_t>> replayed;
  for (uint64_t i = 0; i < 300; ++i) replayed.push_back(sample(i, 42, 9.0 + i));
  EXPECT_EQ(compare_outputs(p.recorded, ptrs(replayed), {}, {}).differ, 300u);
  mcap::Schema schema;
  schema.id = 1;
  schema.name = "s::Out";
  schema.encoding = "omgidl";
  schema.data.assign(kIdl, kIdl + std::strlen(kIdl));
  mcap::ChannelDecoder d;
  ASSERT_TRUE(d.init(schema, "cdr").ok());
  CompareOptions o;
  o.ignore = {"solver.solve_time_us"};
  o.decoder = &d;
  CompareResult r = compare_outputs(p.recorded, ptrs(replayed), {}, o);
  EXPECT_EQ(r.equal, 300u);
  // Only the ignored member: solver.cost still counts.
  replayed[3] = sample(3, 42, 1.0, 7.0);
  r = compare_outputs(p.recorded, ptrs(replayed), {}, o);
  EXPECT_EQ(r.equal, 299u);
  EXPECT_EQ(r.differ, 1u);
  // Without a decoder the ignore list cannot apply.
  o.decoder = nullptr;
  EXPECT_EQ(compare_outputs(p.recorded, ptrs(replayed), {}, o).differ, 300u);
}

TEST(Compare, ASeqRecordedTwiceMatchesEither) {
  RecordedOutputs rec;
  const auto a = sample(5, 1, 1.0, 2.0), b = sample(5, 1, 1.0, 3.0);
  ASSERT_TRUE(rec.add(a.data(), a.size()));
  ASSERT_TRUE(rec.add(b.data(), b.size()));
  EXPECT_FALSE(rec.add(a.data(), 10));  // no readable header: not kept
  const std::vector<std::vector<uint8_t>> replayed{sample(5, 9, 1.0, 3.0)};
  const CompareResult r = compare_outputs(rec, ptrs(replayed), {5}, {});
  EXPECT_EQ(r.equal, 1u);
  EXPECT_TRUE(r.passed());
}

}  // namespace
}  // namespace kite::replay
