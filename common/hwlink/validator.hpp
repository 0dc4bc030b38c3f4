// The receiving end of the hardware link: the stream synchroniser (StreamSync) and the
// validator that runs a datagram through decode() and then the synchroniser (Validator).
// Rules, bounds and their reasons: docs/hardware-link.md, "Resynchronisation".
//
// StreamSync follows one lineage of frames (a run of the sender: sequence +1 per frame,
// stamps increasing with the frame period). A frame is accepted at once when its step
// from the last accepted frame is within the bounds of LinkSettings:
//   sequence step     1 .. N_gap = ceil(max_gap_s / frame_period_s) frames (u32 serial
//                     arithmetic, so the wrap at 2^32 is a step of +1);
//   stamp step        > 0, >= (sequence step) x frame_period_s / 2, <= max_gap_s + tol;
//   receiver's clock  |stamp step - receiver time elapsed| <= tol = clock_tolerance_s.
// A frame outside them is rejected by reason and changes nothing of the lineage, so an
// isolated forged frame (a far jump of sequence or stamp, or an old frame replayed) cannot
// blind the stream: the next genuine frame is judged against the last genuine one.
// A rejected frame may start or extend a *candidate* lineage (a restarted sender, sequence
// back near 0). The candidate is adopted as the new epoch on its resync_frames-th
// consistent frame (same step rules between candidate frames), provided no frame of the
// current lineage was accepted meanwhile, and, while the current lineage is fresh (silent
// for at most max_gap_s and confirmed by at least resync_frames frames), only if every
// candidate frame agrees with the receiver's clock extrapolated from the current lineage:
// a restart with continuing stamps is adopted after resync_frames frames, a replayed old
// stream (stamps seconds behind) or a forged future lineage is not. After a silence longer
// than max_gap_s any consistent lineage is adopted after resync_frames frames (a sender
// whose clock restarted too); telling a replay from that needs authenticated frames.
//
// No clock of its own: the receiver's clock (monotonic, [ns]) is an input of accept().
// Deterministic, noexcept, no allocation.
#pragma once

#include "hwlink/frame.hpp"
#include "hwlink/link_settings.hpp"

#include <array>
#include <cstdint>

namespace kite::hwlink {

class StreamSync {
 public:
  explicit StreamSync(const LinkSettings& s = {});

  // Judges a decoded frame received at rx_ns. Returns kNone when accepted (then fills
  // s->lost_before and s->new_epoch), else the reason; a rejection leaves the lineage as it
  // was.
  Reject accept(std::uint64_t rx_ns, Sample* s) noexcept;

  bool locked() const { return locked_; }
  std::uint64_t lost() const { return lost_; }
  std::uint64_t epochs() const { return epochs_; }  // lineages adopted after the first lock
  // Longest receiver-clock interval between two consecutive accepted frames [ns]: how long
  // the stream was blind at worst (a stall of the receiver itself included).
  std::uint64_t longest_gap_ns() const { return longest_gap_ns_; }

 private:
  struct Point {
    std::uint32_t seq = 0;
    std::uint64_t stamp_ns = 0;
    std::uint64_t rx_ns = 0;
  };
  // kNone when `to` is an acceptable next frame after `from`; else the reason. *step: the
  // sequence step (serial arithmetic).
  Reject step(const Point& from, const Point& to, std::int32_t* seq_step) const noexcept;
  bool agrees_with_clock(const Point& from, const Point& to) const noexcept;
  void take(const Point& p, Sample* s, std::uint32_t lost, bool new_epoch) noexcept;

  std::uint32_t max_step_;
  std::uint64_t max_gap_ns_;
  std::uint64_t tol_ns_;
  std::uint64_t half_period_ns_;
  std::uint32_t resync_frames_;

  bool locked_ = false;
  Point last_;                        // last accepted frame of the current lineage
  std::uint64_t lineage_frames_ = 0;  // frames accepted in the current lineage
  bool have_candidate_ = false;
  Point candidate_;  // last frame of the candidate lineage
  std::uint32_t candidate_frames_ = 0;
  std::uint64_t lost_ = 0;
  std::uint64_t epochs_ = 0;
  std::uint64_t longest_gap_ns_ = 0;
};

// decode() then StreamSync, with every rejection counted by reason.
class Validator {
 public:
  explicit Validator(const RangeLimits& limits = {}, const LinkSettings& link = {})
      : limits_(limits), sync_(link) {}

  // Returns kNone and fills *out when the datagram is accepted; rx_ns: the receiver's
  // clock at reception [ns].
  Reject accept(const std::uint8_t* data, std::size_t size, std::uint64_t rx_ns,
                Sample* out) noexcept;
  // For an in-process link with no receiver clock of its own (kite-fly): the receiver's
  // clock is the frame's stamp, so the clock check cannot fail.
  Reject accept(const std::uint8_t* data, std::size_t size, Sample* out) noexcept;

  std::uint64_t rejected(Reject r) const { return counts_[static_cast<std::size_t>(r)]; }
  std::uint64_t rejected_total() const;
  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t lost() const { return sync_.lost(); }
  const StreamSync& sync() const { return sync_; }

 private:
  RangeLimits limits_;
  StreamSync sync_;
  std::uint64_t accepted_ = 0;
  std::array<std::uint64_t, kRejectCount> counts_{};
};

}  // namespace kite::hwlink
