// Settings of the hardware-link receiver (docs/hardware-link.md, "Resynchronisation"):
// the bounds of the stream synchroniser (StreamSync) and the rate of the rejection log.
// Each key, its unit, range and default is declared once, here: for_each_setting() hands
// them to the config binder (section `acquisition` of config/default.yaml) and validate()
// checks the same ranges, so the two cannot drift apart.
#pragma once

#include <cstdint>
#include <string>

namespace kite::hwlink {

struct LinkSettings {
  // [s] nominal period of the sender's frames. Not a key of its own: timing.ts_s.
  double frame_period_s = 0.01;
  // [s] the longest outage bridged without a resynchronisation: a forward jump of the
  // sequence by at most max_gap_s / frame_period_s frames and of the stamp by at most
  // max_gap_s (+ clock_tolerance_s) is accepted at once, as frames lost or a stalled sender.
  double max_gap_s = 3.0;
  // [s] how far a frame's stamp step may disagree with the receiver's clock (the time that
  // elapsed at the receiver since the frame it is compared with), either way: covers
  // delivery and scheduling jitter (stalls of up to ~40 ms on these VMs), not a forged or
  // replayed stamp.
  double clock_tolerance_s = 0.25;
  // [frames] consistent frames of a new lineage (a restarted sender) before it is adopted,
  // while the current lineage is silent.
  int resync_frames = 5;
  // [s] rejected frames are logged at most once per reason per interval, with counts.
  double log_interval_s = 1.0;

  // Empty when valid, else "<key> = <value>: must be ..." (keys relative to the section).
  std::string validate() const;

  std::uint32_t max_step_frames() const;  // the sequence bound derived from max_gap_s
};

// One declared key: name, unit and closed range [min, max].
struct SettingSpec {
  const char* key;
  const char* unit;
  double min;
  double max;
};

// Calls f(spec, field) for every configurable field (double or int), frame_period_s excluded.
template <class Settings, class F>
void for_each_setting(Settings& s, F&& f) {
  f(SettingSpec{"max_gap_s", "s", 0.05, 60.0}, s.max_gap_s);
  f(SettingSpec{"clock_tolerance_s", "s", 0.005, 10.0}, s.clock_tolerance_s);
  f(SettingSpec{"resync_frames", "frames", 2, 100}, s.resync_frames);
  f(SettingSpec{"log_interval_s", "s", 0.1, 3600.0}, s.log_interval_s);
}

}  // namespace kite::hwlink
