#include "hwlink/fault_injector.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace kite::hwlink {

namespace {

// Corrupt-frame burst: one kind every 10 ticks, in this order.
enum BurstFault { kCrc, kTruncated, kNan, kRange, kDuplicate, kReorder, kBurstCount };

constexpr std::uint64_t kForgedStampStepNs = 1000ULL * 1000000000ULL;  // 1000 s
constexpr std::uint32_t kForgedSeqStep = 1000;

}  // namespace

const char* to_string(LinkFault f) {
  switch (f) {
    case LinkFault::kNone:
      return "none";
    case LinkFault::kForgedFuture:
      return "forged_future";
    case LinkFault::kForgedOld:
      return "forged_old";
    case LinkFault::kRestart:
      return "restart";
    case LinkFault::kReplay:
      return "replay";
  }
  return "unknown";
}

bool parse_link_fault(const std::string& text, double ts_s, LinkFaultSpec* out,
                      std::string* error) {
  const auto at = text.find('@');
  const std::string allowed = "forged_future, forged_old, restart, replay";
  if (at == std::string::npos) {
    *error = "'" + text + "': expected KIND@T_S, KIND one of " + allowed;
    return false;
  }
  const std::string kind = text.substr(0, at);
  const std::string time = text.substr(at + 1);
  LinkFaultSpec f;
  for (auto k :
       {LinkFault::kForgedFuture, LinkFault::kForgedOld, LinkFault::kRestart, LinkFault::kReplay}) {
    if (kind == to_string(k)) f.kind = k;
  }
  if (f.kind == LinkFault::kNone) {
    *error = "'" + text + "': unknown fault kind '" + kind + "', expected one of " + allowed;
    return false;
  }
  char* end = nullptr;
  f.at_s = std::strtod(time.c_str(), &end);
  if (time.empty() || end == nullptr || *end != '\0' || !std::isfinite(f.at_s) || f.at_s < 0.0 ||
      f.at_s > 1e6) {
    *error = "'" + text + "': time '" + time + "' must be a number of seconds in [0, 1e6]";
    return false;
  }
  const double replay_age_s = static_cast<double>(FaultInjector::kReplayAgeTicks) * ts_s;
  if (f.kind == LinkFault::kReplay && f.at_s < replay_age_s) {
    *error = "'" + text + "': a replay needs " + std::to_string(replay_age_s) +
             " s of recorded frames, so T must be >= that";
    return false;
  }
  *out = f;
  return true;
}

FaultInjector::FaultInjector(double ts_s, double burst_at_s) : ts_(ts_s), burst_at_s_(burst_at_s) {}

bool FaultInjector::add(const LinkFaultSpec& f) {
  if (n_faults_ >= kMaxLinkFaults) return false;
  faults_[n_faults_++] = f;
  return true;
}

std::int64_t FaultInjector::tick_of(double t_s) const { return std::llround(t_s / ts_); }

void FaultInjector::push(const Bytes& b, std::size_t size) {
  if (tick_.n >= kMaxOut) return;
  tick_.out[tick_.n].bytes = b;
  tick_.out[tick_.n].size = size;
  ++tick_.n;
}

const FaultInjector::Tick& FaultInjector::apply(std::int64_t tick, const Frame& good) {
  tick_.n = 0;
  tick_.what = nullptr;
  for (std::size_t i = 0; i < n_faults_; ++i) {
    if (faults_[i].kind == LinkFault::kRestart && tick == tick_of(faults_[i].at_s)) {
      seq_offset_ = good.seq;
      tick_.what = "sender restart: sequence back to 0, stamps continue";
    }
  }
  Frame f = good;
  f.seq = good.seq - seq_offset_;
  tick_.seq = f.seq;
  const Bytes good_bytes = encode(f);

  // Link faults, sent before the good frame of the tick.
  for (std::size_t i = 0; i < n_faults_; ++i) {
    const std::int64_t t0 = tick_of(faults_[i].at_s);
    switch (faults_[i].kind) {
      case LinkFault::kForgedFuture:
      case LinkFault::kForgedOld:
        if (tick == t0) {
          Frame g = f;
          if (faults_[i].kind == LinkFault::kForgedFuture) {
            g.seq = f.seq + kForgedSeqStep;
            g.stamp_ns = f.stamp_ns + kForgedStampStepNs;
            tick_.what = "forged frame: sequence +1000, stamp +1000 s, correct CRC";
          } else {
            g.seq = f.seq - kForgedSeqStep;
            g.stamp_ns = f.stamp_ns > kForgedStampStepNs ? f.stamp_ns - kForgedStampStepNs : 0;
            tick_.what = "forged frame: sequence -1000, stamp -1000 s, correct CRC";
          }
          push(encode(g));
        }
        break;
      case LinkFault::kReplay:
        if (tick >= t0 && tick < t0 + kReplayTicks && history_n_ >= kReplayAgeTicks) {
          const auto idx = static_cast<std::size_t>((history_n_ - kReplayAgeTicks) %
                                                    static_cast<std::int64_t>(history_.size()));
          push(history_[idx]);
          if (tick == t0) tick_.what = "replay: the frames of 4 s earlier, for 1 s";
        }
        break;
      case LinkFault::kRestart:
      case LinkFault::kNone:
        break;
    }
  }
  history_[static_cast<std::size_t>(history_n_ % static_cast<std::int64_t>(history_.size()))] =
      good_bytes;
  ++history_n_;

  // The corrupt-frame burst.
  const double t = static_cast<double>(tick) * ts_;
  const long k = burst_at_s_ >= 0.0 ? std::lround((t - burst_at_s_) / ts_) : -1;
  if (held_) {  // reorder: the newer frame went first, now the older one
    push(good_bytes);
    push(held_frame_);
    held_ = false;
    tick_.what = "reordered frame (the previous one, after this one)";
    tick_.seq = f.seq - 1;
    return tick_;
  }
  if (k < 0 || k >= kBurstCount * 10 || k % 10 != 0) {
    push(good_bytes);
    return tick_;
  }
  switch (static_cast<BurstFault>(k / 10)) {
    case kCrc: {
      Bytes bad = good_bytes;
      bad[20] ^= 0x5A;
      push(bad);
      push(good_bytes);
      tick_.what = "bad CRC";
      break;
    }
    case kTruncated:
      push(good_bytes, 20);
      push(good_bytes);
      tick_.what = "truncated frame";
      break;
    case kNan: {
      Frame g = f;
      g.line_length_m = std::numeric_limits<float>::quiet_NaN();
      push(encode(g));
      push(good_bytes);
      tick_.what = "NaN line length";
      break;
    }
    case kRange: {
      Frame g = f;
      g.elevation_counts = angle_to_counts(3.0);
      push(encode(g));
      push(good_bytes);
      tick_.what = "elevation out of range";
      break;
    }
    case kDuplicate:
      push(good_bytes);
      push(good_bytes);
      tick_.what = "duplicated frame";
      break;
    case kReorder:
      held_frame_ = good_bytes;  // sent after the next frame
      held_ = true;
      break;
    case kBurstCount:
      break;
  }
  return tick_;
}

}  // namespace kite::hwlink
