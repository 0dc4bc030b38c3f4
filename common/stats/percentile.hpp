#pragma once
// The project's one percentile rule (issue 17): every p50/p99/p99.9/max figure that a
// service, a tool, a test or a benchmark reports is the NEAREST-RANK percentile,
//
//   P_p(x_1 <= ... <= x_n) = x_k,  k = ceil(p n)  (1-based), clamped to 1 <= k <= n,
//
// so P_p is always one of the samples, P_1 is the maximum, P_0 (and any p <= 0 or NaN) the
// minimum; the empty set has no percentile (callers choose what to report, usually 0).
// The Python twin is common/stats/percentile.py (same arithmetic, checked against this one
// on the same data by stats_test).
#include <algorithm>
#include <cstddef>
#include <iterator>
#include <vector>

namespace kite::stats {

// 0-based index of the p-percentile among n >= 1 sorted samples (0 when n == 0).
constexpr std::size_t percentile_index(std::size_t n, double p) noexcept {
  if (n == 0 || !(p > 0.0)) return 0;
  if (p >= 1.0) return n - 1;
  const double x = p * static_cast<double>(n);  // in (0, n)
  auto k = static_cast<std::size_t>(x);         // floor
  if (static_cast<double>(k) < x) ++k;          // ceil: the 1-based rank
  return k == 0 ? 0 : std::min(k, n) - 1;
}

// The p-percentile of [first, last) (random-access, partially reordered in place: no
// allocation, usable on a fixed buffer). Precondition: first != last.
template <class It>
auto percentile_in_place(It first, It last, double p) {
  const auto n = static_cast<std::size_t>(std::distance(first, last));
  const auto k = first + static_cast<std::ptrdiff_t>(percentile_index(n, p));
  std::nth_element(first, k, last);
  return *k;
}

// The p-percentile of v (a copy); `empty` when v is empty.
template <class T>
T percentile(std::vector<T> v, double p, T empty = T{}) {
  if (v.empty()) return empty;
  return percentile_in_place(v.begin(), v.end(), p);
}

// The p-percentile of an already sorted vector (ascending); `empty` when it is empty.
template <class T>
T percentile_of_sorted(const std::vector<T>& sorted, double p, T empty = T{}) {
  if (sorted.empty()) return empty;
  return sorted[percentile_index(sorted.size(), p)];
}

}  // namespace kite::stats
