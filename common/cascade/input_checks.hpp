// Field ranges of the samples the cascade cores exchange, declared once: the config check of
// cascade.initial (CascadeSettings::validate) and the input checks of the cores
// (model/parameters in path_planner and mpc_guidance, kite/state and guidance/limits in
// mpc_guidance) use these. Each returns "" or names the field, its value and its range.
#pragma once

#include "cascade/messages.hpp"
#include "model/kinematics.hpp"

#include <string>

namespace kite::cascade {

constexpr double kMaxAbsK = 50.0;          // [rad/(s m)] |K| of eq. (3a), K != 0
constexpr double kMaxDeadTime = 2.0;       // [s] t_d of eq. (3a), in [0, kMaxDeadTime]
constexpr double kMaxSpeed = 200.0;        // [m/s] v_theta_phi, in (0, kMaxSpeed]
constexpr double kMaxLineLength = 5000.0;  // [m] r, in (0, kMaxLineLength]

// K, t_d, v, r of eq. (3); `prefix` names them ("initial." -> "initial.K").
std::string model_params_error(const model::ModelParams& p, const std::string& prefix = "");
// kite/state: theta in [-pi/2, pi/2], phi and gamma in [-pi, pi], r as above, v in
// [0, kMaxSpeed], rates and quality finite, status one of ESTIMATE_*.
std::string state_error(const KiteStateMsg& s);
// guidance/limits (when valid): c0 finite and non-zero (its sign is that of K), l_r, l_m
// finite and > 0.
std::string limits_error(const TrackingLimitsMsg& l);

}  // namespace kite::cascade
