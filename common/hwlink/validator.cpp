#include "hwlink/validator.hpp"

#include <algorithm>
#include <cmath>

namespace kite::hwlink {

namespace {

std::uint64_t to_ns(double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); }

}  // namespace

StreamSync::StreamSync(const LinkSettings& s)
    : max_step_(std::max<std::uint32_t>(1, s.max_step_frames())),
      max_gap_ns_(to_ns(s.max_gap_s)),
      tol_ns_(to_ns(s.clock_tolerance_s)),
      half_period_ns_(to_ns(s.frame_period_s / 2.0)),
      resync_frames_(static_cast<std::uint32_t>(std::max(2, s.resync_frames))) {}

bool StreamSync::agrees_with_clock(const Point& from, const Point& to) const noexcept {
  // |stamp step - receiver step| <= tol, in unsigned arithmetic without overflow: a forged
  // stamp may be anywhere in the u64 range.
  const std::uint64_t drx = to.rx_ns >= from.rx_ns ? to.rx_ns - from.rx_ns : 0;
  if (to.stamp_ns >= from.stamp_ns) {
    const std::uint64_t ds = to.stamp_ns - from.stamp_ns;
    return (ds >= drx ? ds - drx : drx - ds) <= tol_ns_;
  }
  const std::uint64_t back = from.stamp_ns - to.stamp_ns;  // stamp step -back, receiver +drx
  return back <= tol_ns_ && drx <= tol_ns_ - back;
}

Reject StreamSync::step(const Point& from, const Point& to, std::int32_t* seq_step) const noexcept {
  // Serial arithmetic on the wrapping u32 sequence (RFC 1982 style).
  const auto d = static_cast<std::int32_t>(to.seq - from.seq);
  *seq_step = d;
  if (d == 0) return Reject::kDuplicate;
  if (d < 0) {
    const auto back = static_cast<std::uint64_t>(-static_cast<std::int64_t>(d));
    return back <= max_step_ ? Reject::kReordered : Reject::kJump;
  }
  if (static_cast<std::uint32_t>(d) > max_step_) return Reject::kJump;
  if (to.stamp_ns <= from.stamp_ns) return Reject::kStamp;
  const std::uint64_t dstamp = to.stamp_ns - from.stamp_ns;
  if (dstamp > max_gap_ns_ + tol_ns_) return Reject::kJump;
  // A sampler cannot produce d frames in much less than d periods.
  if (dstamp < static_cast<std::uint64_t>(d) * half_period_ns_) return Reject::kStamp;
  if (!agrees_with_clock(from, to)) return Reject::kClock;
  return Reject::kNone;
}

void StreamSync::take(const Point& p, Sample* s, std::uint32_t lost, bool new_epoch) noexcept {
  if (locked_ && p.rx_ns >= last_.rx_ns) {
    longest_gap_ns_ = std::max(longest_gap_ns_, p.rx_ns - last_.rx_ns);
  }
  locked_ = true;
  last_ = p;
  ++lineage_frames_;
  lost_ += lost;
  have_candidate_ = false;
  candidate_frames_ = 0;
  s->lost_before = lost;
  s->new_epoch = new_epoch;
}

Reject StreamSync::accept(std::uint64_t rx_ns, Sample* s) noexcept {
  const Point p{s->seq, s->stamp_ns, rx_ns};
  if (!locked_) {
    take(p, s, 0, false);
    return Reject::kNone;
  }
  std::int32_t d = 0;
  const Reject r = step(last_, p, &d);
  if (r == Reject::kNone) {
    take(p, s, static_cast<std::uint32_t>(d - 1), false);
    return Reject::kNone;
  }
  // Not a frame of the current lineage. While that lineage is fresh, only a frame that
  // agrees with the receiver's clock extrapolated from it may belong to a new epoch
  // (a restart with continuing stamps); a forged or replayed stamp does not.
  const bool fresh = lineage_frames_ >= resync_frames_ && rx_ns >= last_.rx_ns &&
                     rx_ns - last_.rx_ns <= max_gap_ns_;
  if (fresh && !agrees_with_clock(last_, p)) return r;
  std::int32_t dc = 0;
  if (have_candidate_ && step(candidate_, p, &dc) == Reject::kNone) {
    ++candidate_frames_;
  } else {
    have_candidate_ = true;
    candidate_frames_ = 1;
  }
  candidate_ = p;
  if (candidate_frames_ >= resync_frames_) {
    ++epochs_;
    lineage_frames_ = candidate_frames_ - 1;  // take() counts this one
    take(p, s, 0, true);
    return Reject::kNone;
  }
  return candidate_frames_ == 1 ? r : Reject::kResync;
}

Reject Validator::accept(const std::uint8_t* data, std::size_t size, std::uint64_t rx_ns,
                         Sample* out) noexcept {
  Reject r = decode(data, size, limits_, out);
  if (r == Reject::kNone) r = sync_.accept(rx_ns, out);
  if (r != Reject::kNone) {
    ++counts_[static_cast<std::size_t>(r)];
    return r;
  }
  ++accepted_;
  return Reject::kNone;
}

Reject Validator::accept(const std::uint8_t* data, std::size_t size, Sample* out) noexcept {
  Sample s;
  const Reject r = decode(data, size, limits_, &s);
  if (r != Reject::kNone) {
    ++counts_[static_cast<std::size_t>(r)];
    return r;
  }
  return accept(data, size, s.stamp_ns, out);
}

std::uint64_t Validator::rejected_total() const {
  std::uint64_t n = 0;
  for (std::size_t i = 1; i < counts_.size(); ++i) n += counts_[i];
  return n;
}

}  // namespace kite::hwlink
