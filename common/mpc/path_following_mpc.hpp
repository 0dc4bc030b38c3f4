// Path-following guidance of paper section 3 (Fig. 4): delay compensation (section 3.1)
// followed by the path-following MPC (10) in deviation coordinates along the periodic
// reference xi* (section 3.2). Runs every Ts (10 ms); step() is allocation-free and noexcept.
//
// Inputs per step: stamp [s] and the estimated line angles xi_k = (theta, phi) [rad].
// Slowly varying inputs: model parameters (eq. 3: v, r, t_d), limits (l_r [rad/s],
// l_m [rad]), the reference path from the planner.
// Output: GuidanceOutput (gamma_cmd [rad], prediction of Fig. 5, rates of Fig. 6, QP stats).
//
// QP (10) with chi_i = xi_hat_{k+d+i} - xi*_{l+i}, u_i = gamma_cmd_{k+i} - gamma*_{l+i}:
//   A_i = df_d/dxi(xi*_{l+i}, gamma*_{l+i}), B_i = df_d/dgamma(...), chi_0 = xi_hat_{k+d} - xi*_l
//   u_i in [-l_m - gamma*_{l+i}, l_m - gamma*_{l+i}]
//   u_i - u_{i-1} in [-l_r Ts - dgamma*_i, l_r Ts - dgamma*_i], dgamma*_i = gamma*_{l+i} - gamma*_{l+i-1}
//   u_{-1} = gamma_cmd_{k-1} - gamma*_{l-1}   (so that u_0 - u_{-1} + dgamma*_0 = gamma_cmd_k - gamma_cmd_{k-1})
//   chi_i in [xi_min - xi*_{l+i}, xi_max - xi*_{l+i}] softened by slacks, i = 1..H
// and gamma_cmd_k = u_0 + gamma*_l. Derivation and the handling of angle wrap: docs/mpc.md.
//
// Command history: every step appends its own gamma_cmd_k (and, after missed cycles, repeats
// the previous command for each missed step, since the tracking loop holds it). A service
// that knows the command actually applied (e.g. after a fallback downstream) overwrites the
// newest entry with replace_last_command() or loads a whole history with set_history().
#pragma once

#include "model/kinematics.hpp"
#include "mpc/delay_predictor.hpp"
#include "mpc/guidance_output.hpp"
#include "mpc/mpc_settings.hpp"
#include "mpc/reference_search.hpp"
#include "planner/reference_path.hpp"
#include "qp/ltv_qp.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace kite::mpc {

using MpcQp = qp::LtvQp<2, 1>;
using MpcQpSolution = qp::LtvQpSolution<2, 1>;

// The QP solver used by the MPC (the default wraps qp::RiccatiIpm<2,1>). solve() must not
// allocate or throw.
class QpSolverInterface {
 public:
  virtual ~QpSolverInterface() = default;
  virtual qp::QpStats solve(const MpcQp& problem, MpcQpSolution* solution) = 0;
  // The next problem is not the previous one shifted by a stage (new path, time jump,
  // global re-localisation): a warm-starting solver should start cold. Default: nothing.
  virtual void reset_warm_start() {}
};

// The project's structured interior-point solver for horizon H (allocates).
std::unique_ptr<QpSolverInterface> make_default_solver(
    int horizon, const qp::IpmSettings& settings = MpcSettings::default_ipm());

class PathFollowingMpc {
 public:
  // Allocates all memory: horizon arrays, command history for up to max_delay_steps,
  // reference storage for max_path_points. Returns an error message or "".
  std::string configure(const MpcSettings& settings, int max_delay_steps,
                        int max_path_points = 4096);

  // Copies the path (allocation only if it exceeds the configured capacity). A different
  // path_id makes the next step re-localise globally. The path's ts must equal settings.ts.
  std::string set_reference(const planner::ReferencePath& path, std::uint64_t path_id);
  // l_r [rad/s] > 0, l_m [rad] in (0, pi).
  std::string set_limits(double l_r, double l_m);
  // v, r > 0; t_d >= 0 with round(t_d / Ts) <= max_delay_steps.
  std::string set_params(const model::ModelParams& params);
  // Injects a solver (not owned; nullptr restores the default).
  void set_solver(QpSolverInterface* solver);

  // Command history (gamma_cmd_{k-1} is the newest): fill with a constant (e.g. the
  // measured heading at start-up), load oldest-to-newest, or overwrite the newest entry
  // with the command actually applied. A loaded history is the history of the next step
  // as is (no missed-cycle repetition, no same-stamp redo).
  void reset_history(double gamma_cmd);
  std::string set_history(const double* oldest_to_newest, int n);
  void replace_last_command(double gamma_applied);
  double history(int i) const { return history_.back(i); }  // gamma_cmd_{k-1-i}

  // One guidance cycle. Calling again with the same stamp recomputes that cycle (the
  // command it appended is replaced), so replays are idempotent.
  const GuidanceOutput& step(double stamp, const model::Vec2& xi_k) noexcept;

  const GuidanceOutput& output() const { return out_; }
  const MpcQp& last_qp() const { return qp_; }  // the QP of the last constrained solve
  const MpcSettings& settings() const { return settings_; }
  const model::ModelParams& params() const { return params_; }
  int delay_steps() const { return d_; }
  bool configured() const { return configured_; }
  int reference_size() const { return n_ref_; }

 private:
  void hold(GuidanceStatus status, double gamma) noexcept;
  void linearise(int l, const model::Vec2& xi_hat, double gamma_prev) noexcept;
  void build_bounds() noexcept;
  void solve_unconstrained() noexcept;
  void fallback_sequence() noexcept;
  void finish(int l, double gamma_prev) noexcept;
  int ref(int i) const { return ((i % n_ref_) + n_ref_) % n_ref_; }

  // Configuration.
  MpcSettings settings_;
  model::ModelParams params_;
  bool configured_ = false;
  int max_delay_ = 0;
  int d_ = 0;

  // Reference.
  std::vector<model::Vec2> xi_ref_;
  std::vector<double> gamma_ref_;
  int n_ref_ = 0;
  std::uint64_t path_id_ = 0;
  bool path_changed_ = false;

  // State between cycles.
  CommandHistory history_;
  ReferenceSearch search_;
  bool have_stamp_ = false;
  double last_stamp_ = 0.0;
  bool history_loaded_ = false;  // reset_/set_history since the last step: use it as is

  // Work memory.
  MpcQp qp_;
  MpcQpSolution sol_;
  std::unique_ptr<QpSolverInterface> own_solver_;
  QpSolverInterface* solver_ = nullptr;
  std::vector<double> u_;              // u_0..u_{H-1}
  std::vector<double> g_hat_;          // gamma*_{l-1+i}, unwrapped along the horizon, i = 0..H
  double anchor_ = 0.0;                // gamma_cmd_{k-1} in the unwrapped frame of g_hat_
  double box_offset_ = 0.0;            // 2 pi m: the branch of [-l_m, l_m] the anchor is in
  std::vector<model::Vec2> lq_k_;      // feedback gains of the unconstrained LQ
  std::vector<double> lq_kff_;         // feed-forward terms of the unconstrained LQ
  std::vector<model::Vec2> pred_buf_;  // delay prediction points
  GuidanceOutput out_;
};

}  // namespace kite::mpc
