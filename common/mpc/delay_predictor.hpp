// Delay compensation of paper section 3.1: the state d = round(t_d / Ts) steps ahead,
// xi_hat_{k+d}, from the current state xi_k, the nonlinear discrete model f_d and the d past
// commands gamma_hist = (gamma_cmd_{k-d}, ..., gamma_cmd_{k-1}) under the assumption of
// perfect delayed tracking gamma_k = gamma_cmd_{k-d}.
#pragma once

#include "model/kinematics.hpp"

#include <vector>

namespace kite::mpc {

// Fixed-capacity ring buffer of the past commands [rad]. Memory is allocated in
// configure(); every other call is allocation-free. back(0) is the newest entry
// gamma_cmd_{k-1}, back(i) is gamma_cmd_{k-1-i}. Requests older than the stored history
// return the oldest entry (the history starts as a constant after reset()).
class CommandHistory {
 public:
  void configure(int capacity);  // allocates; capacity >= 1
  void reset(double gamma);      // fills the whole buffer with gamma
  void push(double gamma);       // appends the newest command (drops the oldest when full)
  void replace_newest(double gamma);
  bool pop_newest();  // removes the newest entry; false if only one is left
  double back(int i) const;
  int size() const { return size_; }
  int capacity() const { return static_cast<int>(buf_.size()); }

 private:
  std::vector<double> buf_;
  int head_ = 0;  // index of the newest entry
  int size_ = 0;
};

// xi_hat_{k+d}: d explicit steps xi_{j+1} = f_d(xi_j, gamma_cmd_{j-d}). If `points` is not
// null it receives d + 1 points xi_k, xi_hat_{k+1}, ..., xi_hat_{k+d} (capacity d + 1).
// phi is wrapped to (-pi, pi].
model::Vec2 predict_delay(const model::Vec2& xi_k, const CommandHistory& history, int d,
                          const model::ModelParams& params, double ts, model::Vec2* points);

}  // namespace kite::mpc
