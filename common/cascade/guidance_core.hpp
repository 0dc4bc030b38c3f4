// Guidance core (service `mpc_guidance`): delay compensation and path-following MPC (paper
// section 3, eq. 10) every cycle.
//
// Slow inputs (any time, allocation only if a path exceeds the configured capacity):
// set_path (guidance/reference_path), set_limits (guidance/limits: l_r, l_m), set_params
// (model/parameters: v, r, t_d). Per cycle: step(kite/state) -> guidance/heading_command.
// No solve (valid false, solver status NOT_RUN, gamma_cmd = held value) until the state is
// usable and a path is set; the command history starts from the estimated heading.
// step() is allocation-free and noexcept; time from the stamps (missed cycles are detected by
// the MPC from the stamp spacing). The command is projected onto |gamma_cmd_k - gamma_cmd_{k-1}|
// <= l_r Ts (1 - 1e-9): the interior-point solution meets the rate bound only to ~1e-14, and the
// tracking loop's robust performance (9) is a hard contract.
#pragma once

#include "cascade/cascade_settings.hpp"
#include "cascade/messages.hpp"
#include "mpc/path_following_mpc.hpp"

#include <string>

namespace kite::cascade {

class GuidanceCore {
 public:
  // Allocates; returns "" or the error of the MPC configuration.
  std::string configure(const mpc::MpcSettings& mpc, const CascadeSettings& cascade,
                        int max_path_points = 4096);

  std::string set_path(const ReferencePathMsg& path);
  std::string set_limits(const TrackingLimitsMsg& limits);
  std::string set_params(const ModelParametersMsg& params);

  const HeadingCommandMsg& step(const KiteStateMsg& state) noexcept;

  // The heading command the tracking loop actually applied for the last step (after a
  // fallback downstream): keeps the MPC's command history (delay prediction) truthful.
  void applied_command(double gamma_cmd) noexcept;

  const HeadingCommandMsg& output() const noexcept { return out_; }
  const mpc::PathFollowingMpc& mpc() const noexcept { return mpc_; }
  double l_r() const noexcept { return l_r_; }

 private:
  CascadeSettings cascade_;
  mpc::PathFollowingMpc mpc_;
  bool have_path_ = false;
  bool started_ = false;
  std::uint32_t path_version_ = 0;
  double l_r_ = 0.0;
  double l_m_ = 0.0;
  bool have_prev_ = false;  // a guided command in the previous cycle
  std::uint64_t prev_stamp_ns_ = 0;
  double prev_cmd_ = 0.0;
  HeadingCommandMsg out_;
};

}  // namespace kite::cascade
