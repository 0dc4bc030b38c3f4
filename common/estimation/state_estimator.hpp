// Kinematic state estimator of the kite from the line-angle and winch sensors
// (paper section 4: "a state estimation approach as in Fagiano et al. (2014)").
//
// Inputs  (update, 100 Hz nominal, any spacing): MeasurementSample with stamp [ns],
//         sequence number and noisy theta [rad], phi [rad], r [m].
// Outputs (KiteStateEstimate, one per accepted or rejected sample): theta, phi, r and their
//         rates, their accelerations, heading gamma by eq. (2) in (-pi, pi], heading rate,
//         tangential speed v_theta_phi = r sqrt(theta_dot^2 + cos^2(theta) phi_dot^2)
//         (the v of eq. 3b, 3c), quality and status, rejection counters.
//
// Model: one linear Kalman filter per coordinate. theta and phi use a constant-acceleration
// model driven by white jerk (the kite turns continuously on a figure-of-eight, so the
// angular acceleration is never small for long; a constant-velocity model lags through the
// turns); r uses a constant-velocity model driven by white acceleration (the winch is slow).
// The transition and process noise are evaluated with the actual stamp difference, so missing
// samples only widen the covariance.
// On top of these, a turn-model extended Kalman filter on the sphere gives the heading and
// the rates: state (theta, phi, gamma, gamma_dot, gamma_ddot, omega = v_theta_phi / r) with
// eq. (3b), (3c) as the motion model, a constant turn acceleration driven by white noise and
// omega a random walk. The kite flies along its heading at a slowly varying speed, so this
// model needs far less process noise than the per-axis one, whose rates change at the turn
// rate: ~20 % less heading error and ~30 % less speed error on the synthetic figure-eight.
// It is started from the per-axis filter once that has converged at speed, and dropped (back
// to the per-axis heading of eq. 2 via model::heading) at low speed or when its innovations
// turn inconsistent.
// Below a speed threshold the heading is held and blended back in as the speed recovers, so
// the direction singularity at low speed never produces a jump or a NaN.
// See docs/estimation.md for the choice, the tuning and the measured accuracy.
//
// Gaps (lost samples, a stalled sender or receiver): the transition is evaluated over the
// actual stamp difference, so a few missing samples only widen the covariance. A gap longer
// than kBridgeFromS and up to max_gap_s is bridged by prediction without a restart: the
// turn model is propagated in steps of kBridgeStepS with eq. (3a) driven by the steering the
// caller reports (update(m, delta): the delta applied since the previous sample, kept in a
// short history so that the dead time t_d of set_steering_model() reaches back before the
// gap; over the gap itself the delta reported with the sample that ends it is held); the
// estimated turn rate at the gap's start is too noisy to carry an offset over seconds, so
// none is added (without a steering model the turn rate is held); the per-axis filters
// are then re-centred on that prediction, their covariance grown over the gap. Without the
// turn model (low speed, not converged) the per-axis filters predict at constant rate (a
// turn's acceleration does not last seconds). The convergence count is kept: no
// kInitializing after a bridged gap. Re-initialisation (counted in `resets`) only when the
// gap exceeds max_gap_s, or when the first sample after a bridged gap fails the innovation
// gate although the covariance was grown over the gap (`lost`: the prediction is lost).
// See docs/estimation.md "Gaps".
//
// update() is noexcept and allocation-free. Bad samples (NaN, out of range, stamp not
// strictly increasing) are counted by reason and never reach the filter; they do not move
// its time line either (their output is the prediction to their stamp, computed aside; the
// next good sample predicts over the whole interval), so bad samples with any stamp cannot
// make the good ones that follow look stale.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>

namespace kite::estimation {

// One measurement of the line-angle sensors and the winch encoder.
struct MeasurementSample {
  std::uint64_t stamp_ns = 0;  // [ns] acquisition stamp (sensor_acquisition clock)
  std::uint64_t seq = 0;       // [-] sequence number; gaps count as missing samples
  double theta = 0.0;          // [rad] elevation from the ground plane towards the kite
  double phi = 0.0;            // [rad] azimuth from the wind direction e_x
  double r = 0.0;              // [m] line length
  bool theta_valid = true;     // [-] upstream validity flags (Measurement.*_valid)
  bool phi_valid = true;
  bool r_valid = true;
};

enum class EstimateStatus : std::uint8_t {
  kInitializing,  // fewer than `settings.converge_samples` accepted: do not steer on it
  kOk,            // converged, last sample accepted, heading defined
  kDegraded,      // converged, but predicted through a rejected/missing sample or heading held
  kInvalid        // nothing accepted yet, or the last gap exceeded max_gap_s (filter reset)
};

const char* to_string(EstimateStatus s);

// Counters of the estimator; monotonically increasing since construction or reset().
struct EstimatorCounters {
  std::uint64_t accepted = 0;           // samples fused into the filter
  std::uint64_t rejected_nan = 0;       // theta, phi or r not finite, or flagged invalid
  std::uint64_t rejected_range = 0;     // a value outside the configured range
  std::uint64_t rejected_stamp = 0;     // stamp not strictly after the last accepted stamp
  std::uint64_t rejected_outlier = 0;   // innovation beyond the gate
  std::uint64_t missing = 0;            // samples missing according to the sequence number
  std::uint64_t resets = 0;             // filter restarts (gap > max_gap_s, lost, outliers)
  std::uint64_t bridged = 0;            // gaps > kBridgeFromS bridged by prediction
  std::uint64_t lost = 0;               // restarts: the sample after a bridged gap failed the gate
  std::uint64_t turn_model_starts = 0;  // heading turn-model (re)starts
  std::uint64_t turn_model_drops = 0;   // turn model dropped (low speed / inconsistent)
};

struct KiteStateEstimate {
  std::uint64_t stamp_ns = 0;   // [ns] stamp of the last sample handled (accepted or not)
  std::uint64_t seq = 0;        // [-] its sequence number
  double theta = 0.0;           // [rad] elevation
  double phi = 0.0;             // [rad] azimuth
  double r = 0.0;               // [m] line length
  double theta_dot = 0.0;       // [rad/s]
  double phi_dot = 0.0;         // [rad/s]
  double r_dot = 0.0;           // [m/s] reel-out speed
  double theta_ddot = 0.0;      // [rad/s^2]
  double phi_ddot = 0.0;        // [rad/s^2]
  double gamma = 0.0;           // [rad] heading, eq. (2), (-pi, pi], 0 towards the zenith
  double gamma_dot = 0.0;       // [rad/s] heading rate (the left side of eq. 3a)
  double v_theta_phi = 0.0;     // [m/s] tangential speed
  double gamma_std = 0.0;       // [rad] 1-sigma heading uncertainty from the rate covariance
  double heading_weight = 0.0;  // [-] 1 = heading from the rates, 0 = held (low speed)
  float quality = 0.0F;         // [-] 0 (useless) .. 1 (best)
  EstimateStatus status = EstimateStatus::kInvalid;
  bool last_sample_accepted = false;
  bool turn_model_active = false;  // heading and rates from the turn-model EKF
  EstimatorCounters counters;
};

struct EstimatorSettings {
  // Measurement noise, 1 sigma, including quantisation (step/sqrt(12)).
  double sigma_theta = 0.002;  // [rad]
  double sigma_phi = 0.002;    // [rad]
  double sigma_r = 0.05;       // [m]
  // Process noise spectral densities: white jerk for the angles [rad^2/s^5], white
  // acceleration for r [m^2/s^3].
  double q_angle = 0.03;
  double q_r = 0.01;
  // Valid measurement ranges; anything outside is rejected and counted.
  double theta_min = -0.2;  // [rad] slightly below the ground plane (sensor offset)
  double theta_max = 1.6;   // [rad] just beyond the zenith
  double phi_min = -1.6;    // [rad]
  double phi_max = 1.6;     // [rad]
  double r_min = 1.0;       // [m]
  double r_max = 2000.0;    // [m]
  // Innovation gate [sigma of the innovation]; 0 disables it. A rejected innovation is
  // counted; `max_consecutive_outliers` of them in a row restart the filter at the sample.
  double innovation_gate = 8.0;
  int max_consecutive_outliers = 10;
  // Gaps between accepted stamps up to this are bridged by prediction (no restart, no
  // kInitializing); a longer gap restarts the filter at the new sample.
  double max_gap_s = 6.0;  // [s]
  // Heading: below omega_hold the heading is held, above omega_full it is taken from the
  // rates, linearly blended in between. omega = sqrt(theta_dot^2 + cos^2 theta phi_dot^2).
  double omega_hold = 0.01;  // [rad/s] (0.25 m/s at 25 m line ... 2 m/s at 200 m)
  double omega_full = 0.03;  // [rad/s]
  // Turn-model EKF for the heading (false: heading from the per-axis rates, eq. 2).
  bool use_turn_model = true;
  double q_turn = 1.0;       // [rad^2/s^5] white noise density driving gamma_ddot
  double q_speed = 1e-3;     // [rad^2/s^3] white noise density driving omega
  double q_position = 1e-8;  // [rad^2/s] model error on theta, phi
  // Over a bridged gap the turn rate comes from eq. (3a) and the steering; its error (K, t_d,
  // commands not seen) is a random walk of this density instead of the white jerk q_turn.
  double q_bridge = 2e-3;  // [rad^2/s^3]
  // The turn model is dropped when the running mean of its normalised innovation squared
  // (2 measurements, expected 2) exceeds this.
  double turn_nis_limit = 8.0;
  // Accepted samples after (re)start before the status leaves kInitializing.
  int converge_samples = 50;

  // Empty when fine, otherwise names the field and its allowed range.
  std::string validate() const;
};

class StateEstimator {
 public:
  // Gaps longer than this (5 nominal samples) are bridged with the steering model; shorter
  // ones are one plain prediction over the stamp difference.
  static constexpr double kBridgeFromS = 0.05;  // [s]
  static constexpr double kBridgeStepS = 0.01;  // [s] step of the prediction over a gap
  // Steering history kept for the dead time (2.56 s at 100 Hz, above any t_d of the grid).
  static constexpr int kDeltaHistory = 256;

  // Settings must be valid (validate() empty); an invalid setting is a caller bug.
  explicit StateEstimator(const EstimatorSettings& settings = {});

  // Fuses one sample and returns the updated estimate (also when the sample is rejected:
  // then the estimate is the prediction to its stamp, status degraded, without moving the
  // filter's time line).
  // delta: the steering input [m] applied since the previous sample (NaN: unknown, 0 used).
  const KiteStateEstimate& update(const MeasurementSample& m,
                                  double delta = std::numeric_limits<double>::quiet_NaN()) noexcept;

  // Eq. (3a) for the prediction over gaps: gamma_dot = K delta(t - t_d). Before any call
  // K = 0: the turn rate is held over a gap.
  void set_steering_model(double K, double t_d) noexcept;

  const KiteStateEstimate& estimate() const noexcept { return est_; }
  const EstimatorSettings& settings() const noexcept { return settings_; }
  // Forgets the state, keeps the counters.
  void reset() noexcept;

 private:
  using Vec3 = Eigen::Matrix<double, 3, 1>;
  using Mat3 = Eigen::Matrix<double, 3, 3>;
  using Vec2 = Eigen::Matrix<double, 2, 1>;
  using Mat2 = Eigen::Matrix<double, 2, 2>;

  void start(const MeasurementSample& m) noexcept;
  void predict(double dt) noexcept;
  // Prediction from the last accepted stamp to to_ns (plain or bridged, see the header).
  void propagate(std::uint64_t to_ns) noexcept;
  double delta_at(std::int64_t t_ns) const noexcept;
  bool gate(const MeasurementSample& m) const noexcept;
  void correct(const MeasurementSample& m) noexcept;
  void publish(const MeasurementSample& m, bool accepted) noexcept;
  void turn_start() noexcept;
  void turn_predict(double dt, double q_jerk) noexcept;
  void turn_correct(const MeasurementSample& m) noexcept;
  void turn_supervise() noexcept;
  void heading_from_rates(double cos_theta, double sin_theta) noexcept;

  EstimatorSettings settings_;
  // Per-axis filters: x = (value, rate, acceleration) for theta and phi, (value, rate) for r.
  Vec3 x_theta_ = Vec3::Zero(), x_phi_ = Vec3::Zero();
  Mat3 p_theta_ = Mat3::Zero(), p_phi_ = Mat3::Zero();
  // Turn model: x = (theta, phi, gamma, gamma_dot, gamma_ddot, omega).
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  Vec6 x_turn_ = Vec6::Zero();
  Mat6 p_turn_ = Mat6::Zero();
  bool turn_active_ = false;
  double turn_nis_mean_ = 2.0;
  Vec2 x_r_ = Vec2::Zero();
  Mat2 p_r_ = Mat2::Zero();
  bool started_ = false;
  std::uint64_t last_stamp_ns_ = 0;  // last accepted stamp
  std::uint64_t last_seq_ = 0;       // last seen sequence number
  bool seen_seq_ = false;
  int samples_since_start_ = 0;
  int consecutive_outliers_ = 0;
  double gamma_held_ = 0.0;
  bool after_bridge_ = false;  // the next accepted sample is the first after a bridged gap
  // Steering model and history: delta_[i] applied over (stamp_[i-1], stamp_[i]].
  double steer_K_ = 0.0, steer_td_ = 0.0;
  std::uint64_t delta_stamp_[kDeltaHistory] = {};
  double delta_[kDeltaHistory] = {};
  int delta_head_ = 0, delta_n_ = 0;
  KiteStateEstimate est_;
};

}  // namespace kite::estimation
