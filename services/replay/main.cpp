// kite-replay: publishes the messages of an MCAP recording on their topics
// (docs/replay.md).
//
// Timed mode (default): message i is written at t0 + (log_time_i - origin) / rate on an
//   absolute CLOCK_MONOTONIC schedule (no drift), origin = first message + --start.
//   Samples are written unchanged, header included (the stamps are data, DESIGN rule 2).
//   Config topics (reliable, transient-local) recorded before --start are published at
//   t0 with their latest value, so a service under test has its parameters. The messages
//   are decoded into memory before t0; each is deserialized before its sleep, the sleep
//   is clock_nanosleep(TIMER_ABSTIME) to --spin-us before the target, then a spin, then
//   only the DDS write (--rt-priority: SCHED_FIFO, --mlock: mlockall; refusals warn).
// Lockstep mode (--lockstep): no clock. Each sample of a trigger topic is written, then
//   the replay waits until every --lockstep-output topic has delivered one more sample;
//   other inputs are written first and acknowledged (reliable) or given --settle-us
//   (best effort). The run goes as fast as the service under test and is reproducible.
// --out FILE records the --lockstep-output samples; --compare checks them against the
//   same topic in the recording, matched by header.seq, equal except
//   header.publish_stamp_ns. Exit 1 if any differs or is missing.
// Damage (docs/replay.md): before any DDS entity the whole recording is verified (every
//   chunk, every payload of the replayed and compared topics, McapReader::verify).
//   Strict (default): a damaged file is refused, exit 3, the first problem and the counts
//   of what would be skipped in the log. --lenient: the same counts as a warning, the
//   damaged chunks and messages are skipped. A payload that still fails to deserialize
//   while replaying stops the replay (exit 3) or, --lenient, is skipped and counted.
// Exit codes: 0 done, 1 runtime failure or --compare difference, 2 bad option or config,
//   3 recording damaged (strict).
#include "dds/participant.hpp"
#include "dds/stamp.hpp"
#include "dds/topics.hpp"
#include "mcap/cdr.hpp"
#include "mcap/reader.hpp"
#include "recorder/recording_file.hpp"
#include "replay/compare.hpp"
#include "replay/schedule.hpp"
#include "replay/topic_io.hpp"
#include "service/cli_checks.hpp"
#include "service/service.hpp"
#include "stats/percentile.hpp"
#include "svc_common/runtime.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <time.h>

#include <algorithm>
#include <cinttypes>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace mc = kite::mcap;
using kite::service::StepResult;

constexpr int kExitDamaged = 3;
// The exit code a configure()/step() failure maps to (run_service returns 1 for both):
// kExitConfigError for an option error, kExitDamaged for a damaged recording.
int g_failure_exit = kite::service::kExitFailure;

struct ReplayOptions {
  std::string file;
  double rate = 1.0;
  double start_s = 0.0;
  double end_s = -1.0;  // <0: to the end
  std::vector<std::string> topics;
  std::vector<std::string> remaps;
  bool lockstep = false;
  std::vector<std::string> outputs;
  std::vector<std::string> triggers;
  double lockstep_timeout_s = 2.0;
  int settle_us = 2000;
  std::string out;
  bool compare = false;
  std::vector<std::string> compare_ignore;  // dotted member paths, e.g. solver.solve_time_us
  double wait_match_s = -1.0;               // <0: 2 s timed, 10 s lockstep
  // --domain-id, --deadline-ms over the config's `dds` section; --rt-priority, --cpu,
  // --mlock as every service (services/svc_common/runtime.hpp).
  kite::svc::RuntimeOptions rt;
  std::string timing_csv;
  int spin_us = 100;
  bool lenient = false;  // replay over damage (skipped, counted) instead of exit 3
};

uint64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1000000000ULL + static_cast<uint64_t>(ts.tv_nsec);
}

// Sleeps until CLOCK_MONOTONIC reaches `t` [ns], in slices so that a stop is seen.
void sleep_until_mono(uint64_t t) {
  constexpr uint64_t kSlice = 100'000'000;
  while (!kite::service::stop_requested()) {
    const uint64_t now = mono_ns();
    if (now >= t) return;
    const uint64_t until = (t - now > kSlice) ? now + kSlice : t;
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(until / 1000000000ULL);
    ts.tv_nsec = static_cast<long>(until % 1000000000ULL);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
  }
}

// One message of the timed replay, payload in one buffer (decoded before t0).
struct TimedMessage {
  uint64_t log_time = 0;
  uint16_t channel = 0;
  size_t offset = 0;
  size_t size = 0;
};

// --timing-csv row [ns since t0]: schedule, write start, write end.
struct TimingRow {
  uint64_t target = 0;
  uint64_t actual = 0;
  uint64_t written = 0;
  uint16_t channel = 0;
};

struct Input {
  const kite::dds::TopicSpec* spec = nullptr;
  std::string topic;  // published name (after --remap)
  std::unique_ptr<kite::replay::SampleWriter> writer;
  bool trigger = false;
  uint64_t written = 0;
  uint64_t skipped = 0;  // lenient: payloads that did not deserialize
};

// Output samples of the service under test, received on DDS threads.
struct OutputLog {
  std::mutex mutex;
  std::condition_variable cv;
  std::map<std::string, uint64_t> counts;
  std::vector<std::pair<std::string, kite::recorder::QueuedSample>> samples;
};

class ReplayNode : public kite::service::Node {
 public:
  ReplayNode(const kite::service::ServiceContext& ctx, const ReplayOptions& o)
      : ctx_(ctx), opt_(o) {}

  std::string configure(const kite::config::SystemConfig& config) override {
    // Ranges are checked by CLI11 (exit 2); these relations are command-line errors too.
    g_failure_exit = kite::service::kExitConfigError;
    if (opt_.end_s >= 0.0 && opt_.end_s <= opt_.start_s) return "--end must be > --start";
    if (opt_.lockstep && opt_.outputs.empty()) return "--lockstep needs --lockstep-output TOPIC";
    if ((!opt_.out.empty() || opt_.compare) && opt_.outputs.empty()) {
      return "--out/--compare need --lockstep-output TOPIC";
    }
    if (opt_.wait_match_s < 0.0) opt_.wait_match_s = opt_.lockstep ? 10.0 : 2.0;

    std::map<std::string, std::string> remap;
    for (const auto& r : opt_.remaps) {
      const auto eq = r.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == r.size()) {
        return "--remap '" + r + "': expected FROM=TO";
      }
      remap[r.substr(0, eq)] = r.substr(eq + 1);
    }
    g_failure_exit = kite::service::kExitFailure;

    mc::ReaderOptions ro;
    ro.allow_partial = opt_.lenient;
    if (auto s = reader_.open(opt_.file, ro); !s.ok()) {
      if (reader_.damage_report().damaged()) return refuse_damaged();
      return opt_.file + ": " + s.message;
    }

    const std::set<std::string> outputs(opt_.outputs.begin(), opt_.outputs.end());
    std::set<std::string> wanted(opt_.topics.begin(), opt_.topics.end());
    for (const auto& t : wanted) {
      if (reader_.channel_by_topic(t) == nullptr) {
        return "--topics: '" + t + "' is not in " + opt_.file;
      }
    }
    for (const auto& t : opt_.triggers) {
      if (opt_.topics.empty() ? reader_.channel_by_topic(t) == nullptr : wanted.count(t) == 0) {
        return "--lockstep-trigger '" + t + "' is not a replayed topic";
      }
    }
    for (const auto& t : outputs) {
      if (kite::dds::find_topic(t.c_str()) == nullptr) {
        return "--lockstep-output '" + t + "' is not a project topic";
      }
    }

    // The pre-scan, before any DDS entity: every chunk, every payload of the channels
    // replayed or compared. Strict: damage refuses the replay (exit 3); lenient: counted
    // here, skipped while replaying.
    std::set<uint16_t> scanned;
    for (const auto& [id, ch] : reader_.channels()) {
      if (wanted.empty() || wanted.count(ch.topic) > 0 || outputs.count(ch.topic) > 0) {
        scanned.insert(id);
      }
    }
    mc::VerifyOptions vo;
    vo.channel_ids = &scanned;
    if (auto s = reader_.verify(vo); !s.ok()) {
      if (reader_.damage_report().damaged()) return refuse_damaged();
      return opt_.file + ": " + s.message;
    }
    if (reader_.damage_report().total_issues() > 0) {
      ctx_.logger->warn("{}: {}{}", opt_.file,
                        reader_.damage_report().damaged() ? "damaged, replaying leniently: " : "",
                        reader_.damage_report().describe(reader_.channels()));
    }

    // Before the participant: its threads inherit priority and affinity (mlockall with
    // MCL_FUTURE also covers the messages decoded before t0).
    kite::svc::apply_realtime(opt_.rt, *ctx_.logger);
    // The participant as every service builds it: the config's `dds` section (allowed
    // addresses, peers, discovery server, shared memory, data-sharing, lease), with
    // --domain-id / --deadline-ms over it.
    settings_ = kite::svc::dds_settings(config, opt_.rt);
    if (auto e = settings_.validate(); !e.empty()) return e;
    auto p = kite::dds::Participant::create(settings_, ctx_.name);
    if (!p) return p.error();
    participant_ = std::move(*p);

    for (const auto& [id, ch] : reader_.channels()) {
      const bool selected =
          wanted.empty() ? outputs.count(ch.topic) == 0 : wanted.count(ch.topic) > 0;
      if (!selected) continue;
      const auto* spec = kite::dds::find_topic(ch.topic.c_str());
      if (spec == nullptr || ch.message_encoding != "cdr") {
        if (!wanted.empty()) return "'" + ch.topic + "' is not a project cdr topic: cannot replay";
        ctx_.logger->warn("skipping channel '{}' (not a project cdr topic)", ch.topic);
        continue;
      }
      auto it = ch.metadata.find("type_name");
      if (it != ch.metadata.end() && it->second != spec->type_name) {
        return "'" + ch.topic + "' was recorded as " + it->second + ", the registry says " +
               spec->type_name;
      }
      Input in;
      in.spec = spec;
      auto rm = remap.find(ch.topic);
      in.topic = rm == remap.end() ? ch.topic : rm->second;
      if (opt_.lockstep) {
        in.trigger = opt_.triggers.empty() ? spec->kind == kite::dds::TopicKind::kPeriodic
                                           : std::find(opt_.triggers.begin(), opt_.triggers.end(),
                                                       ch.topic) != opt_.triggers.end();
      }
      auto w =
          kite::replay::find_type_ops(spec->type_name)->make_writer(*participant_, *spec, in.topic);
      if (!w) return w.error();
      in.writer = std::move(*w);
      inputs_[id] = std::move(in);
    }
    for (const auto& [from, to] : remap) {
      const auto* ch = reader_.channel_by_topic(from);
      if (ch == nullptr || inputs_.count(ch->id) == 0) {
        return "--remap: '" + from + "' is not replayed";
      }
    }
    if (inputs_.empty()) return "nothing to replay: no selected project topic in " + opt_.file;
    if (opt_.lockstep) {
      bool any = false;
      for (const auto& [id, in] : inputs_) any = any || in.trigger;
      if (!any) return "--lockstep: no trigger topic among the inputs (see --lockstep-trigger)";
    }

    for (const auto& t : outputs) {
      const auto* spec = kite::dds::find_topic(t.c_str());
      const std::string& name = t;
      auto r =
          kite::replay::find_type_ops(spec->type_name)
              ->make_reader(*participant_, *spec, [this, name](const kite::replay::SampleView& v) {
                kite::recorder::QueuedSample s;
                s.sequence = static_cast<uint32_t>(v.seq & 0xffffffffu);
                s.log_time = v.reception_ns;
                s.publish_time = v.publish_ns != 0 ? v.publish_ns : v.reception_ns;
                s.data.assign(v.data, v.data + v.size);
                {
                  std::lock_guard<std::mutex> lock(outputs_.mutex);
                  ++outputs_.counts[name];
                  outputs_.samples.emplace_back(name, std::move(s));
                }
                outputs_.cv.notify_all();
              });
      if (!r) return r.error();
      output_readers_[t] = std::move(*r);
    }
    return {};
  }

  std::string activate() override {
    // Discovery: wait until the inputs have readers and the outputs a writer.
    const uint64_t deadline = mono_ns() + static_cast<uint64_t>(opt_.wait_match_s * 1e9);
    std::vector<std::string> missing;
    while (!kite::service::stop_requested()) {
      missing.clear();
      for (const auto& [id, in] : inputs_) {
        if (in.writer->matched_readers() < 1) missing.push_back("no reader of '" + in.topic + "'");
      }
      for (const auto& [t, r] : output_readers_) {
        if (r->matched_writers() < 1) missing.push_back("no writer of '" + t + "'");
      }
      if (missing.empty() || mono_ns() > deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!missing.empty()) {
      std::string all;
      for (const auto& m : missing) all += (all.empty() ? "" : "; ") + m;
      if (opt_.lockstep) {
        return "lockstep after " + std::to_string(opt_.wait_match_s) + " s: " + all;
      }
      ctx_.logger->warn("after {} s: {} (replaying anyway)", opt_.wait_match_s, all);
    }
    // Let the readers' first matched heartbeats settle so the first sample is not lost.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    return {};
  }

  StepResult step() override {
    const kite::replay::Window window = kite::replay::replay_window(
        reader_.statistics().message_start_time, opt_.start_s, opt_.end_s);
    std::set<uint16_t> ids;
    for (const auto& [id, in] : inputs_) ids.insert(id);
    if (opt_.compare) {
      for (const auto& t : opt_.outputs) {
        if (const auto* ch = reader_.channel_by_topic(t)) ids.insert(ch->id);
      }
    }

    std::map<uint16_t, std::vector<uint8_t>> pending_config;  // latest config before origin
    bool started = false;
    uint64_t t0 = 0;
    uint64_t expected = 0;  // outputs expected per output topic (lockstep)
    std::string failure;
    std::vector<int64_t> errors_ns;
    std::vector<TimingRow> timing;
    std::vector<TimedMessage> timed;  // timed mode: [origin, end]
    std::vector<uint8_t> payloads;    // their bytes

    auto publish = [&](Input& in, const uint8_t* d, size_t n) -> bool {
      if (!in.writer->write(d, n)) {
        if (!in.writer->prepare(d, n) && undecodable(in)) return true;  // lenient: skipped
        failure = in.writer->error();
        return false;
      }
      ++in.written;
      return true;
    };
    auto start_now = [&]() -> bool {
      started = true;
      t0 = mono_ns();
      for (auto& [id, bytes] : pending_config) {
        if (!publish(inputs_[id], bytes.data(), bytes.size())) return false;
        if (opt_.lockstep) {
          inputs_[id].writer->wait_for_acknowledgments(std::chrono::milliseconds(1000));
        }
      }
      // An acknowledged sample is in the reader's history, but a listener-mode reader
      // (latest value) hands it to the service loop a moment later: settle before the
      // first trigger, or the service may answer it with its configured defaults.
      if (opt_.lockstep && !pending_config.empty()) {
        std::this_thread::sleep_for(std::chrono::microseconds(opt_.settle_us));
      }
      return true;
    };

    const mc::Status st = reader_.read_messages(
        [&](const mc::MessageView& m) -> bool {
          if (kite::service::stop_requested()) return false;
          if (reader_.flagged(m)) return true;  // undecodable, counted by the pre-scan (lenient)
          auto it = inputs_.find(m.channel_id);
          const bool input = it != inputs_.end();
          switch (kite::replay::classify(
              m.log_time, input, input && it->second.spec->kind == kite::dds::TopicKind::kConfig,
              window)) {
            case kite::replay::Role::kRecordedOutput:  // for --compare
              recorded_[m.channel->topic].add(m.data, static_cast<size_t>(m.size));
              return true;
            case kite::replay::Role::kConfigAtStart:
              pending_config[m.channel_id].assign(m.data, m.data + m.size);
              return true;
            case kite::replay::Role::kDropped:  // keep reading outputs for --compare
              return true;
            case kite::replay::Role::kReplay:
              break;
          }
          Input& in = it->second;
          if (opt_.lockstep) {
            if (!started && !start_now()) return false;
            if (!publish(in, m.data, m.size)) return false;
            if (in.trigger) {
              uint64_t seq = 0;
              kite::replay::read_header(m.data, m.size, nullptr, &seq, nullptr);
              triggered_seqs_.insert(seq);
              ++expected;
              wait_outputs(expected, seq, in.topic);
            } else if (in.spec->kind != kite::dds::TopicKind::kPeriodic) {
              in.writer->wait_for_acknowledgments(std::chrono::milliseconds(1000));
              std::this_thread::sleep_for(std::chrono::microseconds(opt_.settle_us));
            } else {
              std::this_thread::sleep_for(std::chrono::microseconds(opt_.settle_us));
            }
            return true;
          }
          // Timed: decoded into memory first, so no chunk decompression, file read or
          // allocation happens between two scheduled writes.
          timed.push_back(
              TimedMessage{m.log_time, m.channel_id, payloads.size(), static_cast<size_t>(m.size)});
          payloads.insert(payloads.end(), m.data, m.data + m.size);
          return true;
        },
        mc::ReadOrder::kLogTime, &ids);
    if (!st.ok()) {
      if (reader_.damage_report().damaged()) g_failure_exit = kExitDamaged;
      ctx_.logger->error("{}: {}", opt_.file, st.message);
      return StepResult::kFailed;
    }
    if (!opt_.lockstep && failure.empty()) {
      errors_ns.reserve(timed.size());
      if (!opt_.timing_csv.empty()) timing.reserve(timed.size());
      if (!timed.empty() && !start_now()) {
        ctx_.logger->error("{}", failure);
        return StepResult::kFailed;
      }
      const uint64_t spin_ns = static_cast<uint64_t>(std::max(opt_.spin_us, 0)) * 1000;
      for (const TimedMessage& tm : timed) {
        if (kite::service::stop_requested()) break;
        Input& in = inputs_[tm.channel];
        // Deserialize before sleeping: only the DDS write is on the clock.
        if (!in.writer->prepare(payloads.data() + tm.offset, tm.size)) {
          if (undecodable(in)) continue;  // lenient: skipped, counted
          failure = in.writer->error();
          break;
        }
        const uint64_t target = kite::replay::schedule_target(t0, tm.log_time, window, opt_.rate);
        sleep_until_mono(target > spin_ns ? target - spin_ns : 0);
        uint64_t actual = mono_ns();
        while (actual < target) actual = mono_ns();  // the last --spin-us: no wake-up latency
        if (!in.writer->write_prepared()) {
          failure = in.writer->error();
          break;
        }
        ++in.written;
        errors_ns.push_back(static_cast<int64_t>(actual - target));
        if (!opt_.timing_csv.empty()) {
          timing.push_back(TimingRow{target - t0, actual - t0, mono_ns() - t0, tm.channel});
        }
      }
    }
    if (!failure.empty()) {
      ctx_.logger->error("{}", failure);
      return StepResult::kFailed;
    }
    if (!started && !pending_config.empty() && !start_now()) {
      ctx_.logger->error("{}", failure);
      return StepResult::kFailed;
    }
    // Reliable inputs: make sure the last samples arrived before the writers go away.
    // Best-effort (periodic) inputs have no acknowledgment: linger 100 ms, or a reader can
    // lose the last sample. Over UDP the participant's removal and the last datagram reach
    // the reader on different sockets and threads, and a reader unmatched from the writer
    // first drops the sample (3 of 8 runs of replay_process before this).
    bool periodic = false;
    for (auto& [id, in] : inputs_) {
      if (in.spec->kind != kite::dds::TopicKind::kPeriodic) {
        in.writer->wait_for_acknowledgments(std::chrono::milliseconds(1000));
      } else {
        periodic = true;
      }
    }
    if (!opt_.outputs.empty() && !opt_.lockstep) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    } else if (periodic) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }

    report_timing(errors_ns);
    if (!opt_.timing_csv.empty()) {
      std::ofstream f(opt_.timing_csv);
      f << "target_ns,actual_ns,written_ns,topic\n";
      for (const auto& r : timing) {
        f << r.target << "," << r.actual << "," << r.written << "," << inputs_[r.channel].topic
          << "\n";
      }
    }
    for (const auto& [id, in] : inputs_) {
      ctx_.logger->info("'{}': {} written", in.topic, in.written);
      if (in.skipped > 0) {
        ctx_.logger->warn("'{}': {} messages skipped (payload does not deserialize)", in.topic,
                          in.skipped);
      }
    }
    if (reader_.damage_report().damaged()) {
      ctx_.logger->warn("{}: replayed leniently over damage: {}", opt_.file,
                        reader_.damage_report().describe(reader_.channels()));
    }
    return finish() ? StepResult::kFinished : StepResult::kFailed;
  }

  void deactivate() override {
    output_readers_.clear();
    inputs_.clear();
    participant_.reset();
  }

 private:
  // Strict: the refusal (exit 3), before any DDS entity.
  std::string refuse_damaged() {
    g_failure_exit = kExitDamaged;
    return opt_.file + ": damaged: " + reader_.damage_report().describe(reader_.channels()) +
           "; nothing replayed (--lenient replays what is readable, kite-mcap doctor diagnoses)";
  }

  // A payload the pre-scan let through but the DDS type does not deserialize. Lenient:
  // counted, true (skip it); strict: the replay stops with exit 3.
  bool undecodable(Input& in) {
    if (!opt_.lenient) {
      g_failure_exit = kExitDamaged;
      return false;
    }
    ++in.skipped;
    return true;
  }

  void wait_outputs(uint64_t expected, uint64_t seq, const std::string& topic) {
    std::unique_lock<std::mutex> lock(outputs_.mutex);
    const auto timeout =
        std::chrono::microseconds(static_cast<int64_t>(opt_.lockstep_timeout_s * 1e6));
    const bool ok = outputs_.cv.wait_for(lock, timeout, [&] {
      for (const auto& t : opt_.outputs) {
        if (outputs_.counts[t] < expected) return false;
      }
      return true;
    });
    if (!ok) {
      ++timeouts_;
      if (timeouts_ <= 5) {
        ctx_.logger->warn("lockstep: no output within {} s for '{}' seq {}",
                          opt_.lockstep_timeout_s, topic, seq);
      }
      // Resynchronise: a lost sample must not stall every later step.
      for (const auto& t : opt_.outputs) {
        if (outputs_.counts[t] < expected) outputs_.counts[t] = expected;
      }
    }
  }

  void report_timing(std::vector<int64_t>& e) {
    if (e.empty()) return;
    std::sort(e.begin(), e.end());
    auto q = [&](double p) {
      return static_cast<double>(kite::stats::percentile_of_sorted(e, p)) * 1e-6;
    };
    ctx_.logger->info(
        "timing error [ms] (write - schedule, n={}): p50 {:.3f} p99 {:.3f} max {:.3f}", e.size(),
        q(0.5), q(0.99), static_cast<double>(e.back()) * 1e-6);
    std::printf("timing_n=%zu\ntiming_p50_ms=%.4f\ntiming_p99_ms=%.4f\ntiming_max_ms=%.4f\n",
                e.size(), q(0.5), q(0.99), static_cast<double>(e.back()) * 1e-6);
    std::fflush(stdout);
  }

  // --out and --compare. Returns false if the comparison failed.
  bool finish() {
    std::vector<std::pair<std::string, kite::recorder::QueuedSample>> samples;
    std::map<std::string, uint64_t> counts;
    {
      std::lock_guard<std::mutex> lock(outputs_.mutex);
      samples = outputs_.samples;
      counts = outputs_.counts;
    }
    for (const auto& t : opt_.outputs) {
      uint64_t n = 0;
      for (const auto& [name, s] : samples) n += name == t ? 1 : 0;
      ctx_.logger->info("output '{}': {} received", t, n);
      std::printf("output_%s=%" PRIu64 "\n", t.c_str(), n);
    }
    if (opt_.lockstep) std::printf("lockstep_timeouts=%" PRIu64 "\n", timeouts_);
    if (!opt_.out.empty()) {
      kite::recorder::RecordingFile f;
      mc::WriterOptions wo;
      wo.library = "kite_mcap 0.1; kite-replay " + ctx_.version;
      auto s =
          f.open(opt_.out, wo, {{"replay_of", opt_.file}, {"lockstep", opt_.lockstep ? "1" : "0"}});
      std::map<std::string, uint16_t> ch;
      for (const auto& t : opt_.outputs) {
        if (s.ok()) ch[t] = f.add_topic(*kite::dds::find_topic(t.c_str()), t, settings_);
        if (s.ok() && ch[t] == 0) s = mc::Status::error(f.error());
      }
      for (auto& [name, smp] : samples) {
        if (!s.ok()) break;
        smp.channel = ch[name];
        s = f.write(smp);
      }
      if (s.ok()) s = f.close();
      if (!s.ok()) {
        ctx_.logger->error("--out {}: {}", opt_.out, s.message);
        return false;
      }
    }
    if (!opt_.compare) return true;

    kite::replay::CompareResult total;
    size_t logged = 0;  // differences logged, over all topics
    for (const auto& t : opt_.outputs) {
      // Decoder for --compare-ignore: bytes that differ are compared member by member.
      mc::ChannelDecoder decoder;
      kite::replay::CompareOptions co;
      if (!opt_.compare_ignore.empty()) {
        const auto* ch = reader_.channel_by_topic(t);
        auto sc = ch != nullptr ? reader_.schemas().find(ch->schema_id) : reader_.schemas().end();
        if (sc != reader_.schemas().end() && decoder.init(sc->second, ch->message_encoding).ok()) {
          co.ignore = opt_.compare_ignore;
          co.decoder = &decoder;
        } else {
          ctx_.logger->warn("--compare-ignore: no decodable schema for '{}'", t);
        }
      }
      std::vector<const std::vector<uint8_t>*> replayed;
      for (const auto& [name, smp] : samples) {
        if (name == t) replayed.push_back(&smp.data);
      }
      const kite::replay::CompareResult r =
          kite::replay::compare_outputs(recorded_[t], replayed, triggered_seqs_, co);
      for (const auto& d : r.differences) {
        if (logged++ >= kite::replay::CompareResult::kMaxDifferences) break;
        ctx_.logger->error(
            "compare '{}' seq {}: differs from the recording (sizes {} / {}, first byte {})", t,
            d.seq, d.recorded_size, d.replayed_size, d.first_byte);
      }
      total.add(r);
    }
    const uint64_t equal = total.equal, differ = total.differ, missing = total.missing,
                   unmatched = total.unmatched;
    std::printf("compare_equal=%" PRIu64 "\ncompare_differ=%" PRIu64 "\ncompare_missing=%" PRIu64
                "\ncompare_unmatched=%" PRIu64 "\n",
                equal, differ, missing, unmatched);
    std::fflush(stdout);
    ctx_.logger->info("compare: {} equal, {} differ, {} missing, {} not in the recording", equal,
                      differ, missing, unmatched);
    return total.passed();
  }

  kite::service::ServiceContext ctx_;
  ReplayOptions opt_;
  kite::dds::DdsSettings settings_;
  mc::McapReader reader_;
  std::unique_ptr<kite::dds::Participant> participant_;
  std::map<uint16_t, Input> inputs_;
  std::map<std::string, std::unique_ptr<kite::replay::SampleReader>> output_readers_;
  OutputLog outputs_;
  std::map<std::string, kite::replay::RecordedOutputs> recorded_;
  std::set<uint64_t> triggered_seqs_;
  uint64_t timeouts_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  auto opt = std::make_shared<ReplayOptions>();
  kite::service::ServiceSpec spec;
  spec.name = "replay";
  spec.description = "publish a recording's topics with the original timing, or in lockstep";
  spec.add_options = [opt](CLI::App& app) {
    app.add_option("file", opt->file, "MCAP recording")->required();
    app.add_option("--rate", opt->rate, "Speed factor (2: twice as fast)")
        ->check(kite::cli::finite_range(1e-3, 1e3))
        ->capture_default_str();
    app.add_option("--start", opt->start_s, "[s] start offset from the first message")
        ->check(kite::cli::finite_range(0.0, 1e7))
        ->capture_default_str();
    app.add_option("--end", opt->end_s, "[s] end offset from the first message (default: end)")
        ->check(kite::cli::finite_range(0.0, 1e7));
    app.add_option("--topics", opt->topics, "Topics to replay (default: all but the outputs)")
        ->delimiter(',');
    app.add_option("--remap", opt->remaps, "Publish topic FROM as TO (repeatable)")
        ->type_name("FROM=TO")
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    app.add_flag("--lockstep", opt->lockstep,
                 "One trigger input at a time, waiting for the outputs");
    app.add_option("--lockstep-output", opt->outputs,
                   "Output topic of the service under test (repeatable)")
        ->delimiter(',');
    app.add_option("--lockstep-trigger", opt->triggers,
                   "Input topics that each produce one output (default: periodic inputs)")
        ->delimiter(',');
    app.add_option("--lockstep-timeout-s", opt->lockstep_timeout_s, "[s] wait for one output")
        ->check(kite::cli::finite_range(1e-3, 3600.0))
        ->capture_default_str();
    app.add_option("--settle-us", opt->settle_us,
                   "[us] lockstep pause after a non-trigger input (after its ack if reliable)")
        ->check(CLI::Range(0, 10'000'000))
        ->capture_default_str();
    app.add_option("--out", opt->out, "Record the received outputs into this MCAP file");
    app.add_flag("--compare", opt->compare,
                 "Compare the outputs with the recording (header.seq, all but publish_stamp_ns)");
    app.add_option(
           "--compare-ignore", opt->compare_ignore,
           "Member left out of --compare (wall-clock diagnostics), e.g. solver.solve_time_us")
        ->delimiter(',');
    app.add_option("--wait-match-s", opt->wait_match_s,
                   "[s] wait for readers/writers to match (default 2 timed, 10 lockstep)")
        ->check(kite::cli::finite_range(0.0, 3600.0));
    kite::svc::add_runtime_options(app, &opt->rt);
    app.add_option("--timing-csv", opt->timing_csv, "Write target/actual write times (timed mode)");
    app.add_option("--spin-us", opt->spin_us,
                   "[us] timed mode: sleep until this long before a write, then spin")
        ->check(CLI::Range(0, 1'000'000))
        ->capture_default_str();
    app.add_flag("--lenient", opt->lenient,
                 "Replay over damage: skip damaged chunks and undecodable messages (counted "
                 "in the log) instead of refusing the recording with exit 3");
  };
  spec.factory = [opt](const kite::service::ServiceContext& ctx) {
    return std::make_unique<ReplayNode>(ctx, *opt);
  };
  const int rc = kite::service::run_service(argc, argv, spec);
  return rc == kite::service::kExitFailure ? g_failure_exit : rc;
}
