// Rate-limited reporting of repeated events (rejected frames, rejected inputs): at most one
// line per reason per interval, carrying the count since the previous line of that reason,
// so that a flood of bad input costs a few lines a second instead of one line per event.
// The first event of a reason after a quiet interval is reported at the next flush().
// No clock of its own (now_ns is an input), no allocation, no I/O: the caller's emit
// callback writes the line (spdlog in the services).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace kite::service {

template <std::size_t N>
class RateLimitedCounts {
 public:
  explicit RateLimitedCounts(std::uint64_t interval_ns) : interval_ns_(interval_ns) {}

  // One event of `reason` (< N; others are ignored).
  void note(std::size_t reason) {
    if (reason >= N) return;
    ++pending_[reason];
    ++total_[reason];
  }

  // Calls emit(reason, count_since_last_line, total, span_ns) for every reason with pending
  // events whose last line is at least one interval old (or that never had one); span_ns
  // is the time since that last line (0 for the first line of a reason).
  template <class Emit>
  void flush(std::uint64_t now_ns, Emit&& emit) {
    for (std::size_t i = 0; i < N; ++i) {
      if (pending_[i] == 0) continue;
      const bool first = !emitted_[i];
      if (!first && now_ns - last_line_ns_[i] < interval_ns_) continue;
      emit(i, pending_[i], total_[i], first ? std::uint64_t{0} : now_ns - last_line_ns_[i]);
      pending_[i] = 0;
      last_line_ns_[i] = now_ns;
      emitted_[i] = true;
    }
  }

  std::uint64_t total(std::size_t reason) const { return reason < N ? total_[reason] : 0; }
  std::uint64_t pending(std::size_t reason) const { return reason < N ? pending_[reason] : 0; }

 private:
  std::uint64_t interval_ns_;
  std::array<std::uint64_t, N> pending_{};
  std::array<std::uint64_t, N> total_{};
  std::array<std::uint64_t, N> last_line_ns_{};
  std::array<bool, N> emitted_{};
};

}  // namespace kite::service
