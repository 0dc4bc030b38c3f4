// Input guard of a core: the stamp and sequence-number trust rule of one input stream
// (DESIGN rule 8, docs/services.md "Input guard"). One object per input stream of a core.
//
// check(stamp, seq, rx) decides on one sample, before the core looks at its fields:
//  - kAccept: the sample continues the stream. The stream reference (last accepted stamp,
//    sequence number, receive time) moves to it.
//  - kFuture: the stamp leads the stream by more than it can: more than
//        max_lead_s + max_rate x (rx - rx_last)      when the receive time is known (rx > 0),
//        max_jump_s                                  otherwise (replay, in-process runs);
//    the receive time rx [ns] is the receiver's monotonic clock, an input like any other
//    (the core itself never reads a clock). max_rate allows simulation or replay faster than
//    real time.
//  - kStale: the stamp is not after the last accepted one (duplicate, reordered, old).
//  - kSeqJump: the sequence number jumps forward further than the stamp allows: by more than
//    max_seq_jump, or by more than 1 + max_seq_rate x (stamp lead) (every header of the
//    cascade carries the measurement's sequence number, which advances at 100 Hz). A sequence
//    number that goes back while the stamp advances is a restarted publisher counter (the
//    stamp is the stream's clock): accepted.
//  - kNewEpoch: the sender restarted or its clock jumped: rejected samples that continue each
//    other (each one a kAccept to the previous one by the rules above) for at least
//    epoch_samples samples spanning at least epoch_span_s of stamps are taken as the new
//    stream; the sample is accepted and the core must restart its state. An accepted sample
//    of the old stream breaks the run, so forged samples mixed into a live stream never form
//    an epoch, and a burst shorter than epoch_span_s never does.
// Rejected samples never move the reference: when the bad samples stop, the next good sample
// of the stream is accepted at once. The core adds its own field checks (count_non_finite,
// count_out_of_range) after kAccept / kNewEpoch, from the ranges its settings declare; a
// sample that fails them should be passed to reject_last() so that it does not count as the
// stream's reference.
// Pure, allocation-free, noexcept; deterministic for given inputs.
#pragma once

#include <cstdint>
#include <string>

namespace kite::guard {

enum class Verdict : std::uint8_t { kAccept, kNewEpoch, kFuture, kStale, kSeqJump };

// Reasons a sample is rejected, in the order of RejectCounts.
enum class Reason : std::uint8_t {
  kFuture,      // stamp ahead of the stream or of the receiver's clock
  kStale,       // stamp not after the last accepted one
  kSeqJump,     // sequence number jumping further forward than its stamp allows
  kNonFinite,   // a field NaN or infinite (core check)
  kOutOfRange,  // a field outside its declared range (core check)
  kCount
};

const char* to_string(Reason r);
bool accepted(Verdict v);

struct GuardSettings {
  double max_lead_s = 0.5;               // [s] lead allowed beyond the receiver's elapsed time
  double max_rate = 20.0;                // [-] fastest stamp rate vs the receiver's clock
  double max_jump_s = 30.0;              // [s] largest forward stamp jump without receive times
  std::uint64_t max_seq_jump = 1000000;  // [-] largest sequence increment of one sample
  double max_seq_rate = 1000.0;          // [1/s] largest sequence rate over a stamp lead (0: off)
  int epoch_samples = 5;                 // [-] consistent samples that make a new epoch
  double epoch_span_s = 0.5;             // [s] ... spanning at least this much of their stamps

  // Empty when fine, otherwise names the field and its allowed range.
  std::string validate() const;
};

struct RejectCounts {
  std::uint64_t by_reason[static_cast<int>(Reason::kCount)] = {};
  std::uint64_t epochs = 0;  // new epochs accepted (sender restarts)
  std::uint64_t total() const noexcept;
  std::uint64_t operator[](Reason r) const noexcept { return by_reason[static_cast<int>(r)]; }
  RejectCounts& operator+=(const RejectCounts& o) noexcept;
};

// "future=0 stale=2 seq_jump=0 non_finite=1 out_of_range=0 epochs=0" into buf (for the
// system/health text); returns the length written (truncated to size - 1).
int format(const RejectCounts& c, char* buf, int size) noexcept;

class InputGuard {
 public:
  explicit InputGuard(const GuardSettings& s = {}) : s_(s) {}

  // rx_ns: receive time [ns] on the receiver's monotonic clock, 0 when unknown.
  Verdict check(std::uint64_t stamp_ns, std::uint64_t seq, std::uint64_t rx_ns = 0) noexcept;

  // The last checked sample failed a field check of the core: counted, and the reference
  // goes back to where it was before it.
  void reject_last(Reason r) noexcept;
  // Counts a sample rejected by a field check that did not pass check() first.
  void count(Reason r) noexcept { ++counts_.by_reason[static_cast<int>(r)]; }

  // Forget the stream (next sample accepted as the first), keep the counts.
  void reset() noexcept;

  const RejectCounts& counts() const noexcept { return counts_; }
  bool started() const noexcept { return have_; }
  std::uint64_t last_stamp_ns() const noexcept { return ref_.stamp_ns; }
  const GuardSettings& settings() const noexcept { return s_; }

  // format(counts(), buf, size).
  int format(char* buf, int size) const noexcept { return guard::format(counts_, buf, size); }

 private:
  struct Ref {
    std::uint64_t stamp_ns = 0, seq = 0, rx_ns = 0;
  };
  // Whether (stamp, seq, rx) may follow `from`; the reason when not.
  bool follows(const Ref& from, std::uint64_t stamp_ns, std::uint64_t seq, std::uint64_t rx_ns,
               Verdict* why) const noexcept;

  GuardSettings s_;
  bool have_ = false;
  Ref ref_, prev_ref_;
  bool prev_have_ = false;
  // The run of rejected samples that continue each other (a candidate epoch).
  bool have_cand_ = false;
  Ref cand_first_, cand_last_;
  int cand_n_ = 0;
  RejectCounts counts_;
};

}  // namespace kite::guard
