// Faults of the hardware link, injected by the sender (kite_sim) so that the receiver's
// validation and resynchronisation can be tested end to end (docs/hardware-link.md,
// "Fault injection"). Pure: the tick number is the only notion of time; no allocation after
// construction.
//
// Two kinds:
// - the corrupt-frame burst (`--inject-faults-at S`): from sim time S one corrupt frame
//   every 100 ms, each kind exactly once besides the good frames: bad CRC, truncated (20
//   bytes), NaN line length, elevation out of range (3 rad), a duplicated frame, a
//   reordered pair;
// - link faults (`--link-fault KIND@T`, up to kMaxLinkFaults):
//     forged_future  one extra frame before the good one: sequence +1000, stamp +1000 s,
//                    correct CRC (an isolated forged frame);
//     forged_old     the same with sequence -1000, stamp -1000 s;
//     restart        the sender restarts: from T the sequence starts again at 0, the stamps
//                    continue (the sensor clock keeps running);
//     replay         for 1 s from T, besides every good frame, the frame sent
//                    kReplayAgeTicks earlier (a recorded older stream injected again);
//                    T must be >= kReplayAgeTicks periods.
#pragma once

#include "hwlink/frame.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace kite::hwlink {

enum class LinkFault : std::uint8_t { kNone = 0, kForgedFuture, kForgedOld, kRestart, kReplay };
const char* to_string(LinkFault f);

struct LinkFaultSpec {
  LinkFault kind = LinkFault::kNone;
  double at_s = 0.0;  // [s] sim time
};

// Parses "KIND@T" (e.g. "restart@12.5"); T in [0, 1e6] s, a replay at T >= its age.
// Returns false with *error naming the culprit and the allowed values.
bool parse_link_fault(const std::string& text, double ts_s, LinkFaultSpec* out, std::string* error);

struct Datagram {
  Bytes bytes{};
  std::size_t size = 0;
};

class FaultInjector {
 public:
  static constexpr std::size_t kMaxOut = 4;
  static constexpr std::size_t kMaxLinkFaults = 8;
  static constexpr std::int64_t kReplayAgeTicks = 400;  // 4 s at 100 Hz
  static constexpr std::int64_t kReplayTicks = 100;     // 1 s of replayed frames

  // What one tick sends: out[0..n) in order, and what was injected (nullptr: nothing).
  struct Tick {
    std::array<Datagram, kMaxOut> out{};
    std::size_t n = 0;
    const char* what = nullptr;
    std::uint32_t seq = 0;  // sequence number the note refers to
  };

  // ts_s: frame period; burst_at_s < 0: no corrupt-frame burst.
  FaultInjector(double ts_s, double burst_at_s);
  // False when kMaxLinkFaults are already set.
  bool add(const LinkFaultSpec& f);

  // The datagrams of tick `tick` (sim time tick x ts_s) whose good frame is `good`.
  // Call once per tick, ticks increasing.
  const Tick& apply(std::int64_t tick, const Frame& good);

 private:
  void push(const Bytes& b, std::size_t size = kFrameSize);
  std::int64_t tick_of(double t_s) const;

  double ts_;
  double burst_at_s_;
  std::array<LinkFaultSpec, kMaxLinkFaults> faults_{};
  std::size_t n_faults_ = 0;
  Tick tick_;
  bool held_ = false;
  Bytes held_frame_{};
  std::uint32_t seq_offset_ = 0;  // subtracted from the sequence after a restart
  // Ring of the frames sent, for the replay (kReplayAgeTicks + 1 deep).
  std::array<Bytes, kReplayAgeTicks + 1> history_{};
  std::int64_t history_n_ = 0;
};

}  // namespace kite::hwlink
