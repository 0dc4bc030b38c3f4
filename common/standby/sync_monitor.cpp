#include "standby/sync_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace kite::standby {

double SyncMonitor::difference(const double* a, const double* b, std::size_t n) noexcept {
  double d = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool na = std::isnan(a[i]), nb = std::isnan(b[i]);
    if (na || nb) {
      if (na != nb) return std::numeric_limits<double>::infinity();
      continue;
    }
    const double e = std::fabs(a[i] - b[i]);
    // inf - inf is NaN: equal infinities differ by 0, others by inf.
    d = std::max(d, std::isnan(e) ? 0.0 : e);
  }
  return d;
}

bool SyncMonitor::within(const SyncRule& rule, const double* a, const double* b,
                         std::size_t n) noexcept {
  if (rule.tolerance == 0.0) return std::memcmp(a, b, n * sizeof(double)) == 0;
  return difference(a, b, n) <= rule.tolerance;
}

void SyncMonitor::own(std::uint64_t seq, const double* v, std::size_t n) noexcept {
  Entry& e = ring_[head_];
  head_ = (head_ + 1) % kDepth;
  e.seq = seq;
  e.used = true;
  e.n = std::min(n, kMaxValues);
  std::copy(v, v + e.n, e.v.begin());
}

void SyncMonitor::mismatch() noexcept {
  st_.sync_cycles = 0;
  st_.in_sync = false;
}

void SyncMonitor::observed(std::uint64_t seq, const double* v, std::size_t n,
                           bool from_self) noexcept {
  if (from_self) {
    // The owner: its readers take its own samples; nothing to compare.
    st_.role = Role::kOwner;
    st_.in_sync = true;
    unmatched_run_ = 0;
    return;
  }
  if (st_.role != Role::kStandby) {
    // Just became a standby (or started as one): compare from here on.
    st_.role = Role::kStandby;
    mismatch();
  }
  // Newest first: the owner's sample is usually the one computed last.
  const std::size_t m = std::min(n, kMaxValues);
  for (std::size_t k = 0; k < kDepth; ++k) {
    const Entry& e = ring_[(head_ + kDepth - 1 - k) % kDepth];
    if (!e.used || e.seq != seq) continue;
    unmatched_run_ = 0;
    ++st_.compared;
    const std::size_t c = std::min(m, e.n);
    const double d = difference(e.v.data(), v, c);
    window_max_ = std::max(window_max_, d);
    if (c == m && within(rule_, e.v.data(), v, c)) {
      ++st_.sync_cycles;
      st_.in_sync = st_.sync_cycles >= rule_.min_cycles;
    } else {
      mismatch();
    }
    return;
  }
  ++st_.unmatched;
  if (++unmatched_run_ >= kMaxUnmatched) mismatch();
}

SyncStatus SyncMonitor::take_status() noexcept {
  st_.max_diff = window_max_;
  window_max_ = 0.0;
  return st_;
}

}  // namespace kite::standby
