#include "cascade/tracking_watchdog.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kite::cascade {
namespace {

std::uint64_t to_ns(double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); }

}  // namespace

WatchdogSettings watchdog_settings(const CascadeSettings& cascade, double deadline_s) {
  WatchdogSettings w;
  w.ts_ns = to_ns(cascade.ts);
  w.deadline_ns = to_ns(deadline_s);
  w.future_ns = to_ns(cascade.stamp_future_s);
  w.resync_samples = cascade.stamp_resync_samples;
  return w;
}

StampGate::Verdict StampGate::judge(std::uint64_t stamp_ns, std::uint64_t horizon_ns,
                                    std::uint64_t future_ns, int resync_samples) noexcept {
  int dir = 0;
  if (any_ && stamp_ns > horizon_ns) dir = +1;
  if (any_ && stamp_ns <= last_) dir = -1;
  if (dir == 0) {
    any_ = true;
    last_ = stamp_ns;
    run_ = 0;
    return Verdict::kAccept;
  }
  const bool agrees =
      run_ > 0 && run_dir_ == dir && stamp_ns > run_last_ && stamp_ns - run_last_ <= future_ns;
  run_ = agrees ? run_ + 1 : 1;
  run_dir_ = dir;
  run_last_ = stamp_ns;
  if (run_ >= resync_samples) {
    last_ = stamp_ns;
    run_ = 0;
    return Verdict::kResync;
  }
  return dir > 0 ? Verdict::kFuture : Verdict::kOld;
}

TrackingWatchdog::Decision TrackingWatchdog::step_at(Step how, std::uint64_t now_ns,
                                                     bool state_accepted) noexcept {
  stepped_ = true;
  clock_ns_ = now_ns;
  if (how == Step::kSynthetic) {
    // Keep the remainder so that the synthetic clock keeps pace with the wall clock although
    // the shell wakes up on its own grid (at most one period of catching up).
    since_step_ns_ = std::min(since_step_ns_ - s_.ts_ns, s_.ts_ns);
    ++counters_.synthetic_steps;
  } else {
    since_step_ns_ = 0;
    if (how == Step::kOnMeasurement) ++counters_.measurement_steps;
  }
  return Decision{how, now_ns, state_accepted};
}

TrackingWatchdog::Decision TrackingWatchdog::update(const Input& in) noexcept {
  // A wake-up later than the longest wait + Ts: the shell was held off the CPU (the machine
  // stalled); that time is not silence of the chain.
  const bool stalled = in.elapsed_ns > in.wait_ns + s_.ts_ns;
  if (stalled) ++counters_.stalls;
  const std::uint64_t counted = stalled ? in.wait_ns : in.elapsed_ns;
  since_step_ns_ += in.elapsed_ns;
  silence_ns_ += counted;
  since_meas_ns_ += counted;

  // The latest stamp acceptable now.
  std::uint64_t horizon = std::numeric_limits<std::uint64_t>::max();
  if (stepped_ || meas_gate_.any()) {
    std::uint64_t base = stepped_ ? clock_ns_ + since_step_ns_ : 0;
    if (meas_gate_.any()) base = std::max(base, meas_gate_.last());
    horizon = base + s_.future_ns;
  }

  bool meas_ok = false;
  if (in.meas) {
    const auto v = meas_gate_.judge(in.meas_stamp_ns, horizon, s_.future_ns, s_.resync_samples);
    if (v == StampGate::Verdict::kFuture) ++counters_.meas_future;
    if (v == StampGate::Verdict::kOld) ++counters_.meas_old;
    if (v == StampGate::Verdict::kResync) ++counters_.resyncs;
    meas_ok = v == StampGate::Verdict::kAccept || v == StampGate::Verdict::kResync;
    if (meas_ok) {
      since_meas_ns_ = 0;
      if (!state_gate_.any() || in.meas_stamp_ns > state_gate_.last()) meas_since_state_ = true;
      // A re-anchored measurement stream may go back: the clock follows it.
      if (v == StampGate::Verdict::kResync && in.meas_stamp_ns < clock_ns_) stepped_ = false;
    }
  }

  if (in.state) {
    const std::uint64_t h = meas_ok ? std::max(horizon, in.meas_stamp_ns + s_.future_ns) : horizon;
    const auto v = state_gate_.judge(in.state_stamp_ns, h, s_.future_ns, s_.resync_samples);
    if (v == StampGate::Verdict::kFuture) ++counters_.state_future;
    if (v == StampGate::Verdict::kOld) ++counters_.state_old;
    if (v == StampGate::Verdict::kResync) ++counters_.resyncs;
    if (v == StampGate::Verdict::kAccept || v == StampGate::Verdict::kResync) {
      silence_ns_ = 0;
      meas_since_state_ = false;
      silent_ = false;
      if (!stepped_ || in.state_stamp_ns > clock_ns_ || v == StampGate::Verdict::kResync) {
        return step_at(Step::kOnState, in.state_stamp_ns, true);
      }
      // The state of a cycle already served on the measurement clock (it came late): no
      // second step for that stamp; the core takes it at the next step.
      return Decision{Step::kNone, 0, true};
    }
  }

  if (!state_gate_.any() && !meas_gate_.any()) return {};  // nothing flies yet
  const std::uint64_t grace = meas_since_state_ || !state_gate_.any() ? 0 : s_.ts_ns;
  silent_ = silence_ns_ >= s_.deadline_ns + grace;
  if (!silent_) return {};
  // 2. The measurement clock: the latest measurement, when it is newer than the last step
  // (it may have come in an earlier wake-up, before the silence was detected).
  if (meas_gate_.any() && (!stepped_ || meas_gate_.last() > clock_ns_)) {
    return step_at(Step::kOnMeasurement, meas_gate_.last(), false);
  }
  // 3. The synthetic clock: nothing at all for two periods (else wait for the measurement).
  if (stepped_ && since_step_ns_ >= s_.ts_ns && since_meas_ns_ >= 2 * s_.ts_ns) {
    return step_at(Step::kSynthetic, clock_ns_ + s_.ts_ns, false);
  }
  return {};
}

std::string counters_text(const TrackingCounters& k, const WatchdogCounters& w) {
  std::string t;
  auto add = [&t](const char* name, std::uint64_t v) {
    if (!t.empty()) t += ' ';
    t += name;
    t += ' ';
    t += std::to_string(v);
  };
  add("bridged", k.bridged);
  add("predicted_fallback", k.predicted_fallback);
  add("fault", k.fault);
  add("resumed", k.resumed);
  add("state_nonfinite", k.state_nonfinite);
  add("state_range", k.state_range);
  add("state_future", k.state_future + w.state_future);
  add("state_old", w.state_old);
  add("command_invalid", k.command_invalid);
  add("command_nonfinite", k.command_nonfinite);
  add("command_future", k.command_future);
  add("meas_future", w.meas_future);
  add("meas_old", w.meas_old);
  add("resyncs", w.resyncs);
  add("clock_measurement", w.measurement_steps);
  add("clock_synthetic", w.synthetic_steps);
  add("stalls", w.stalls);
  return t;
}

}  // namespace kite::cascade
