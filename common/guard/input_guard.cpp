#include "guard/input_guard.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace kite::guard {

const char* to_string(Reason r) {
  switch (r) {
    case Reason::kFuture:
      return "future";
    case Reason::kStale:
      return "stale";
    case Reason::kSeqJump:
      return "seq_jump";
    case Reason::kNonFinite:
      return "non_finite";
    case Reason::kOutOfRange:
      return "out_of_range";
    case Reason::kCount:
      break;
  }
  return "unknown";
}

bool accepted(Verdict v) { return v == Verdict::kAccept || v == Verdict::kNewEpoch; }

std::string GuardSettings::validate() const {
  std::ostringstream e;
  if (!(std::isfinite(max_lead_s) && max_lead_s > 0.0 && max_lead_s <= 3600.0)) {
    e << "max_lead_s must be in (0, 3600] s (got " << max_lead_s << "); ";
  }
  if (!(std::isfinite(max_rate) && max_rate >= 1.0 && max_rate <= 1000.0)) {
    e << "max_rate must be in [1, 1000] (got " << max_rate << "); ";
  }
  if (!(std::isfinite(max_jump_s) && max_jump_s > 0.0 && max_jump_s <= 1e6)) {
    e << "max_jump_s must be in (0, 1e6] s (got " << max_jump_s << "); ";
  }
  if (max_seq_jump < 1) e << "max_seq_jump must be >= 1; ";
  if (!(std::isfinite(max_seq_rate) && max_seq_rate >= 0.0)) {
    e << "max_seq_rate must be >= 0 (0 disables) (got " << max_seq_rate << "); ";
  }
  if (epoch_samples < 2 || epoch_samples > 10000) {
    e << "epoch_samples must be in [2, 10000] (got " << epoch_samples << "); ";
  }
  if (!(std::isfinite(epoch_span_s) && epoch_span_s >= 0.0 && epoch_span_s <= 3600.0)) {
    e << "epoch_span_s must be in [0, 3600] s (got " << epoch_span_s << "); ";
  }
  return e.str();
}

std::uint64_t RejectCounts::total() const noexcept {
  std::uint64_t t = 0;
  for (auto n : by_reason) t += n;
  return t;
}

bool InputGuard::follows(const Ref& from, std::uint64_t stamp_ns, std::uint64_t seq,
                         std::uint64_t rx_ns, Verdict* why) const noexcept {
  if (stamp_ns <= from.stamp_ns) {
    *why = Verdict::kStale;
    return false;
  }
  const double lead = static_cast<double>(stamp_ns - from.stamp_ns) * 1e-9;
  double allowed = s_.max_jump_s;
  if (rx_ns > 0 && from.rx_ns > 0) {
    const double elapsed =
        rx_ns > from.rx_ns ? static_cast<double>(rx_ns - from.rx_ns) * 1e-9 : 0.0;
    allowed = s_.max_lead_s + s_.max_rate * elapsed;
  }
  if (!(lead <= allowed)) {
    *why = Verdict::kFuture;
    return false;
  }
  if (seq > from.seq) {
    const std::uint64_t jump = seq - from.seq;
    const bool too_fast =
        s_.max_seq_rate > 0.0 && static_cast<double>(jump) > 1.0 + s_.max_seq_rate * lead;
    if (jump > s_.max_seq_jump || too_fast) {
      *why = Verdict::kSeqJump;
      return false;
    }
  }
  *why = Verdict::kAccept;
  return true;
}

Verdict InputGuard::check(std::uint64_t stamp_ns, std::uint64_t seq, std::uint64_t rx_ns) noexcept {
  prev_ref_ = ref_;
  prev_have_ = have_;
  const Ref now{stamp_ns, seq, rx_ns};
  if (!have_) {
    have_ = true;
    ref_ = now;
    have_cand_ = false;
    return Verdict::kAccept;
  }
  Verdict v = Verdict::kAccept;
  if (follows(ref_, stamp_ns, seq, rx_ns, &v)) {
    ref_ = now;
    have_cand_ = false;  // the live stream goes on: no epoch candidate survives it
    return Verdict::kAccept;
  }
  // Rejected: does it continue the candidate run of rejected samples?
  Verdict dummy = Verdict::kAccept;
  if (have_cand_ && follows(cand_last_, stamp_ns, seq, rx_ns, &dummy)) {
    cand_last_ = now;
    ++cand_n_;
  } else {
    have_cand_ = true;
    cand_first_ = cand_last_ = now;
    cand_n_ = 1;
  }
  const auto span_ns = static_cast<std::int64_t>(cand_last_.stamp_ns - cand_first_.stamp_ns);
  if (cand_n_ >= s_.epoch_samples && span_ns >= std::llround(s_.epoch_span_s * 1e9)) {
    ref_ = now;
    have_cand_ = false;
    ++counts_.epochs;
    return Verdict::kNewEpoch;
  }
  const Reason r = v == Verdict::kFuture  ? Reason::kFuture
                   : v == Verdict::kStale ? Reason::kStale
                                          : Reason::kSeqJump;
  ++counts_.by_reason[static_cast<int>(r)];
  return v;
}

void InputGuard::reject_last(Reason r) noexcept {
  ++counts_.by_reason[static_cast<int>(r)];
  ref_ = prev_ref_;
  have_ = prev_have_;
}

void InputGuard::reset() noexcept {
  have_ = false;
  have_cand_ = false;
  cand_n_ = 0;
  ref_ = prev_ref_ = Ref{};
}

RejectCounts& RejectCounts::operator+=(const RejectCounts& o) noexcept {
  for (int i = 0; i < static_cast<int>(Reason::kCount); ++i) by_reason[i] += o.by_reason[i];
  epochs += o.epochs;
  return *this;
}

int format(const RejectCounts& counts_, char* buf, int size) noexcept {
  if (size <= 0) return 0;
  const int n = std::snprintf(buf, static_cast<std::size_t>(size),
                              "future=%llu stale=%llu seq_jump=%llu non_finite=%llu "
                              "out_of_range=%llu epochs=%llu",
                              static_cast<unsigned long long>(counts_[Reason::kFuture]),
                              static_cast<unsigned long long>(counts_[Reason::kStale]),
                              static_cast<unsigned long long>(counts_[Reason::kSeqJump]),
                              static_cast<unsigned long long>(counts_[Reason::kNonFinite]),
                              static_cast<unsigned long long>(counts_[Reason::kOutOfRange]),
                              static_cast<unsigned long long>(counts_.epochs));
  return n < 0 ? 0 : (n >= size ? size - 1 : n);
}

}  // namespace kite::guard
