// Output of one guidance step (PathFollowingMpc::step): the command, the reference point
// used, the delay prediction and the MPC prediction (paper Fig. 5), the rates of the
// optimal command sequence (paper Fig. 6) and the solver statistics. Fixed capacity so that
// step() never allocates.
#pragma once

#include "model/kinematics.hpp"
#include "mpc/mpc_settings.hpp"
#include "qp/ltv_qp.hpp"

#include <array>
#include <cstdint>

namespace kite::mpc {

// std::array with a run-time size; push_back beyond capacity is ignored (and counted by
// the caller's invariants: capacities are checked at configure).
template <typename T, int N>
struct FixedVector {
  std::array<T, N> data{};
  int count = 0;
  void clear() { count = 0; }
  void push_back(const T& v) {
    if (count < N) data[static_cast<std::size_t>(count++)] = v;
  }
  int size() const { return count; }
  static constexpr int capacity() { return N; }
  const T& operator[](int i) const { return data[static_cast<std::size_t>(i)]; }
  T& operator[](int i) { return data[static_cast<std::size_t>(i)]; }
  const T* begin() const { return data.data(); }
  const T* end() const { return data.data() + count; }
};

enum class GuidanceStatus {
  kOk,              // QP (or the unconstrained LQ) solved, gamma_cmd = u_0 + gamma*_l
  kSolverFallback,  // QP failed: previous command rate-limited towards gamma*_l
  kNoReference,     // no reference path yet: previous command held
  kInvalidState,    // xi_k not finite or |theta| >= pi/2: previous command held
  kNotConfigured,   // configure() not called successfully
};

const char* to_string(GuidanceStatus s);

struct GuidanceOutput {
  double stamp = 0.0;  // [s] stamp of the measurement xi_k
  GuidanceStatus status = GuidanceStatus::kNotConfigured;
  double gamma_cmd = 0.0;  // [rad] gamma_cmd_k, in [-l_m, l_m] when constrained

  std::uint64_t path_id = 0;          // id of the reference path used
  int ref_index = -1;                 // l: reference point closest to xi_hat_{k+d}
  double ref_distance = 0.0;          // [rad] sphere distance from xi_hat_{k+d} to xi*_l
  bool global_search = false;         // true if l came from a global (re-)localisation this step
  int elapsed_steps = 0;              // steps since the previous call (from the stamps)
  bool prev_command_clamped = false;  // gamma_cmd_{k-1} outside [-l_m, l_m]: rate anchor clamped

  // Delay compensation (section 3.1): d and the points xi_k, xi_hat_{k+1}, ..., xi_hat_{k+d}.
  int delay_steps = 0;
  FixedVector<model::Vec2, kMaxDelaySteps + 1> delay_prediction;
  model::Vec2 xi_hat = model::Vec2::Zero();  // [rad] xi_hat_{k+d}

  // MPC prediction (Fig. 5): xi_hat_{k+d+i} = xi*_{l+i} + chi_i, i = 0..H.
  FixedVector<model::Vec2, kMaxHorizon + 1> mpc_prediction;
  // Optimal command sequence gamma_cmd_{k+i} = u_i + gamma*_{l+i} [rad], i = 0..H-1,
  // and its rates (gamma_cmd_{k+i} - gamma_cmd_{k+i-1}) / Ts [rad/s] (Fig. 6), where
  // gamma_cmd_{k-1} is the previous command.
  FixedVector<double, kMaxHorizon> gamma_sequence;
  FixedVector<double, kMaxHorizon> gamma_rate;

  qp::QpStats qp;  // statistics of the QP solve (iterations 0 for the unconstrained LQ)
};

}  // namespace kite::mpc
