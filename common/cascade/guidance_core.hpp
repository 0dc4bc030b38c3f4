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
//
// Command history of the delay predictor (section 3.1: xi_hat_{k+d} from xi_k and the past
// MPC inputs gamma_cmd_{k-d..k-1}) -- a function of the inputs of step() only, so that a
// replay of kite/state + slow inputs reproduces the live commands bit for bit:
//  - each step appends the guidance's OWN command gamma_cmd_k, keyed by the state's header
//    (seq, stamp_ns); a missed cycle (stamp gap) repeats the previous command (the MPC).
//  - the tracking loop's steering/command is NOT used while it reports mode NORMAL (it applied
//    the guidance's command or its plan): which steering sample is "the latest" at a given
//    state depends on scheduling, not on the data.
//  - tracking_report() with a mode other than NORMAL (FALLBACK, FAULT, STARTING) says the
//    tracking loop did NOT apply the guidance at that state (guidance silent or late, state
//    unusable): its gamma_cmd replaces the history entry of the state with the same header
//    seq (and a stamp within Ts/2 of that entry's), at the next step(), if that entry is still
//    in the history window (kHistoryLen steps). Reports of later states wait; unmatched or
//    older ones are dropped.
//  - such reports count only once the tracking loop has followed THIS guidance: after a NORMAL
//    report of a state at or after the first solved one ("armed"); reports of earlier states
//    are dropped. Before that the tracking loop is in its own start-up fallback (no command
//    yet, or the first solve still running), which the fresh history (the estimated heading,
//    then the own commands) replaces.
// So a nominal flight (no FALLBACK / FAULT after the first NORMAL) is reproduced bit for bit by
// replaying kite/state + slow inputs alone, without steering/command (tests/golden).
// Input trust: kite/state, guidance/reference_path, guidance/limits and model/parameters each
// pass their own InputGuard (stamp, sequence; rx_ns the shell's monotonic receive time, 0
// unknown) and their field checks (input_checks.hpp; the path through the MPC's own checks).
// A rejected state changes nothing (state_rejected() true: publish nothing for it); a
// rejected slow input returns the reason; all are counted by reason (input_counts()). The
// configured initial guess of model/parameters (update_count 0, stamp 0) and samples with
// stamp 0 (a path planned from it) bypass the stamp rule.
#pragma once

#include "cascade/cascade_settings.hpp"
#include "cascade/messages.hpp"
#include "guard/input_guard.hpp"
#include "mpc/path_following_mpc.hpp"

#include <array>
#include <cstdint>
#include <string>

namespace kite::cascade {

class GuidanceCore {
 public:
  // Allocates; returns "" or the error of the MPC configuration.
  std::string configure(const mpc::MpcSettings& mpc, const CascadeSettings& cascade,
                        int max_path_points = 4096);

  std::string set_path(const ReferencePathMsg& path, std::uint64_t rx_ns = 0);
  std::string set_limits(const TrackingLimitsMsg& limits, std::uint64_t rx_ns = 0);
  std::string set_params(const ModelParametersMsg& params, std::uint64_t rx_ns = 0);

  const HeadingCommandMsg& step(const KiteStateMsg& state, std::uint64_t rx_ns = 0) noexcept;
  // The last step()'s state was rejected (the output is the previous one, unchanged).
  bool state_rejected() const noexcept { return state_rejected_; }
  // Rejected samples of the four inputs, by reason (summed), and per input.
  guard::RejectCounts input_counts() const noexcept;
  const guard::InputGuard& state_guard() const noexcept { return state_guard_; }

  // The tracking loop's steering/command for one state (header = that kite/state): a NORMAL
  // one arms the reports, the others are kept (rule above) and applied at the next step().
  void tracking_report(const SteeringCommandMsg& steering) noexcept;

  // Hot standby (issue 14, docs/services.md "Standby and swap"): the OWNER instance's
  // published command for one state (header = that kite/state) replaces this instance's
  // history entry of the same state, by the rule of the FALLBACK reports above (matched by
  // seq and stamp, applied at the next step()), so that a standby predicts the delay with
  // the commands the tracking loop actually received. Not called on the owner (nor in a
  // replay): the golden flights are unchanged.
  void owner_command(const Header& header, double gamma_cmd) noexcept;
  // Steps of history the reports can reach (the MPC's history: kMaxDelaySteps + 2).
  static constexpr int kHistoryLen = mpc::kMaxDelaySteps + 2;
  static constexpr int kMaxReports = 16;
  int pending_reports() const noexcept { return n_reports_; }
  bool reports_armed() const noexcept { return armed_; }
  std::uint64_t reports_applied() const noexcept { return reports_applied_; }
  std::uint64_t reports_dropped() const noexcept { return reports_dropped_; }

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
  guard::InputGuard state_guard_, path_guard_, limits_guard_, params_guard_;
  bool state_rejected_ = false;
  // The guard rule for one slow sample: "" or the reason; `fields` the field check's result.
  std::string admit(guard::InputGuard& g, const Header& h, bool bypass, const std::string& fields,
                    bool finite, std::uint64_t rx_ns);

  // Command history bookkeeping: the state of the last MPC step (its history entry is the
  // newest) and the pending FALLBACK / FAULT reports.
  struct Report {
    std::uint64_t seq = 0;
    std::uint64_t stamp_ns = 0;
    double gamma_cmd = 0.0;
  };
  void apply_reports(std::uint64_t stamp_ns) noexcept;
  bool armed_ = false;
  std::uint64_t first_seq_ = 0;  // seq of the first MPC step
  std::uint64_t arm_seq_ = 0;
  std::uint64_t step_seq_ = 0;
  std::uint64_t step_stamp_ns_ = 0;
  std::array<Report, kMaxReports> reports_{};
  int n_reports_ = 0;
  std::uint64_t reports_applied_ = 0;
  std::uint64_t reports_dropped_ = 0;
  std::array<double, kHistoryLen> hist_buf_{};  // oldest to newest, for set_history
};

}  // namespace kite::cascade
