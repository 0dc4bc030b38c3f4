#include "replay/engine.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>

#include "replay/sample_header.hpp"
#include "replay/schedule.hpp"
#include "stats/percentile.hpp"

namespace kite::replay {

std::string check_options(ReplayOptions* o) {
  if (o->end_s >= 0.0 && o->end_s <= o->start_s) return "--end must be > --start";
  if (o->lockstep && o->outputs.empty()) return "--lockstep needs --lockstep-output TOPIC";
  if ((!o->out.empty() || o->compare) && o->outputs.empty()) {
    return "--out/--compare need --lockstep-output TOPIC";
  }
  for (const auto& r : o->remaps) {
    const auto eq = r.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == r.size()) {
      return "--remap '" + r + "': expected FROM=TO";
    }
  }
  if (o->wait_match_s < 0.0) o->wait_match_s = o->lockstep ? 10.0 : 2.0;
  return {};
}

std::string plan_replay(const mcap::McapReader& reader, const ReplayOptions& o,
                        const TopicLookup& lookup, Plan* plan) {
  *plan = Plan{};
  std::map<std::string, std::string> remap;
  for (const auto& r : o.remaps) {
    const auto eq = r.find('=');
    if (eq != std::string::npos) remap[r.substr(0, eq)] = r.substr(eq + 1);
  }
  const std::set<std::string> outputs(o.outputs.begin(), o.outputs.end());
  const std::set<std::string> wanted(o.topics.begin(), o.topics.end());
  for (const auto& t : wanted) {
    if (reader.channel_by_topic(t) == nullptr) return "--topics: '" + t + "' is not in " + o.file;
  }
  for (const auto& t : o.triggers) {
    if (wanted.empty() ? reader.channel_by_topic(t) == nullptr : wanted.count(t) == 0) {
      return "--lockstep-trigger '" + t + "' is not a replayed topic";
    }
  }
  TopicInfo info;
  for (const auto& t : outputs) {
    if (!lookup(t, &info)) return "--lockstep-output '" + t + "' is not a project topic";
  }

  for (const auto& [id, ch] : reader.channels()) {
    const bool output = outputs.count(ch.topic) > 0;
    if (wanted.empty() || wanted.count(ch.topic) > 0 || output) plan->scanned.insert(id);
    if (output && o.compare) plan->read.insert(id);
    const bool selected = wanted.empty() ? !output : wanted.count(ch.topic) > 0;
    if (!selected) continue;
    if (!lookup(ch.topic, &info) || ch.message_encoding != "cdr") {
      if (!wanted.empty()) return "'" + ch.topic + "' is not a project cdr topic: cannot replay";
      plan->warnings.push_back("skipping channel '" + ch.topic + "' (not a project cdr topic)");
      continue;
    }
    auto it = ch.metadata.find("type_name");
    if (it != ch.metadata.end() && it->second != info.type_name) {
      return "'" + ch.topic + "' was recorded as " + it->second + ", the registry says " +
             info.type_name;
    }
    PlannedInput in;
    in.recorded_topic = ch.topic;
    auto rm = remap.find(ch.topic);
    in.topic = rm == remap.end() ? ch.topic : rm->second;
    in.info = info;
    if (o.lockstep) {
      in.trigger = o.triggers.empty() ? info.periodic
                                      : std::find(o.triggers.begin(), o.triggers.end(), ch.topic) !=
                                            o.triggers.end();
    }
    plan->inputs[id] = in;
    plan->read.insert(id);
  }
  for (const auto& [from, to] : remap) {
    const auto* ch = reader.channel_by_topic(from);
    if (ch == nullptr || plan->inputs.count(ch->id) == 0) {
      return "--remap: '" + from + "' is not replayed";
    }
  }
  if (plan->inputs.empty()) return "nothing to replay: no selected project topic in " + o.file;
  if (o.lockstep) {
    bool any = false;
    for (const auto& [id, in] : plan->inputs) any = any || in.trigger;
    if (!any) return "--lockstep: no trigger topic among the inputs (see --lockstep-trigger)";
  }
  return {};
}

OpenResult open_recording(mcap::McapReader* reader, const ReplayOptions& o,
                          const TopicLookup& lookup, Plan* plan,
                          const std::vector<uint8_t>* bytes) {
  OpenResult r;
  auto damaged_or = [&](const mcap::Status& s) {
    r.damaged = reader->damage_report().damaged();
    r.error = o.file + ": " +
              (r.damaged ? "damaged: " + reader->damage_report().describe(reader->channels()) +
                               "; nothing replayed (--lenient replays what is readable, "
                               "kite-mcap doctor diagnoses)"
                         : s.message);
    return r;
  };
  mcap::ReaderOptions ro;
  ro.allow_partial = o.lenient;
  const mcap::Status s =
      bytes != nullptr ? reader->open_bytes(*bytes, ro) : reader->open(o.file, ro);
  if (!s.ok()) return damaged_or(s);
  r.error = plan_replay(*reader, o, lookup, plan);
  if (!r.error.empty()) return r;
  mcap::VerifyOptions vo;
  vo.channel_ids = &plan->scanned;
  if (auto v = reader->verify(vo); !v.ok()) return damaged_or(v);
  const auto& damage = reader->damage_report();
  if (damage.total_issues() > 0) {
    r.warning = o.file + ": " + (damage.damaged() ? "damaged, replaying leniently: " : "") +
                damage.describe(reader->channels());
  }
  return r;
}

namespace {

// One message of the timed replay, payload in one buffer (decoded before t0).
struct TimedMessage {
  uint64_t log_time = 0;
  uint16_t channel = 0;
  size_t offset = 0;
  size_t size = 0;
};

class Run {
 public:
  Run(const Plan& plan, const ReplayOptions& o, Port& port) : plan_(plan), o_(o), port_(port) {
    for (const auto& [id, in] : plan.inputs) r_.counts[id];
  }

  RunResult go(mcap::McapReader& reader) {
    const Window window =
        replay_window(reader.statistics().message_start_time, o_.start_s, o_.end_s);
    std::vector<TimedMessage> timed;  // timed mode: [origin, end]
    std::vector<uint8_t> payloads;    // their bytes
    const mcap::Status st = reader.read_messages(
        [&](const mcap::MessageView& m) -> bool {
          if (port_.stop_requested()) return false;
          if (reader.flagged(m)) return true;  // undecodable, counted by the pre-scan (lenient)
          auto it = plan_.inputs.find(m.channel_id);
          const bool input = it != plan_.inputs.end();
          const size_t size = static_cast<size_t>(m.size);
          switch (classify(m.log_time, input, input && it->second.info.config, window)) {
            case Role::kRecordedOutput:  // for --compare
              r_.recorded[m.channel->topic].add(m.data, size);
              return true;
            case Role::kConfigAtStart:
              pending_config_[m.channel_id].assign(m.data, m.data + size);
              return true;
            case Role::kDropped:  // keep reading outputs for --compare
              return true;
            case Role::kReplay:
              break;
          }
          if (o_.lockstep) return lockstep_step(m.channel_id, it->second, m.data, size);
          // Timed: decoded into memory first, so no chunk decompression, file read or
          // allocation happens between two scheduled writes.
          timed.push_back(TimedMessage{m.log_time, m.channel_id, payloads.size(), size});
          payloads.insert(payloads.end(), m.data, m.data + size);
          return true;
        },
        mcap::ReadOrder::kLogTime, &plan_.read);
    if (!st.ok()) {
      r_.damaged = reader.damage_report().damaged();
      r_.failure = o_.file + ": " + st.message;
      return std::move(r_);
    }
    if (!o_.lockstep && r_.failure.empty()) timed_run(timed, payloads, window);
    if (r_.failure.empty() && !started_ && !pending_config_.empty()) start_now();
    return std::move(r_);
  }

 private:
  // Writes one payload (write()); false stops the run.
  bool publish(uint16_t id, const uint8_t* d, size_t n) {
    const WriteStatus s = port_.write(id, d, n);
    if (s == WriteStatus::kOk) {
      ++r_.counts[id].written;
      return true;
    }
    return s == WriteStatus::kUndecodable ? undecodable(id) : fail(id, false);
  }

  // A payload the pre-scan let through but the type does not deserialize. Lenient:
  // counted, true (skip it); strict: the run stops as damage.
  bool undecodable(uint16_t id) {
    if (o_.lenient) {
      ++r_.counts[id].skipped;
      return true;
    }
    return fail(id, true);
  }

  bool fail(uint16_t id, bool damaged) {
    r_.failure = port_.error(id);
    if (r_.failure.empty()) r_.failure = "'" + plan_.inputs.at(id).topic + "': write failed";
    r_.damaged = damaged;
    return false;
  }

  bool start_now() {
    started_ = true;
    t0_ = port_.now_ns();
    for (const auto& [id, bytes] : pending_config_) {
      if (!publish(id, bytes.data(), bytes.size())) return false;
      if (o_.lockstep) port_.wait_acknowledged(id);
    }
    // An acknowledged sample is in the reader's history, but a listener-mode reader
    // (latest value) hands it to the service loop a moment later: settle before the
    // first trigger, or the service may answer it with its configured defaults.
    if (o_.lockstep && !pending_config_.empty()) port_.pause_us(o_.settle_us);
    return true;
  }

  bool lockstep_step(uint16_t id, const PlannedInput& in, const uint8_t* d, size_t n) {
    if (!started_ && !start_now()) return false;
    const uint64_t skipped = r_.counts[id].skipped;
    if (!publish(id, d, n)) return false;
    if (r_.counts[id].skipped != skipped) return true;  // lenient: nothing was written
    if (in.trigger) {
      uint64_t seq = 0;
      read_header(d, n, nullptr, &seq, nullptr);
      r_.triggered.insert(seq);
      ++expected_;
      if (!port_.wait_outputs(expected_)) {
        ++r_.timeouts;
        if (r_.timeout_events.size() < RunResult::kMaxTimeoutEvents) {
          r_.timeout_events.emplace_back(in.topic, seq);
        }
      }
    } else {
      if (!in.info.periodic) port_.wait_acknowledged(id);
      port_.pause_us(o_.settle_us);
    }
    return true;
  }

  void timed_run(const std::vector<TimedMessage>& timed, const std::vector<uint8_t>& payloads,
                 const Window& window) {
    r_.errors_ns.reserve(timed.size());
    if (o_.timing_rows) r_.timing.reserve(timed.size());
    if (!timed.empty() && !start_now()) return;
    const uint64_t spin_ns = static_cast<uint64_t>(std::max(o_.spin_us, 0)) * 1000;
    for (const TimedMessage& tm : timed) {
      if (port_.stop_requested()) break;
      // Deserialize before sleeping: only the write is on the clock.
      const WriteStatus p = port_.prepare(tm.channel, payloads.data() + tm.offset, tm.size);
      if (p != WriteStatus::kOk) {
        if (p == WriteStatus::kUndecodable ? undecodable(tm.channel) : fail(tm.channel, false)) {
          continue;  // lenient: skipped, counted
        }
        return;
      }
      const uint64_t target = schedule_target(t0_, tm.log_time, window, o_.rate);
      port_.sleep_until(target > spin_ns ? target - spin_ns : 0);
      uint64_t actual = port_.now_ns();
      while (actual < target && !port_.stop_requested()) actual = port_.now_ns();
      if (port_.write_prepared(tm.channel) != WriteStatus::kOk) {
        fail(tm.channel, false);
        return;
      }
      ++r_.counts[tm.channel].written;
      r_.errors_ns.push_back(static_cast<int64_t>(actual - target));
      if (o_.timing_rows) {
        r_.timing.push_back(
            TimingRow{target - t0_, actual - t0_, port_.now_ns() - t0_, tm.channel});
      }
    }
  }

  const Plan& plan_;
  const ReplayOptions& o_;
  Port& port_;
  RunResult r_;
  std::map<uint16_t, std::vector<uint8_t>> pending_config_;  // latest config before origin
  bool started_ = false;
  uint64_t t0_ = 0;
  uint64_t expected_ = 0;  // outputs expected per output topic (lockstep)
};

}  // namespace

RunResult run_replay(mcap::McapReader& reader, const Plan& plan, const ReplayOptions& o,
                     Port& port) {
  return Run(plan, o, port).go(reader);
}

TimingSummary summarize_timing(std::vector<int64_t> e) {
  TimingSummary s;
  if (e.empty()) return s;
  std::sort(e.begin(), e.end());
  auto q = [&](double p) {
    return static_cast<double>(kite::stats::percentile_of_sorted(e, p)) * 1e-6;
  };
  s.n = e.size();
  s.p50_ms = q(0.5);
  s.p99_ms = q(0.99);
  s.max_ms = static_cast<double>(e.back()) * 1e-6;
  return s;
}

std::string timing_lines(const TimingSummary& t) {
  if (t.n == 0) return {};
  char b[200];
  std::snprintf(b, sizeof b,
                "timing_n=%zu\ntiming_p50_ms=%.4f\ntiming_p99_ms=%.4f\ntiming_max_ms=%.4f\n", t.n,
                t.p50_ms, t.p99_ms, t.max_ms);
  return b;
}

std::string output_lines(const std::vector<std::pair<std::string, size_t>>& received, bool lockstep,
                         uint64_t timeouts) {
  std::string s;
  for (const auto& [topic, n] : received) s += "output_" + topic + "=" + std::to_string(n) + "\n";
  if (lockstep) s += "lockstep_timeouts=" + std::to_string(timeouts) + "\n";
  return s;
}

std::string compare_lines(const CompareResult& r) {
  return "compare_equal=" + std::to_string(r.equal) +
         "\ncompare_differ=" + std::to_string(r.differ) +
         "\ncompare_missing=" + std::to_string(r.missing) +
         "\ncompare_unmatched=" + std::to_string(r.unmatched) + "\n";
}

std::string timing_csv(const RunResult& r, const Plan& plan) {
  std::string s = "target_ns,actual_ns,written_ns,topic\n";
  for (const auto& row : r.timing) {
    auto it = plan.inputs.find(row.channel);
    s += std::to_string(row.target) + "," + std::to_string(row.actual) + "," +
         std::to_string(row.written) + "," + (it == plan.inputs.end() ? "" : it->second.topic) +
         "\n";
  }
  return s;
}

}  // namespace kite::replay
