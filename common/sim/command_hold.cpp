#include "sim/command_hold.hpp"

#include <cmath>

namespace kite::sim {

CommandHold::CommandHold(const ActuatorSettings& settings, double initial_delta_m)
    : timeout_ns_(static_cast<std::uint64_t>(std::llround(settings.command_timeout_s * 1e9))),
      command_(initial_delta_m) {}

void CommandHold::on_command(std::uint64_t now_ns, double delta_m) noexcept {
  if (!std::isfinite(delta_m)) return;  // the plant counts and ignores it too
  have_command_ = true;
  command_ns_ = now_ns;
  command_ = delta_m;
}

bool CommandHold::set_plan(std::uint64_t stamp_ns, double period_s, const double* delta_m,
                           int points) noexcept {
  bool ok = points > 0 && points <= kMaxPoints && delta_m != nullptr && std::isfinite(period_s) &&
            period_s > 0.0 && period_s <= 10.0 && (points_ == 0 || stamp_ns >= plan_stamp_ns_);
  for (int i = 0; ok && i < points; ++i) ok = std::isfinite(delta_m[i]);
  if (!ok) {
    ++stats_.plans_rejected;
    return false;
  }
  for (int i = 0; i < points; ++i) plan_[static_cast<std::size_t>(i)] = delta_m[i];
  points_ = points;
  plan_stamp_ns_ = stamp_ns;
  plan_period_s_ = period_s;
  return true;
}

double CommandHold::plan_at(std::uint64_t now_ns) const noexcept {
  const double t =
      now_ns > plan_stamp_ns_ ? static_cast<double>(now_ns - plan_stamp_ns_) * 1e-9 : 0.0;
  const double x = t / plan_period_s_;
  if (x >= points_ - 1) return plan_[static_cast<std::size_t>(points_ - 1)];
  const int i = static_cast<int>(x);
  const double f = x - i;
  return (1.0 - f) * plan_[static_cast<std::size_t>(i)] +
         f * plan_[static_cast<std::size_t>(i + 1)];
}

double CommandHold::output(std::uint64_t now_ns) noexcept {
  const bool silent = timeout_ns_ > 0 && have_command_ && now_ns > command_ns_ &&
                      now_ns - command_ns_ > timeout_ns_;
  if (silent && !holding_) ++stats_.holds;
  holding_ = silent;
  if (!silent) return command_;
  if (points_ == 0) {
    ++stats_.no_plan_ticks;
    return command_;
  }
  ++stats_.hold_ticks;
  return plan_at(now_ns);
}

}  // namespace kite::sim
