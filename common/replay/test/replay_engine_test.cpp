// The replay engine (replay/engine.hpp) on in-memory recordings through a fake Port:
// the plan (selection, remap, triggers, refusals), lockstep (config at t0, triggers,
// acknowledgments, timeouts), timed (the absolute schedule on the port's clock, --rate,
// --spin-us), damage (lenient skip, strict stop, a refused write), the comparison over
// topics and the key=value report lines.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "mcap/reader.hpp"
#include "mcap/writer.hpp"
#include "replay/compare.hpp"
#include "replay/engine.hpp"
#include "replay/sample_header.hpp"
#include "test_samples.hpp"

namespace kite::replay {
namespace {

using test::kIdl;
using test::sample;

constexpr uint64_t kT0 = 1'700'000'000'000'000'000ULL;
constexpr uint64_t kPeriod = 10'000'000ULL;  // [ns] 100 Hz

// "in" (periodic, seq 0..n-1 at 100 Hz), "cfg" (config, at samples 2 and 7), "ev" (health,
// at sample 5), "out" (the service's output, one per "in", seq = the input's), and "cdr_x"
// (not a project topic).
std::vector<uint8_t> make_recording(uint64_t n = 10, const std::string& in_type = "s::In") {
  // One file per process and call: CTest runs the cases of this binary in parallel.
  static int calls = 0;
  const std::string path = ::testing::TempDir() + "replay_engine_rec_" +
                           std::to_string(::getpid()) + "_" + std::to_string(calls++) + ".mcap";
  mcap::McapWriter w;
  EXPECT_TRUE(w.open(path).ok());
  const uint16_t sc = w.add_schema("s::Out", "omgidl", std::string(kIdl));
  const uint16_t in = w.add_channel("in", sc, "cdr", {{"type_name", in_type}});
  const uint16_t cfg = w.add_channel("cfg", sc, "cdr");
  const uint16_t ev = w.add_channel("ev", sc, "cdr");
  const uint16_t out = w.add_channel("out", sc, "cdr");
  const uint16_t x = w.add_channel("cdr_x", sc, "cdr");
  for (uint64_t i = 0; i < n; ++i) {
    const uint64_t t = kT0 + i * kPeriod;
    EXPECT_TRUE(w.write(in, static_cast<uint32_t>(i), t, t, sample(i, t)).ok());
    EXPECT_TRUE(w.write(out, static_cast<uint32_t>(i), t + 1000, t, sample(i, t + 500)).ok());
    if (i == 2 || i == 7) {
      EXPECT_TRUE(w.write(cfg, 0, t + 1, t, sample(100 + i, t)).ok());
    }
    if (i == 5) {
      EXPECT_TRUE(w.write(ev, 0, t + 2, t, sample(200 + i, t)).ok());
    }
    if (i == 0) {
      EXPECT_TRUE(w.write(x, 0, t, t, sample(300, t)).ok());
    }
  }
  EXPECT_TRUE(w.close().ok());
  std::vector<uint8_t> bytes;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  for (int c = 0; f != nullptr && (c = std::fgetc(f)) != EOF;)
    bytes.push_back(static_cast<uint8_t>(c));
  if (f != nullptr) std::fclose(f);
  std::remove(path.c_str());
  return bytes;
}

bool lookup(const std::string& topic, TopicInfo* info) {
  static const std::map<std::string, TopicInfo> kTopics = {{"in", {"s::In", true, false}},
                                                           {"cfg", {"s::Cfg", false, true}},
                                                           {"ev", {"s::Ev", false, false}},
                                                           {"out", {"s::Out", true, false}}};
  auto it = kTopics.find(topic);
  if (it == kTopics.end()) return false;
  *info = it->second;
  return true;
}

uint64_t seq_of(const std::vector<uint8_t>& d) {
  uint64_t seq = 0;
  read_header(d.data(), d.size(), nullptr, &seq, nullptr);
  return seq;
}

// Records every call in order; a manual clock that sleep_until() jumps forward and each
// now_ns() advances by `tick_ns`.
class FakePort : public Port {
 public:
  struct Event {
    std::string what;  // write, ack, pause, wait
    uint16_t channel = 0;
    uint64_t seq = 0;
    uint64_t time = 0;
  };
  std::vector<Event> events;
  std::set<uint64_t> undecodable_seqs;  // payloads that "do not deserialize"
  std::set<uint64_t> refused_seqs;      // writes the "bus" refuses
  bool outputs_arrive = true;
  uint64_t clock = 5'000'000'000ULL;
  uint64_t tick_ns = 1000;  // 0 only with spin_us = 0 (the spin would never end)
  std::vector<uint8_t> prepared;

  WriteStatus write(uint16_t ch, const uint8_t* d, size_t n) override {
    const WriteStatus s = prepare(ch, d, n);
    return s == WriteStatus::kOk ? write_prepared(ch) : s;
  }
  WriteStatus prepare(uint16_t, const uint8_t* d, size_t n) override {
    prepared.assign(d, d + n);
    return undecodable_seqs.count(seq_of(prepared)) > 0 ? WriteStatus::kUndecodable
                                                        : WriteStatus::kOk;
  }
  WriteStatus write_prepared(uint16_t ch) override {
    const uint64_t seq = seq_of(prepared);
    if (refused_seqs.count(seq) > 0) return WriteStatus::kFailed;
    events.push_back({"write", ch, seq, clock});
    return WriteStatus::kOk;
  }
  std::string error(uint16_t ch) const override { return "refused on " + std::to_string(ch); }
  void wait_acknowledged(uint16_t ch) override { events.push_back({"ack", ch, 0, clock}); }
  void pause_us(int us) override {
    events.push_back({"pause", 0, static_cast<uint64_t>(us), clock});
  }
  bool wait_outputs(uint64_t expected) override {
    events.push_back({"wait", 0, expected, clock});
    return outputs_arrive;
  }
  uint64_t now_ns() override {
    clock += tick_ns;
    return clock;
  }
  void sleep_until(uint64_t t) override { clock = std::max(clock, t); }
  bool stop_requested() const override { return false; }

  std::vector<Event> of(const std::string& what) const {
    std::vector<Event> r;
    for (const auto& e : events) {
      if (e.what == what) r.push_back(e);
    }
    return r;
  }
};

struct Fixture {
  mcap::McapReader reader;
  Plan plan;
  std::string error;
  Fixture(const std::vector<uint8_t>& bytes, ReplayOptions* o) {
    EXPECT_TRUE(reader.open_bytes(bytes).ok());
    error = check_options(o);
    if (error.empty()) error = plan_replay(reader, *o, lookup, &plan);
  }
  uint16_t id(const std::string& topic) const { return reader.channel_by_topic(topic)->id; }
};

TEST(ReplayOptionsCheck, RelationsAndModeDefaults) {
  ReplayOptions o;
  EXPECT_EQ(check_options(&o), "");
  EXPECT_DOUBLE_EQ(o.wait_match_s, 2.0);
  o = {};
  o.lockstep = true;
  EXPECT_EQ(check_options(&o), "--lockstep needs --lockstep-output TOPIC");
  o.outputs = {"out"};
  EXPECT_EQ(check_options(&o), "");
  EXPECT_DOUBLE_EQ(o.wait_match_s, 10.0);
  o = {};
  o.start_s = 2.0;
  o.end_s = 1.0;
  EXPECT_EQ(check_options(&o), "--end must be > --start");
  o = {};
  o.compare = true;
  EXPECT_EQ(check_options(&o), "--out/--compare need --lockstep-output TOPIC");
  o = {};
  o.remaps = {"in="};
  EXPECT_EQ(check_options(&o), "--remap 'in=': expected FROM=TO");
}

TEST(ReplayPlan, SelectsProjectTopicsButTheOutputsRemapsAndPicksPeriodicTriggers) {
  ReplayOptions o;
  o.lockstep = true;
  o.outputs = {"out"};
  o.compare = true;
  o.remaps = {"in=test/in"};
  Fixture f(make_recording(), &o);
  ASSERT_EQ(f.error, "");
  ASSERT_EQ(f.plan.inputs.size(), 3u);  // in, cfg, ev (not out, not cdr_x)
  const PlannedInput& in = f.plan.inputs.at(f.id("in"));
  EXPECT_EQ(in.topic, "test/in");
  EXPECT_EQ(in.recorded_topic, "in");
  EXPECT_TRUE(in.trigger);
  EXPECT_FALSE(f.plan.inputs.at(f.id("cfg")).trigger);
  EXPECT_TRUE(f.plan.inputs.at(f.id("cfg")).info.config);
  EXPECT_EQ(f.plan.warnings.size(), 1u);          // cdr_x
  EXPECT_EQ(f.plan.read.count(f.id("out")), 1u);  // compared: read for the recorded outputs
  EXPECT_EQ(f.plan.scanned.count(f.id("out")), 1u);
  EXPECT_EQ(f.plan.read.count(f.id("cdr_x")), 0u);

  o.triggers = {"ev"};
  Fixture g(make_recording(), &o);
  ASSERT_EQ(g.error, "");
  EXPECT_FALSE(g.plan.inputs.at(g.id("in")).trigger);
  EXPECT_TRUE(g.plan.inputs.at(g.id("ev")).trigger);
}

TEST(ReplayPlan, RefusesWhatCannotBeReplayedNamingIt) {
  auto plan_error = [](ReplayOptions o, const std::string& in_type = "s::In") {
    return Fixture(make_recording(10, in_type), &o).error;
  };
  ReplayOptions o;
  o.topics = {"nope"};
  EXPECT_NE(plan_error(o).find("--topics: 'nope' is not in"), std::string::npos);
  o = {};
  o.topics = {"cdr_x"};
  EXPECT_EQ(plan_error(o), "'cdr_x' is not a project cdr topic: cannot replay");
  o = {};
  o.topics = {"in"};
  o.triggers = {"cfg"};
  EXPECT_EQ(plan_error(o), "--lockstep-trigger 'cfg' is not a replayed topic");
  o = {};
  o.outputs = {"cdr_x"};
  EXPECT_EQ(plan_error(o), "--lockstep-output 'cdr_x' is not a project topic");
  o = {};
  EXPECT_EQ(plan_error(o, "s::Other"), "'in' was recorded as s::Other, the registry says s::In");
  o = {};
  o.topics = {"in"};
  o.remaps = {"cfg=x"};
  EXPECT_EQ(plan_error(o), "--remap: 'cfg' is not replayed");
  o = {};
  o.lockstep = true;
  o.outputs = {"out"};
  o.topics = {"cfg", "ev"};
  EXPECT_EQ(plan_error(o),
            "--lockstep: no trigger topic among the inputs (see --lockstep-trigger)");
}

TEST(ReplayOpen, ADamagedRecordingIsRefusedStrictAndReplayedLenientWithAWarning) {
  std::vector<uint8_t> bytes = make_recording(400);
  ReplayOptions o;
  o.file = "rec.mcap";
  o.topics = {"in"};
  {
    mcap::McapReader r;
    Plan p;
    const OpenResult intact = open_recording(&r, o, lookup, &p, &bytes);
    EXPECT_EQ(intact.error, "");
    EXPECT_FALSE(intact.damaged);
    EXPECT_EQ(intact.warning, "");
    EXPECT_EQ(p.inputs.size(), 1u);
  }
  bytes.resize(bytes.size() * 2 / 3);  // a killed recorder: no summary, a cut chunk
  {
    mcap::McapReader r;
    Plan p;
    const OpenResult strict = open_recording(&r, o, lookup, &p, &bytes);
    EXPECT_TRUE(strict.damaged);
    EXPECT_EQ(strict.error.rfind("rec.mcap: damaged: ", 0), 0u) << strict.error;
  }
  o.lenient = true;
  mcap::McapReader r;
  Plan p;
  const OpenResult lenient = open_recording(&r, o, lookup, &p, &bytes);
  EXPECT_EQ(lenient.error, "");
  EXPECT_FALSE(lenient.damaged);
  EXPECT_NE(lenient.warning.find("damaged, replaying leniently"), std::string::npos)
      << lenient.warning;
  FakePort port;
  const RunResult run = run_replay(r, p, o, port);
  EXPECT_EQ(run.failure, "");
  EXPECT_GT(run.counts.at(r.channel_by_topic("in")->id).written, 0u);
  EXPECT_LT(run.counts.at(r.channel_by_topic("in")->id).written, 400u);
}

TEST(ReplayRunLockstep, ConfigAtStartThenEachTriggerWaitsForTheOutputs) {
  ReplayOptions o;
  o.lockstep = true;
  o.outputs = {"out"};
  o.compare = true;
  o.start_s = 0.035;  // after in seq 3: the config of sample 2 goes out at t0
  o.settle_us = 7;
  Fixture f(make_recording(), &o);
  ASSERT_EQ(f.error, "");
  FakePort port;
  const RunResult r = run_replay(f.reader, f.plan, o, port);
  ASSERT_EQ(r.failure, "");
  const uint16_t in = f.id("in"), cfg = f.id("cfg"), ev = f.id("ev");
  ASSERT_GE(port.events.size(), 3u);
  // t0: the latest config before the window, acknowledged, then settle.
  EXPECT_EQ(port.events[0].what, "write");
  EXPECT_EQ(port.events[0].channel, cfg);
  EXPECT_EQ(port.events[0].seq, 102u);
  EXPECT_EQ(port.events[1].what, "ack");
  EXPECT_EQ(port.events[2].what, "pause");
  EXPECT_EQ(port.events[2].seq, 7u);
  // Then in seq 4..9, each followed by a wait for 1, 2, ... outputs; ev (health,
  // reliable) and cfg seq 107 acknowledged and settled.
  std::vector<uint64_t> in_seqs, waits;
  for (size_t i = 3; i < port.events.size(); ++i) {
    const auto& e = port.events[i];
    if (e.what == "write" && e.channel == in) {
      in_seqs.push_back(e.seq);
      ASSERT_LT(i + 1, port.events.size());
      EXPECT_EQ(port.events[i + 1].what, "wait");
    }
    if (e.what == "wait") waits.push_back(e.seq);
    if (e.what == "write" && (e.channel == ev || e.channel == cfg)) {
      ASSERT_LT(i + 2, port.events.size());
      EXPECT_EQ(port.events[i + 1].what, "ack");
      EXPECT_EQ(port.events[i + 2].what, "pause");
    }
  }
  EXPECT_EQ(in_seqs, (std::vector<uint64_t>{4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(waits, (std::vector<uint64_t>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(r.triggered, (std::set<uint64_t>{4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(r.counts.at(in).written, 6u);
  EXPECT_EQ(r.counts.at(cfg).written, 2u);  // 102 at t0, 107 in turn
  EXPECT_EQ(r.counts.at(ev).written, 1u);
  EXPECT_EQ(r.timeouts, 0u);
  // Every recorded output is kept, also those before the window.
  EXPECT_EQ(r.recorded.at("out").by_seq().size(), 10u);
  EXPECT_TRUE(r.errors_ns.empty());
}

TEST(ReplayRunLockstep, TimeoutsAreCountedAndTheFirstFiveNamed) {
  ReplayOptions o;
  o.lockstep = true;
  o.outputs = {"out"};
  o.topics = {"in"};
  Fixture f(make_recording(8), &o);
  ASSERT_EQ(f.error, "");
  FakePort port;
  port.outputs_arrive = false;
  const RunResult r = run_replay(f.reader, f.plan, o, port);
  EXPECT_EQ(r.failure, "");
  EXPECT_EQ(r.timeouts, 8u);
  ASSERT_EQ(r.timeout_events.size(), RunResult::kMaxTimeoutEvents);
  EXPECT_EQ(r.timeout_events[0].first, "in");
  EXPECT_EQ(r.timeout_events[4].second, 4u);
}

TEST(ReplayRunTimed, WritesOnTheAbsoluteScheduleAtTheRate) {
  for (double rate : {1.0, 2.0}) {
    ReplayOptions o;
    o.rate = rate;
    o.topics = {"in"};
    o.timing_rows = true;
    o.spin_us = 0;
    Fixture f(make_recording(), &o);
    ASSERT_EQ(f.error, "");
    FakePort port;
    port.tick_ns = 0;
    const uint64_t t0 = port.clock;
    const RunResult r = run_replay(f.reader, f.plan, o, port);
    ASSERT_EQ(r.failure, "");
    const auto writes = port.of("write");
    ASSERT_EQ(writes.size(), 10u);
    for (size_t i = 0; i < writes.size(); ++i) {
      EXPECT_EQ(writes[i].seq, i);
      EXPECT_EQ(writes[i].time - t0, static_cast<uint64_t>(static_cast<double>(i * kPeriod) / rate))
          << "rate " << rate << " message " << i;
    }
    ASSERT_EQ(r.errors_ns.size(), 10u);
    for (int64_t e : r.errors_ns) EXPECT_EQ(e, 0);
    ASSERT_EQ(r.timing.size(), 10u);
    EXPECT_EQ(r.timing[3].target, static_cast<uint64_t>(3.0 * kPeriod / rate));
  }
}

TEST(ReplayRunTimed, SpinsOnTheClockAfterSleepingToSpinUsBeforeTheTarget) {
  ReplayOptions o;
  o.topics = {"in"};
  o.spin_us = 1000;  // sleeps to 1 ms before each target, then spins
  Fixture f(make_recording(3), &o);
  ASSERT_EQ(f.error, "");
  FakePort port;
  port.tick_ns = 300'000;  // each clock read costs 0.3 ms
  const RunResult r = run_replay(f.reader, f.plan, o, port);
  ASSERT_EQ(r.failure, "");
  ASSERT_EQ(r.errors_ns.size(), 3u);
  for (int64_t e : r.errors_ns) {
    EXPECT_GE(e, 0);
    EXPECT_LE(e, 300'000);  // within one clock read of the target
  }
}

TEST(ReplayRunTimed, ConfigBeforeTheWindowGoesOutAtT0EvenWithNothingElse) {
  ReplayOptions o;
  o.topics = {"cfg"};
  o.start_s = 0.085;  // after both config samples: nothing in the window
  Fixture f(make_recording(), &o);
  ASSERT_EQ(f.error, "");
  FakePort port;
  const RunResult r = run_replay(f.reader, f.plan, o, port);
  ASSERT_EQ(r.failure, "");
  const auto writes = port.of("write");
  ASSERT_EQ(writes.size(), 1u);
  EXPECT_EQ(writes[0].seq, 107u);  // the latest
}

TEST(ReplayRunDamage, LenientSkipsAndCountsStrictStopsAsDamageARefusedWriteIsNot) {
  for (bool lockstep : {false, true}) {
    ReplayOptions o;
    o.topics = {"in"};
    o.lockstep = lockstep;
    if (lockstep) o.outputs = {"out"};
    o.lenient = true;
    Fixture f(make_recording(), &o);
    ASSERT_EQ(f.error, "");
    FakePort port;
    port.undecodable_seqs = {3, 6};
    RunResult r = run_replay(f.reader, f.plan, o, port);
    EXPECT_EQ(r.failure, "");
    EXPECT_EQ(r.counts.at(f.id("in")).written, 8u);
    EXPECT_EQ(r.counts.at(f.id("in")).skipped, 2u);
    if (lockstep) {  // a skipped trigger expects no output
      EXPECT_EQ(r.triggered.count(3), 0u);
      EXPECT_EQ(port.of("wait").size(), 8u);
    }

    o.lenient = false;
    FakePort strict;
    strict.undecodable_seqs = {3};
    r = run_replay(f.reader, f.plan, o, strict);
    EXPECT_TRUE(r.damaged);
    EXPECT_NE(r.failure, "");
    EXPECT_EQ(strict.of("write").size(), lockstep ? 3u : 3u);

    FakePort refusing;
    refusing.refused_seqs = {5};
    r = run_replay(f.reader, f.plan, o, refusing);
    EXPECT_FALSE(r.damaged);
    EXPECT_EQ(r.failure, "refused on " + std::to_string(f.id("in")));
    EXPECT_EQ(refusing.of("write").size(), 5u);
  }
}

TEST(ReplayCompareTopics, TheEchoOfTheRecordingPassesAChangedSampleIsNamed) {
  ReplayOptions o;
  o.lockstep = true;
  o.outputs = {"out"};
  o.compare = true;
  o.topics = {"in"};
  Fixture f(make_recording(), &o);
  ASSERT_EQ(f.error, "");
  FakePort port;
  const RunResult r = run_replay(f.reader, f.plan, o, port);
  ASSERT_EQ(r.failure, "");
  // The "service under test": one output per input, as recorded but a new publish stamp.
  std::vector<std::vector<uint8_t>> outs;
  for (const auto& w : port.of("write")) outs.push_back(sample(w.seq, 42));
  std::map<std::string, std::vector<const std::vector<uint8_t>*>> replayed;
  for (const auto& s : outs) replayed["out"].push_back(&s);
  CompareReport c = compare_topics(f.reader, o.outputs, r.recorded, replayed, r.triggered, {});
  EXPECT_TRUE(c.total.passed());
  EXPECT_EQ(c.total.equal, 10u);

  outs[4] = sample(4, 42, 1.0, 3.0);  // another cost
  c = compare_topics(f.reader, o.outputs, r.recorded, replayed, r.triggered, {});
  EXPECT_FALSE(c.total.passed());
  EXPECT_EQ(c.total.differ, 1u);
  ASSERT_EQ(c.differences.size(), 1u);
  EXPECT_EQ(c.differences[0].topic, "out");
  EXPECT_EQ(c.differences[0].difference.seq, 4u);
  c = compare_topics(f.reader, o.outputs, r.recorded, replayed, r.triggered, {"solver.cost"});
  EXPECT_TRUE(c.total.passed()) << "ignored through the schema";
  EXPECT_TRUE(c.warnings.empty());

  replayed["out"].pop_back();  // seq 9 never came
  c = compare_topics(f.reader, o.outputs, r.recorded, replayed, r.triggered, {"solver.cost"});
  EXPECT_EQ(c.total.missing, 1u);
  EXPECT_FALSE(c.total.passed());
}

TEST(ReplayReport, TimingSummaryAndKeyValueLines) {
  TimingSummary t = summarize_timing({});
  EXPECT_EQ(t.n, 0u);
  EXPECT_EQ(timing_lines(t), "");
  std::vector<int64_t> e;
  for (int i = 100; i >= 1; --i) e.push_back(i * 1000);  // 1..100 us, unsorted
  t = summarize_timing(e);
  EXPECT_EQ(t.n, 100u);
  EXPECT_DOUBLE_EQ(t.p50_ms, 0.050);  // nearest rank (common/stats): the ceil(0.5 * 100) = 50th
  EXPECT_DOUBLE_EQ(t.p99_ms, 0.099);
  EXPECT_DOUBLE_EQ(t.max_ms, 0.100);
  EXPECT_EQ(timing_lines(t),
            "timing_n=100\ntiming_p50_ms=0.0500\ntiming_p99_ms=0.0990\ntiming_max_ms=0.1000\n");
  EXPECT_EQ(output_lines({{"b", 3}, {"a", 1}}, true, 2),
            "output_b=3\noutput_a=1\nlockstep_timeouts=2\n");
  EXPECT_EQ(output_lines({{"b", 3}}, false, 2), "output_b=3\n");
  CompareResult c;
  c.equal = 4;
  c.differ = 1;
  c.missing = 2;
  c.unmatched = 3;
  EXPECT_EQ(compare_lines(c),
            "compare_equal=4\ncompare_differ=1\ncompare_missing=2\ncompare_unmatched=3\n");
  RunResult r;
  r.timing = {{10, 11, 12, 1}};
  Plan p;
  p.inputs[1].topic = "x/y";
  EXPECT_EQ(timing_csv(r, p), "target_ns,actual_ns,written_ns,topic\n10,11,12,x/y\n");
}

}  // namespace
}  // namespace kite::replay
