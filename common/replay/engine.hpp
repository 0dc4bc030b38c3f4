// The replay engine of kite-replay (docs/replay.md), without DDS and without a clock of
// its own: what to replay (plan_replay), then the run over a recording (run_replay)
// through a Port that the service implements over DDS and a test in memory.
//
// Plan: the replayed topics are --topics (default: every project cdr topic of the file
//   but the --lockstep-output ones), each published under its --remap name; a channel
//   whose type_name metadata differs from the registry is refused. Lockstep triggers are
//   --lockstep-trigger, or by default the periodic inputs.
// Run (schedule.hpp for the window): the latest config sample of each config topic
//   before the window is written at t0; then
//   - timed: every message in the window, decoded into memory first, is prepared (its
//     payload deserialized), the port sleeps until --spin-us before its target
//     t0 + (log_time - origin) / rate, spins on the port's clock to the target, and
//     only then writes (write - target is the timing error);
//   - lockstep: each message in turn; after a trigger input the engine waits until every
//     output topic has delivered one more sample (a timeout is counted and resynchronises,
//     so one lost sample does not stall every later step); a reliable non-trigger input
//     is acknowledged, then --settle-us; a periodic one gets --settle-us.
//   Messages of the compared output topics are kept as the recorded outputs (compare.hpp).
// Damage: a message the reader flagged (pre-scan, lenient) is skipped; a payload that does
//   not deserialize stops the run as damage (exit 3) or, lenient, is skipped and counted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "mcap/reader.hpp"
#include "replay/compare.hpp"

namespace kite::replay {

// The options of kite-replay that decide what is replayed and how (the CLI binds them).
struct ReplayOptions {
  std::string file;  // for messages
  double rate = 1.0;
  double start_s = 0.0;
  double end_s = -1.0;  // <0: to the end
  std::vector<std::string> topics;
  std::vector<std::string> remaps;  // FROM=TO
  bool lockstep = false;
  std::vector<std::string> outputs;
  std::vector<std::string> triggers;
  double lockstep_timeout_s = 2.0;
  int settle_us = 2000;
  std::string out;
  bool compare = false;
  std::vector<std::string> compare_ignore;  // dotted member paths, e.g. solver.solve_time_us
  double wait_match_s = -1.0;               // <0: 2 s timed, 10 s lockstep
  bool timing_rows = false;                 // keep one TimingRow per timed write
  int spin_us = 100;
  bool lenient = false;  // replay over damage (skipped, counted) instead of exit 3
};

// The relations between options that CLI ranges cannot express; fills the defaults that
// depend on the mode (wait_match_s). Empty if fine, else the command-line error.
std::string check_options(ReplayOptions* o);

// What the engine needs of a registry topic (common/dds/topics.hpp, looked up by the shell).
struct TopicInfo {
  std::string type_name;
  bool periodic = false;  // TopicKind::kPeriodic: best effort, no acknowledgment
  bool config = false;    // TopicKind::kConfig: the latest before the window goes out at t0
};
// False if `topic` is not a project topic.
using TopicLookup = std::function<bool(const std::string& topic, TopicInfo* info)>;

struct PlannedInput {
  std::string recorded_topic;  // channel topic in the file
  std::string topic;           // published name (after --remap)
  TopicInfo info;
  bool trigger = false;  // lockstep: waits for the outputs after it
};

struct Plan {
  std::map<uint16_t, PlannedInput> inputs;  // by channel id
  std::set<uint16_t> scanned;               // channels the pre-scan verifies
  std::set<uint16_t> read;                  // channels the run reads (inputs, compared outputs)
  std::vector<std::string> warnings;        // channels skipped
};

// Plans the replay of `reader`'s file. Empty if fine, else the error (exit 1 unless the
// caller says otherwise). Needs no DDS: the shell then creates one writer per input and
// one reader per output.
std::string plan_replay(const mcap::McapReader& reader, const ReplayOptions& o,
                        const TopicLookup& lookup, Plan* plan);

// Opens `o.file` (lenient: allow_partial), plans the replay, then verifies before any
// DDS entity every chunk and every payload of the replayed and compared channels
// (McapReader::verify). Strict: damage refuses the replay (damaged, exit 3); lenient:
// `warning` counts what will be skipped. `bytes`: the file's content instead of reading
// it (tests).
struct OpenResult {
  std::string error;     // empty: ready to replay
  bool damaged = false;  // the error is damage of the recording (exit 3)
  std::string warning;   // damage found and tolerated (lenient), to log
};
OpenResult open_recording(mcap::McapReader* reader, const ReplayOptions& o,
                          const TopicLookup& lookup, Plan* plan,
                          const std::vector<uint8_t>* bytes = nullptr);

enum class WriteStatus { kOk, kUndecodable, kFailed };

// The outside world of the engine: DDS in kite-replay, memory in the tests.
class Port {
 public:
  virtual ~Port() = default;
  // Deserializes and writes a payload of input `channel` (kUndecodable: it does not
  // deserialize; kFailed: the bus refused it, error() says why).
  virtual WriteStatus write(uint16_t channel, const uint8_t* data, size_t size) = 0;
  // The two halves of write(): deserialize into the channel's sample, then write it.
  virtual WriteStatus prepare(uint16_t channel, const uint8_t* data, size_t size) = 0;
  virtual WriteStatus write_prepared(uint16_t channel) = 0;
  virtual std::string error(uint16_t channel) const = 0;
  // Reliable input: waits (bounded) until every matched reader acknowledged.
  virtual void wait_acknowledged(uint16_t channel) = 0;
  virtual void pause_us(int us) = 0;
  // Lockstep: waits until every output topic has delivered `expected` samples in all.
  // On timeout returns false and counts the missing samples as delivered.
  virtual bool wait_outputs(uint64_t expected) = 0;
  virtual uint64_t now_ns() = 0;                // [ns] monotonic
  virtual void sleep_until(uint64_t t_ns) = 0;  // returns early on a stop
  virtual bool stop_requested() const = 0;
};

// --timing-csv row [ns since t0]: schedule, write start, write end.
struct TimingRow {
  uint64_t target = 0;
  uint64_t actual = 0;
  uint64_t written = 0;
  uint16_t channel = 0;
};

struct InputCount {
  uint64_t written = 0;
  uint64_t skipped = 0;  // lenient: payloads that did not deserialize
};

struct RunResult {
  std::string failure;   // empty: ran to the end (or stopped)
  bool damaged = false;  // the failure is damage of the recording (exit 3)
  std::map<uint16_t, InputCount> counts;
  std::map<std::string, RecordedOutputs> recorded;  // compared outputs, by topic
  std::set<uint64_t> triggered;                     // lockstep: seqs of the triggers written
  std::vector<int64_t> errors_ns;                   // timed: write - target
  std::vector<TimingRow> timing;                    // timed, if ReplayOptions::timing_rows
  uint64_t timeouts = 0;                            // lockstep: outputs that did not come
  static constexpr size_t kMaxTimeoutEvents = 5;
  std::vector<std::pair<std::string, uint64_t>> timeout_events;  // (input topic, seq), first 5
};

// Replays `reader` (opened, verified) as `plan` says, through `port`.
RunResult run_replay(mcap::McapReader& reader, const Plan& plan, const ReplayOptions& o,
                     Port& port);

// The timing error summary of a timed run [ms]; n = 0 if nothing was written.
// Percentiles by the project's one rule (common/stats, nearest rank).
struct TimingSummary {
  size_t n = 0;
  double p50_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;
};
TimingSummary summarize_timing(std::vector<int64_t> errors_ns);

// The key=value lines kite-replay prints on stdout for scripts and tests (docs/replay.md):
// timing_n, timing_p50_ms, timing_p99_ms, timing_max_ms (nothing if n = 0);
// output_<topic> per output topic (in the given order); lockstep_timeouts (lockstep only);
// compare_equal, compare_differ, compare_missing, compare_unmatched.
std::string timing_lines(const TimingSummary& t);
std::string output_lines(const std::vector<std::pair<std::string, size_t>>& received, bool lockstep,
                         uint64_t timeouts);
std::string compare_lines(const CompareResult& r);
// The --timing-csv text: header target_ns,actual_ns,written_ns,topic, one row per
// TimingRow (topic: the published name).
std::string timing_csv(const RunResult& r, const Plan& plan);

}  // namespace kite::replay
