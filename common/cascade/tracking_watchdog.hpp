// Tracking-loop watchdog (service `tracking_loop`): decides, at every wake-up of the shell,
// whether TrackingCore steps now and on which clock. Pure and deterministic: the shell
// passes what arrived (stamps) and the monotonic time it measured since its previous
// wake-up, as numbers; no clock and no DDS in here.
//
// Clocks, in order of preference:
//  1. a new kite/state sample: step on its stamp (the critical path, 100 Hz);
//  2. the state silent for a deadline (deadline_s of wall time since the last state), while
//     kite/measurement still arrives (the estimator stalled or dead): step on each new
//     measurement stamp;
//  3. nothing arrives at all (sensor_acquisition stalled or dead, the plant not reporting):
//     a synthetic stamp, the last step's stamp + Ts, once per Ts of wall time.
// So TrackingCore keeps stepping every Ts and bridges the missing state by prediction
// (its ladder); nothing here decides a mode.
// When no measurement came since the last state (the whole host may have stalled, the
// frame may still be on its way through the lower-priority plant and chain), one period
// more of grace before the silence counts.
// Stall compensation: a wake-up later than wait + Ts (the shell itself was held off the
// CPU: a stall of the machine, during which the chain upstream could not run either) does
// not count as silence; after the stall the chain gets its deadline to deliver.
// Stamp gate (input trust, issue 13): a stamp beyond the horizon (the last step's stamp plus
// the wall time since, or the latest measurement stamp, whichever is later, plus
// stamp_future_s) is rejected as `future`; a stamp not newer than the stream's last one as
// `old` (duplicate, reordered). Rejected stamps do not move the clock, so the next good
// sample is taken at once. stamp_resync_samples consecutive rejected samples of one
// direction that agree with each other (each newer than the previous by at most
// stamp_future_s) are a real jump (a sender restart, a simulator faster than real time
// after a gap) and re-anchor the stream (counted in `resyncs`).
// Allocation-free, noexcept.
#pragma once

#include "cascade/cascade_settings.hpp"
#include "cascade/tracking_core.hpp"

#include <cstdint>
#include <string>

namespace kite::cascade {

struct WatchdogSettings {
  std::uint64_t ts_ns = 10000000;        // [ns] control period Ts
  std::uint64_t deadline_ns = 15000000;  // [ns] the kite/state deadline (effective)
  std::uint64_t future_ns = 500000000;   // [ns] CascadeSettings::stamp_future_s
  int resync_samples = 5;                // [-] CascadeSettings::stamp_resync_samples
};

// From the cascade settings and the effective DDS deadline [s].
WatchdogSettings watchdog_settings(const CascadeSettings& cascade, double deadline_s);

// One stream's stamp gate (see the header comment).
class StampGate {
 public:
  enum class Verdict : std::uint8_t { kAccept, kFuture, kOld, kResync };
  // `horizon_ns`: the latest stamp acceptable now.
  Verdict judge(std::uint64_t stamp_ns, std::uint64_t horizon_ns, std::uint64_t future_ns,
                int resync_samples) noexcept;
  bool any() const noexcept { return any_; }
  std::uint64_t last() const noexcept { return last_; }

 private:
  bool any_ = false;
  std::uint64_t last_ = 0;
  int run_ = 0;      // consecutive rejected samples of one direction that agree
  int run_dir_ = 0;  // +1 future, -1 old
  std::uint64_t run_last_ = 0;
};

struct WatchdogCounters {
  std::uint64_t state_future = 0;       // kite/state stamps rejected: beyond the horizon
  std::uint64_t state_old = 0;          // kite/state stamps rejected: not newer (dup, reordered)
  std::uint64_t meas_future = 0;        // kite/measurement stamps rejected: beyond the horizon
  std::uint64_t meas_old = 0;           // kite/measurement stamps rejected: not newer
  std::uint64_t resyncs = 0;            // streams re-anchored after a consistent jump
  std::uint64_t measurement_steps = 0;  // steps on the measurement clock (state silent)
  std::uint64_t synthetic_steps = 0;    // steps on the synthetic clock (nothing arrives)
  std::uint64_t stalls = 0;             // wake-ups late by more than Ts (machine stalls)
};

class TrackingWatchdog {
 public:
  explicit TrackingWatchdog(const WatchdogSettings& s) : s_(s) {}

  struct Input {
    std::uint64_t elapsed_ns = 0;  // [ns] monotonic time since the previous update
    std::uint64_t wait_ns = 0;     // [ns] the longest the shell waits between updates
    bool state = false;            // a new kite/state sample arrived
    std::uint64_t state_stamp_ns = 0;
    bool meas = false;  // a new kite/measurement sample arrived
    std::uint64_t meas_stamp_ns = 0;
  };
  enum class Step : std::uint8_t { kNone, kOnState, kOnMeasurement, kSynthetic };
  struct Decision {
    Step step = Step::kNone;
    std::uint64_t now_ns = 0;     // the stamp to step the core on
    bool state_accepted = false;  // the new state passed the gate (hand it to the core)
  };

  Decision update(const Input& in) noexcept;

  const WatchdogCounters& counters() const noexcept { return counters_; }
  bool silent() const noexcept { return silent_; }  // the state silent (steps on 2. or 3.)

 private:
  Decision step_at(Step how, std::uint64_t now_ns, bool state_accepted) noexcept;

  WatchdogSettings s_;
  WatchdogCounters counters_;
  StampGate state_gate_;
  StampGate meas_gate_;
  bool stepped_ = false;             // any step yet
  std::uint64_t clock_ns_ = 0;       // stamp of the last step
  std::uint64_t since_step_ns_ = 0;  // [ns] wall time since the last step (uncompensated)
  std::uint64_t silence_ns_ = 0;     // [ns] wall time since the last state, stalls excluded
  std::uint64_t since_meas_ns_ = 0;  // [ns] wall time since the last accepted measurement
  bool meas_since_state_ = false;    // a measurement newer than the last state arrived
  bool silent_ = false;
};

// The counters of both cores as "name value ..." (system/health text, logs). Allocates: call
// it when a report is due, not every cycle.
std::string counters_text(const TrackingCounters& core, const WatchdogCounters& watchdog);

}  // namespace kite::cascade
