// The discretised periodic figure-of-eight reference of paper section 2.1 / 3.2:
// xi*_i = (theta*_i, phi*_i) with headings gamma*_i, i = 0..N-1, such that
// xi*_{i+1} = f_d(xi*_i, gamma*_i) and xi*_0 = f_d(xi*_{N-1}, gamma*_{N-1}).
// This is the contract between the planner (which fills it) and the MPC (which reads it).
#pragma once

#include "model/kinematics.hpp"

#include <vector>

namespace kite::planner {

struct ReferencePath {
  std::vector<model::Vec2> xi;  // [rad] (theta*, phi*) per point
  std::vector<double> gamma;    // [rad] gamma*_i, heading applied from point i to i+1
  model::ModelParams params;    // the model the path closes under
  double ts = 0.01;             // [s] step of f_d between consecutive points
  double omega = 0.0;           // [rad/s] cycle frequency omega* (period N ts = 2 pi/omega)
  int size() const { return static_cast<int>(xi.size()); }
  // Index arithmetic on the periodic path.
  int wrap(int i) const {
    const int n = size();
    return ((i % n) + n) % n;
  }
};

}  // namespace kite::planner
