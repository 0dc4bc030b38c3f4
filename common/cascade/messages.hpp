// Plain value messages between the cascade cores (DESIGN.md "The cascade"): what flows on the
// DDS topics, without DDS. The services convert these to and from the idl/ types; field names
// follow idl/*.idl (header, theta, ..., quality, status). Fixed capacity where a message runs
// every 10 ms (no heap allocation on copy); the reference path (slow topic) holds a vector.
// Units: SI and radians; stamps in ns of the measurement a message derives from.
#pragma once

#include "estimation/state_estimator.hpp"
#include "model/kinematics.hpp"
#include "mpc/guidance_output.hpp"
#include "planner/reference_path.hpp"

#include <cstdint>

namespace kite::cascade {

// idl/header.idl: stamp and sequence number of the measurement the sample derives from.
struct Header {
  std::uint64_t stamp_ns = 0;  // [ns] acquisition stamp (sensor_acquisition clock)
  std::uint64_t seq = 0;       // [-] measurement sequence number
};

// kite/measurement (idl/measurement.idl).
struct MeasurementMsg {
  Header header;
  std::uint32_t frame_seq = 0;  // [-] hardware-link frame sequence number
  double theta = 0.0;           // [rad] elevation
  double phi = 0.0;             // [rad] azimuth
  double r = 0.0;               // [m] line length
  double line_force = 0.0;      // [N]
  double reel_speed = 0.0;      // [m/s] > 0 reeling out
  bool theta_valid = true;
  bool phi_valid = true;
  bool r_valid = true;
  bool line_force_valid = true;
  bool reel_speed_valid = true;
};

// Values of KiteStateMsg::status (idl/kite_state.idl ESTIMATE_*).
enum : std::uint8_t {
  kEstimateInitializing = 0,
  kEstimateOk = 1,
  kEstimateDegraded = 2,
  kEstimateInvalid = 3
};

// kite/state (idl/kite_state.idl).
struct KiteStateMsg {
  Header header;
  double theta = 0.0;        // [rad]
  double phi = 0.0;          // [rad]
  double r = 0.0;            // [m]
  double theta_dot = 0.0;    // [rad/s]
  double phi_dot = 0.0;      // [rad/s]
  double r_dot = 0.0;        // [m/s]
  double gamma = 0.0;        // [rad] heading, eq. (2), (-pi, pi]
  double v_theta_phi = 0.0;  // [m/s]
  float quality = 0.0F;      // [-] 0..1
  std::uint8_t status = kEstimateInvalid;
  // Usable for steering: converged (ok or degraded).
  bool usable() const { return status == kEstimateOk || status == kEstimateDegraded; }
};

// model/parameters (idl/model_parameters.idl).
struct ModelParametersMsg {
  Header header;                   // last measurement used by the identification
  model::ModelParams params;       // K [rad/(s m)], t_d [s], v [m/s], r [m] of eq. (3)
  float quality = 0.0F;            // [-] fit quality
  std::uint32_t update_count = 0;  // [-] 0 = the configured initial guess
  bool valid = false;              // false: initial guess from the config, not identified
};

// guidance/limits (idl/tracking_limits.idl).
struct TrackingLimitsMsg {
  Header header;                           // model/parameters sample the limits derive from
  double c0 = 0.0;                         // [m/rad] nominal Smith-predictor gain C0 of (5)
  double l_r = 0.0;                        // [rad/s] bound on |d gamma_cmd/dt|
  double l_m = 0.0;                        // [rad] bound on |gamma_cmd|
  double b_e = 0.0;                        // [rad]
  double delta_k_rel = 0.0;                // [-]
  double delta_t_d_rel = 0.0;              // [-]
  double robust_stability_margin = 0.0;    // [-] 1 - sup |W_m T0|
  double robust_performance_margin = 0.0;  // [-] 1 - sup RHS(9)
  double c0_max_robust_stability = 0.0;    // [m/rad] the largest robustly stable C0 (diagnostic)
  double l_r_robust = 0.0;  // [rad/s] l_r of (9) (= l_r unless the rate bound is switched off)
  bool valid = false;
};

// guidance/reference_path (idl/reference_path.idl): path.xi / path.gamma are the points,
// path.ts, path.omega and path.params the rest. Allocates (slow topic).
struct ReferencePathMsg {
  Header header;              // model/parameters sample the path was planned from
  std::uint32_t path_id = 0;  // [-] increments with every new path (0 = none yet)
  std::uint32_t version = 0;  // [-] same as path_id here (every plan is a new shape)
  planner::ReferencePath path;
};

// Values of SolverStats.status (idl/heading_command.idl SOLVER_*).
enum : std::uint8_t {
  kSolverOptimal = 0,
  kSolverMaxIterations = 1,
  kSolverInfeasible = 2,
  kSolverNumericalError = 3,
  kSolverNotRun = 4
};

struct SolverStatsMsg {
  std::uint8_t status = kSolverNotRun;
  std::uint32_t iterations = 0;
  double primal_residual = 0.0;
  double dual_residual = 0.0;
  double duality_gap = 0.0;
  double cost = 0.0;
  std::uint32_t solve_time_us = 0;  // [us] filled by the shell (wall clock), 0 from the core
};

// guidance/heading_command (idl/heading_command.idl).
struct HeadingCommandMsg {
  Header header;                      // kite/state sample the MPC solved from
  double gamma_cmd = 0.0;             // [rad] gamma_cmd_k
  std::uint32_t reference_index = 0;  // [-] l
  std::uint32_t path_version = 0;     // [-] ReferencePathMsg::version used
  double ref_distance = 0.0;          // [rad] |xi_hat_{k+d} - xi*_l| on the sphere
  int delay_steps = 0;                // [-] d
  // Delay prediction xi_k, xi_hat_{k+1..k+d} (section 3.1) and MPC prediction
  // xi_hat_{k+d+i}, i = 0..H (Fig. 5) [rad].
  mpc::FixedVector<model::Vec2, mpc::kMaxDelaySteps + 1> delay_prediction;
  mpc::FixedVector<model::Vec2, mpc::kMaxHorizon + 1> predicted_trajectory;
  // The plan: absolute commands gamma_cmd_{k+i} = u_i + gamma*_{l+i} [rad], i = 0..H-1,
  // (the idl carries u_opt as deviations; plan[i] is what the tracking loop follows when
  // guidance falls silent) and its rates [rad/s] (Fig. 6).
  mpc::FixedVector<double, mpc::kMaxHorizon> plan;
  mpc::FixedVector<double, mpc::kMaxHorizon> plan_rate;
  SolverStatsMsg solver;
  bool valid = false;  // false: no solve (no state / no path yet); gamma_cmd is a hold
};

// Values of SteeringCommandMsg::mode (idl/steering_command.idl STEERING_*).
enum : std::uint8_t {
  kSteeringNormal = 0,
  kSteeringFallback = 1,
  kSteeringFault = 2,
  kSteeringStarting = 3  // state fresh but still initializing: neutral steering, not a fault
};

// steering/command (idl/steering_command.idl).
struct SteeringCommandMsg {
  Header header;       // kite/state sample (or measurement, in FAULT) it follows
  double delta = 0.0;  // [m] line length difference
  std::uint8_t mode = kSteeringFault;
  double gamma_cmd = 0.0;        // [rad] heading command actually tracked this cycle
  double gamma_predicted = 0.0;  // [rad] Smith prediction gamma_hat_{t_d}
};

// KiteStateMsg from the estimator's output (status mapped to the idl constants).
KiteStateMsg to_state_msg(const estimation::KiteStateEstimate& e);

}  // namespace kite::cascade
