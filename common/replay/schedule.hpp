// The replay window and schedule of kite-replay (docs/replay.md), without DDS or clock:
//
//   origin = first message + --start, end = first message + --end (or none);
//   a message of a replayed topic with log time in [origin, end] is replayed; one before
//   origin is dropped, except that the latest sample of each config topic before origin
//   is published at t0 (so that the service under test has its parameters); one after end
//   is dropped. Messages of the --compare'd output topics are recorded outputs.
//   Timed mode writes message i at t0 + (log_time_i - origin) / rate (an absolute
//   schedule: no drift).
#pragma once

#include <cstdint>

namespace kite::replay {

struct Window {
  uint64_t origin = 0;        // [ns] log time replayed at t0
  uint64_t end = UINT64_MAX;  // [ns] last log time replayed
};

// `start_s` >= 0 [s] and `end_s` [s] (< 0: to the end) after `file_start_ns`.
Window replay_window(uint64_t file_start_ns, double start_s, double end_s);

enum class Role {
  kRecordedOutput,  // a message of an output topic: what --compare compares against
  kConfigAtStart,   // a config sample before origin: the latest per topic goes out at t0
  kDropped,         // before origin (not config) or after end
  kReplay,          // written at its scheduled time (timed) or in turn (lockstep)
};

// What the replay does with a message of log time `log_time`: `input` if its topic is
// replayed, `config` if it is a config topic (reliable, transient-local).
Role classify(uint64_t log_time, bool input, bool config, const Window& w);

// [ns] CLOCK_MONOTONIC target of a message of log time `log_time` >= w.origin, timed mode.
uint64_t schedule_target(uint64_t t0, uint64_t log_time, const Window& w, double rate);

}  // namespace kite::replay
