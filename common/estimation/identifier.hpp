// Online identification of the control-model parameters of eq. (3): the steering gain K and
// dead time t_d of (3a), gamma_dot(t) = K delta(t - t_d), and the tangential speed v_theta_phi
// and line length r of (3b), (3c) as averages over the identification window (paper sections 2
// and 4: "re-estimated twice per figure-of-eight cycle", after Wood et al. 2015a).
//
// Inputs  (update, every estimator sample, 100 Hz): IdentifierSample = the state estimate
//         (theta, phi [rad], r [m], v_theta_phi [m/s], gamma [rad]) and the steering input
//         delta [m] applied from that stamp until the next one (zero-order hold).
// Outputs (parameters()): ModelParameterEstimate {ModelParams p, quality, valid, update_count,
//         stamp} and the statistics of the last attempt.
//
// Half cycles are detected from the azimuth crossing the centre azimuth phi_c (with
// hysteresis); each crossing fits the data since the previous-but-one crossing (one cycle).
// The fit, for every candidate delay d on a grid, is the least squares of heading increments
// over a horizon L on the matching increments of the integrated, delayed steering input:
//   gamma(t_i) - gamma(t_i - L) = K [D(t_i - d) - D(t_i - L - d)] + b L,   D(t) = int delta,
// which needs no differentiation of the noisy heading. The delay with the smallest residual is
// refined by a parabola through its neighbours and K, b are re-fitted there. b absorbs a
// steering trim or a mean turn rate not caused by delta. The heading used is by default a
// zero-phase chord heading computed from the buffered (theta, phi) estimates (eq. 2 on the
// centred difference over +-m samples), so that no filter lag ends up in t_d.
// The update is rejected when the data are not informative: too few samples, too little
// steering, low speed, a poor fit (R^2), a flat residual over the delays, the best delay on the
// edge of the grid, an ill-conditioned fit or |K| out of range. See docs/estimation.md.
//
// Gaps (lost samples, stalls): a grid point whose neighbouring samples are more than
// max_bracket = 5 ts apart has neither a heading nor a known input (the zero-order hold of
// the delta across the gap is a guess), so no regression row may use it: not in its heading
// increment, and not in its delayed input increment for any candidate delay. A fit whose
// window (with the input history its delays reach back into) holds such a gap is skipped
// (kGapInWindow): the identification resumes at the first crossing whose window is clear,
// about one cycle after the gap. Single lost samples (bracket <= 5 ts) are interpolated.
// reset() forgets the buffered samples (a new epoch of the stream) and keeps the parameters.
//
// update() is noexcept and allocation-free (all buffers are allocated in the constructor); the
// fit at a crossing costs O(N) per candidate delay (N samples in the window).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "estimation/state_estimator.hpp"
#include "model/kinematics.hpp"

namespace kite::estimation {

struct IdentifierSample {
  std::uint64_t stamp_ns = 0;  // [ns] stamp of the measurement the estimate derives from
  std::uint64_t seq = 0;       // [-]
  double theta = 0.0;          // [rad] estimated elevation
  double phi = 0.0;            // [rad] estimated azimuth
  double r = 0.0;              // [m] estimated line length
  double v_theta_phi = 0.0;    // [m/s] estimated tangential speed
  double gamma = 0.0;          // [rad] estimated heading (used with HeadingSource::kEstimate)
  double delta = 0.0;          // [m] steering input applied from stamp_ns until the next sample
  bool valid = true;           // estimate usable (status ok or degraded with a defined heading)
};

// The identifier sample of a state estimate and the steering input [m] applied from its stamp
// until the next sample. Valid when the estimate is kOk or kDegraded (held headings are
// excluded by the identifier's own chord-speed test).
IdentifierSample make_identifier_sample(const KiteStateEstimate& e, double delta_applied) noexcept;

enum class HeadingSource : std::uint8_t {
  kChord,    // zero-phase chord heading from the buffered theta, phi (default: no lag)
  kEstimate  // the estimator's causal heading (includes its filter lag in t_d)
};

enum class RejectReason : std::uint8_t {
  kNone,
  kTooFewSamples,   // fewer usable regression rows than min_window_s worth
  kLowExcitation,   // std of delta below min_delta_std
  kLowSpeed,        // mean v_theta_phi below min_speed
  kIllConditioned,  // regressors (nearly) collinear
  kPoorFit,         // R^2 below min_r2
  kFlatMinimum,     // residual minimum over the delays not sharp: delay not identifiable
  kDelayAtBound,    // best delay on the edge of the candidate grid
  kGainOutOfRange,  // |K| outside [k_abs_min, k_abs_max]
  kGapInWindow      // a gap of more than 5 ts in the window: skipped
};

const char* to_string(RejectReason r);

enum class IdentifierEvent : std::uint8_t { kNone, kUpdated, kRejected };

// Diagnostics of one identification attempt.
struct IdentificationStats {
  double K = 0.0;             // [rad/(s m)] fitted gain at the best delay
  double t_d = 0.0;           // [s] best delay
  double bias = 0.0;          // [rad/s] fitted turn-rate offset b
  double r2 = 0.0;            // [-] coefficient of determination of the best fit
  double sharpness = 1.0;     // [-] best residual / median residual over the delays (small = sharp)
  double excitation = 0.0;    // [m] std of delta over the window
  double residual_rms = 0.0;  // [rad] RMS of the increment residuals
  double window_s = 0.0;      // [s] time span of the regression rows
  double mean_v = 0.0;        // [m/s]
  double mean_r = 0.0;        // [m]
  int rows = 0;               // [-] regression rows used
  int delays = 0;             // [-] candidate delays evaluated
  RejectReason reason = RejectReason::kNone;
};

struct ModelParameterEstimate {
  model::ModelParams p;             // identified values (initial values until the first update)
  double quality = 0.0;             // [-] 0..1, R^2 x (1 - sharpness) of the accepted fit
  bool valid = false;               // false until the first accepted identification
  std::uint32_t update_count = 0;   // accepted identifications since start
  std::uint32_t attempt_count = 0;  // identification attempts (accepted + rejected)
  std::uint64_t stamp_ns = 0;       // [ns] last sample of the accepted fit
  std::uint64_t seq = 0;            // [-] its sequence number
  bool last_attempt_accepted = false;
  IdentificationStats last;  // statistics of the last attempt
};

struct IdentifierSettings {
  double ts = 0.01;                  // [s] nominal sample time, step of the delay grid
  double delay_min = 0.1;            // [s] candidate delays [delay_min, delay_max]
  double delay_max = 1.2;            // [s]
  double window_max_s = 40.0;        // [s] longest fit window (one cycle must fit in it)
  double window_min_s = 3.0;         // [s] shortest fit window
  double increment_horizon_s = 0.5;  // [s] L of the heading increments
  HeadingSource heading_source = HeadingSource::kChord;
  int chord_half_span = 5;            // [samples] m of the chord heading
  double min_chord_rate = 0.02;       // [rad/s] slower chords give no heading (singularity)
  double center_azimuth = 0.0;        // [rad] phi_c of the figure-of-eight
  double crossing_hysteresis = 0.03;  // [rad]
  // > 0: phi_c follows the mean azimuth with this time constant (a figure-of-eight's mean
  // azimuth is its centre), starting from center_azimuth; 0: phi_c fixed (or set by the
  // planner through set_center_azimuth).
  double center_time_constant_s = 0.0;  // [s]
  double fallback_period_s =
      20.0;                     // [s] attempt anyway after this long without a crossing (0: never)
  bool fit_bias = true;         // fit the turn-rate offset b
  double min_delta_std = 0.02;  // [m]
  double min_speed = 3.0;       // [m/s]
  double min_r2 = 0.8;          // [-]
  double max_sharpness = 0.5;   // [-]
  double k_abs_min = 0.05;      // [rad/(s m)]
  double k_abs_max = 50.0;      // [rad/(s m)]
  model::ModelParams initial;   // reported until the first accepted identification

  std::string validate() const;
};

class OnlineIdentifier {
 public:
  // Allocates all buffers. Settings must be valid (validate() empty).
  explicit OnlineIdentifier(const IdentifierSettings& settings = {});

  // Buffers one sample; at a half-cycle crossing (or the fallback period) runs an
  // identification. Returns whether an identification was accepted, rejected or not attempted.
  IdentifierEvent update(const IdentifierSample& s) noexcept;

  // Identification over the last `window_s` seconds now, regardless of crossings.
  IdentifierEvent identify_now(double window_s) noexcept;

  const ModelParameterEstimate& parameters() const noexcept { return est_; }
  const IdentifierSettings& settings() const noexcept { return settings_; }
  void set_center_azimuth(double phi_c) noexcept { phi_c_ = phi_c; }
  // Forgets the buffered samples and the crossings; keeps the parameters and counts.
  void reset() noexcept;
  double center_azimuth() const noexcept { return phi_c_; }
  std::uint32_t crossings() const noexcept { return crossings_; }
  std::uint64_t rejected_samples() const noexcept { return rejected_samples_; }

 private:
  struct Entry {
    std::uint64_t stamp_ns;
    std::uint64_t seq;
    double theta, phi, r, v, gamma, delta;
    double chord;  // [rad] zero-phase chord heading, set when the sample m later arrives
    bool valid;
    bool chord_ok;
  };
  const Entry& at(std::size_t i) const noexcept;  // i = 0 oldest .. size_-1 newest
  IdentifierEvent identify(std::uint64_t from_stamp_ns) noexcept;
  // Least squares with the input delayed by `shift` grid steps (fractional allowed) over the
  // prepared rows; returns the residual sum of squares (infinity if ill-conditioned).
  double fit_at(double shift, double& k, double& b) const noexcept;

  IdentifierSettings settings_;
  std::vector<Entry> ring_;
  std::size_t head_ = 0, size_ = 0;
  // Scratch of the fit, sized at construction.
  // Per sample of the window: time [s], cumulative input [m s], unwrapped heading [rad], ok.
  std::vector<double> t_, d_cum_, gam_;
  std::vector<unsigned char> ok_;
  // Uniform grid: cumulative input, heading, input increment over L, invalid prefix count.
  std::vector<double> d_grid_, g_grid_, x_grid_;
  std::vector<int> grid_inv_prefix_;
  std::vector<int> grid_gap_prefix_;  // grid points in a gap (bracket > max_bracket), prefix
  // Regression rows: weight 1 on the grid points used, their heading increments (0 elsewhere),
  // the range [row_lo_, row_hi_) holding them; residual per candidate delay.
  std::vector<double> w_grid_, y_grid_, ssr_, ssr_sorted_;
  std::size_t rows_count_ = 0;
  int row_lo_ = 0, row_hi_ = 0;
  double sy_ = 0.0, syy_ = 0.0;
  int n_ = 0;    // samples copied into the scratch
  int lag_ = 0;  // L in samples
  int side_ = 0;
  double phi_c_ = 0.0;  // [rad] current centre azimuth
  std::uint32_t crossings_ = 0;
  std::uint64_t crossing_stamp_[2] = {0, 0};  // previous-but-one, previous
  std::uint64_t last_attempt_ns_ = 0;
  std::uint64_t last_stamp_ns_ = 0;
  std::uint64_t rejected_samples_ = 0;
  ModelParameterEstimate est_;
};

}  // namespace kite::estimation
