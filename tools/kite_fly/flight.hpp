// In-process closed loop of the whole cascade (issue 4, item 5): the plant of common/sim,
// the hardware-link frame encode + Validator (the same conversion as the real link), and the
// four cascade cores the services wrap:
//
//   plant.sample -> hwlink::encode -> Validator -> EstimatorCore -> (on a parameter update)
//   PlannerCore -> GuidanceCore -> TrackingCore -> plant.set_command -> plant.step(Ts)
//
// One call of step() is one control cycle of Ts. Everything but the wall-clock timing fields
// of the summary (kWallClockKeys) is deterministic for a configuration (seed included).
//
// Path error (docs/results.md): at each cycle, the great-circle angle on the unit sphere
// between the TRUE kite direction (theta, phi) and the nearest point xi*_i of the reference
// path in force at that cycle, e = min_i acos(u(theta, phi) . u(theta*_i, phi*_i)) [rad], and
// e r_true [m]. Evaluated from eval_start_s (default 10 s: the initial climb and the first
// capture of the path are not tracking).
#pragma once

#include "cascade/estimator_core.hpp"
#include "cascade/guidance_core.hpp"
#include "cascade/planner_core.hpp"
#include "cascade/tracking_core.hpp"
#include "config/system_config.hpp"
#include "hwlink/convert.hpp"
#include "hwlink/validator.hpp"
#include "sim/kite_plant.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace kite::fly {

// The ablations of issue 4, item 6.
enum class Ablation {
  kFull,                 // (a) the method of the paper
  kNoDelayCompensation,  // (b) the MPC starts from xi_k (no d-step prediction)
  kNoRateBound,          // (c) l_r = infinity (1e3 rad/s) in the MPC and the planner
  kFrozenParameters,     // (d) parameters frozen at cascade.initial
  kUnconstrained,   // (e) the predecessor's unconstrained guidance (no input/rate/state bounds)
  kC0MaximisingLr,  // (f) C0 maximising l_r instead of c0_margin x the robust maximum
};
const char* to_string(Ablation a);
const char* describe(Ablation a);
std::vector<Ablation> all_ablations();
// The configuration of an ablation (cascade keys) and the MPC settings it flies.
void apply(Ablation a, config::SystemConfig* c, mpc::MpcSettings* m);

struct FlightOptions {
  double duration_s = 0.0;     // [s] <= 0: sim.duration_s
  double eval_start_s = 10.0;  // [s] metrics from this time on
  Ablation ablation = Ablation::kFull;
  bool record = true;                  // keep one CycleRecord per cycle
  std::vector<double> snapshot_times;  // [s] MPC snapshots (Fig. 5/6)
};

struct CycleRecord {
  double t;                              // [s]
  double meas_theta, meas_phi, meas_r;   // measured
  double est_theta, est_phi, est_gamma;  // estimated
  double true_theta, true_phi, true_r, true_gamma;
  double gamma_cmd, gamma_hat, delta;  // command, Smith prediction, steering [m]
  int mode;                            // steering mode (kSteering*)
  double ref_theta, ref_phi;           // nearest reference point to the true position
  double path_error_rad;
  double l_r, c0, K, t_d, v, r;  // in force (identified)
  double K_eff, t_d_eff;         // plant truth
  int qp_iterations;
  double qp_time_us;  // wall clock of the guidance step
  std::uint32_t path_id;
  // Guidance internals (prediction.csv): the delay prediction's end xi_hat_{k+d} the MPC
  // starts from (section 3.1), d, and |xi_hat_{k+d} - xi*_l| (HeadingCommandMsg); NaN and
  // d = 0 when the guidance did not solve this cycle.
  double pred_theta, pred_phi;
  int delay_steps;
  double ref_distance;
};

struct Snapshot {
  double t = 0.0;
  model::Vec2 xi_true = model::Vec2::Zero();
  model::Vec2 xi_est = model::Vec2::Zero();
  std::vector<model::Vec2> delay_prediction;  // xi_k .. xi_hat_{k+d}
  std::vector<model::Vec2> mpc_prediction;    // xi_hat_{k+d+i}, i = 0..H
  std::vector<model::Vec2> reference;         // xi*_{l-d} .. xi*_{l+H}
  std::vector<double> plan, plan_rate;        // gamma_cmd_{k+i} and its rate
  double l_r = 0.0, t_d = 0.0;
  int delay_steps = 0;
};

struct PathRecord {
  double t = 0.0;  // [s] when it came into force
  std::uint32_t path_id = 0;
  double omega = 0.0, l_r = 0.0, c0 = 0.0;
  model::ModelParams params;
  std::vector<model::Vec2> xi;  // every point
};

struct IdentRecord {
  double t = 0.0;
  bool accepted = false;
  double K = 0.0, t_d = 0.0, v = 0.0, r = 0.0;  // parameters in use after the attempt
  double K_true = 0.0, t_d_true = 0.0;          // plant truth averaged over the fit window
  double r2 = 0.0, sharpness = 0.0, fit_K = 0.0, fit_t_d = 0.0;  // statistics of the attempt
  std::string reason;
};

struct Summary {
  double duration_s = 0.0;
  double wall_s = 0.0;
  double realtime_factor = 0.0;  // duration / wall time
  double cpu_s = 0.0;            // process CPU time of the flight loop
  double realtime_factor_cpu =
      0.0;  // duration / CPU time (what the machine's load does not change)
  double path_error_rms_rad = 0.0, path_error_max_rad = 0.0, path_error_rms_m = 0.0;
  double min_elevation_rad = 0.0;
  double min_elevation_t_s = 0.0;  // [s] when the true elevation was lowest
  double state_bound_violation_fraction = 0.0;
  double max_cmd_rate_over_lr = 0.0;  // max |gamma_cmd rate| / l_r (l_r of (9))
  double max_abs_gamma_cmd = 0.0;
  double K_error_rel_rms = 0.0, td_error_rel_rms = 0.0, td_error_rel_rms_vs_fit = 0.0;
  int qp_iterations_max = 0;
  double qp_time_us_p99 = 0.0, qp_time_us_max = 0.0;
  bool crashed = false;
  // Extra figures.
  int identifications_accepted = 0, identifications_rejected = 0, path_updates = 0;
  // [s] time of the first accepted identification (the end of the start on cascade.initial);
  // -1 when none was accepted.
  double first_identification_s = -1.0;
  int azimuth_crossings_pos = 0, azimuth_crossings_neg = 0;  // true phi through 0, each direction
  int fallback_cycles = 0, fault_cycles = 0, solver_failures = 0;
  int ground_protect_cycles = 0;  // cycles steered to the zenith by the ground protection
  double r_start_m = 0.0, r_end_m = 0.0;
  double l_r_min = 0.0, l_r_max = 0.0;
  double mean_K_eff = 0.0, mean_t_d_eff = 0.0;
  double cycles = 0.0;
};

// Keys of summary.json that depend on the wall clock (ignored by the determinism test).
extern const char* const kWallClockKeys[6];

class Flight {
 public:
  // "" or the error (config invalid for a core, MPC configuration).
  std::string setup(const config::SystemConfig& config, const FlightOptions& options);

  // One control cycle. False when finished (duration reached or crashed).
  bool step();
  // Runs to the end; `progress` (may be empty) is called about every 30 s of flight.
  void run(const std::function<void(const Flight&)>& progress = {});

  double time_s() const { return static_cast<double>(k_) * ts_; }
  double duration_s() const { return duration_; }
  const Summary& summary();  // finalises the figures (call after run)
  const std::vector<CycleRecord>& records() const { return records_; }
  const std::vector<Snapshot>& snapshots() const { return snapshots_; }
  const std::vector<PathRecord>& paths() const { return paths_; }
  const std::vector<IdentRecord>& identifications() const { return idents_; }
  const CycleRecord& last() const { return last_; }

 private:
  void apply_params(const cascade::ModelParametersMsg& p);
  double nearest_on_path(double theta, double phi, int* index);
  void take_snapshot(const cascade::HeadingCommandMsg& cmd, const sim::Truth& tr,
                     const cascade::KiteStateMsg& st);

  config::SystemConfig config_;
  FlightOptions options_;
  double ts_ = 0.01;
  double duration_ = 0.0;
  long k_ = 0;
  long n_cycles_ = 0;
  std::unique_ptr<sim::KitePlant> plant_;
  hwlink::Validator validator_;
  std::unique_ptr<cascade::EstimatorCore> estimator_;
  std::unique_ptr<cascade::PlannerCore> planner_;
  cascade::GuidanceCore guidance_;
  std::unique_ptr<cascade::TrackingCore> tracking_;
  cascade::TrackingLimitsMsg limits_;
  cascade::ModelParametersMsg params_;
  double delta_prev_ = 0.0;
  bool finished_ = false;

  // Path error: unit vectors of the path in force.
  std::vector<Eigen::Vector3d> path_u_;
  std::vector<model::Vec2> path_xi_;
  int near_index_ = -1;
  int full_search_countdown_ = 0;

  // Metrics.
  std::vector<CycleRecord> records_;
  CycleRecord last_{};
  std::vector<double> k_eff_hist_, td_eff_hist_;  // per cycle, for the identification truth
  std::uint32_t last_attempt_count_ = 0;
  double err_sq_ = 0.0, err_m_sq_ = 0.0, err_max_ = 0.0;
  long eval_cycles_ = 0, bound_violations_ = 0;
  double min_elev_ = 1e9;
  double min_elev_t_ = 0.0;
  double max_rate_ratio_ = 0.0, max_abs_cmd_ = 0.0;
  double prev_cmd_ = 0.0;
  bool prev_cmd_ok_ = false;
  int qp_iter_max_ = 0;
  std::vector<double> qp_times_;
  double wall_s_ = 0.0;
  double cpu_s_ = 0.0;
  int side_ = 0;
  double k_eff_sum_ = 0.0, td_eff_sum_ = 0.0;
  std::size_t next_snapshot_ = 0;
  std::vector<Snapshot> snapshots_;
  std::vector<PathRecord> paths_;
  std::vector<IdentRecord> idents_;
  Summary summary_;
};

}  // namespace kite::fly
