// Command hold of the steering actuator controller: what the actuator steers when the
// tracking loop goes silent (stalled, dead, or its host's link down). The contract of the
// real ground-station actuator controller (docs/hardware-link.md, "Steering input").
//
// Inputs (the actuator's clock, ns; in kite_sim the stamp of the frame of this tick, the
// same clock as the stamps of the commands):
//   on_command(now, delta)  a steering/command sample arrived [m];
//   set_plan(...)           a steering/hold_plan sample arrived: points delta_i [m] at
//                           stamp + i * period, linear in between, the last held
//                           (common/tracking/hold_plan.hpp computes it);
//   output(now)             the delta command to hand to the motor this tick [m].
// Rule: while the latest command is not older than settings.command_timeout_s, the output
// is that command. Beyond, the output is the latest plan at (now - plan stamp) (before its
// first point: point 0), or, without a plan, the last command. When commands come again
// the output is the command at once; the motor's rate limit (max_rate_mps, KitePlant)
// makes the return a ramp. command_timeout_s = 0: never hold (the last command for ever).
// A plan with a non-finite point, a bad period, too many points, or stamped before the
// plan in use is rejected (counted). Allocation-free, deterministic.
#pragma once

#include "sim/sim_settings.hpp"

#include <array>
#include <cstdint>

namespace kite::sim {

struct CommandHoldStats {
  std::uint64_t hold_ticks = 0;      // output() calls that followed a plan
  std::uint64_t no_plan_ticks = 0;   // output() calls past the timeout without a plan
  std::uint64_t holds = 0;           // times the timeout started a hold
  std::uint64_t plans_rejected = 0;  // set_plan refused
};

class CommandHold {
 public:
  static constexpr int kMaxPoints = 128;  // >= the HoldPlan.delta bound of idl/hold_plan.idl

  explicit CommandHold(const ActuatorSettings& settings, double initial_delta_m = 0.0);

  void on_command(std::uint64_t now_ns, double delta_m) noexcept;
  bool set_plan(std::uint64_t stamp_ns, double period_s, const double* delta_m,
                int points) noexcept;
  double output(std::uint64_t now_ns) noexcept;

  bool holding() const noexcept { return holding_; }
  bool has_plan() const noexcept { return points_ > 0; }
  const CommandHoldStats& stats() const noexcept { return stats_; }

 private:
  double plan_at(std::uint64_t now_ns) const noexcept;

  std::uint64_t timeout_ns_ = 0;
  bool have_command_ = false;
  std::uint64_t command_ns_ = 0;  // [ns] arrival of the latest command
  double command_ = 0.0;          // [m]
  bool holding_ = false;
  int points_ = 0;
  std::uint64_t plan_stamp_ns_ = 0;
  double plan_period_s_ = 0.05;
  std::array<double, kMaxPoints> plan_{};
  CommandHoldStats stats_;
};

}  // namespace kite::sim
