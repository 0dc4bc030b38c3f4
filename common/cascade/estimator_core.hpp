// Estimator core (service `estimator`): state estimation and online identification.
//
// step(): input a measurement sample (kite/measurement) and the steering delta [m] applied
// since the previous sample (the latest steering/command); output the state estimate
// (kite/state) and, when the identifier accepts a fit (twice per figure-of-eight cycle,
// at the azimuth crossings), a model/parameters update. The identifier sample of stamp k-1
// is completed with the delta applied over [k-1, k], so the pairing is exact whatever the
// latency of the steering command.
// Before the first identification the parameters are CascadeSettings::initial (valid false).
// A rejected fit (delay not identifiable) still updates v and r (window means of the estimates)
// with the last accepted K, t_d, so that the planner follows the line length.
// cascade.adapt = false (ablation): parameters stay at the initial guess.
// Gaps: bridged by the state estimator's prediction with the identified K, t_d and the
// deltas of step() (StateEstimator, "Gaps"); the identifier leaves them out of its fits.
// Input trust (guard::InputGuard, docs/services.md "Input guard"): every measurement's stamp
// and sequence number are checked first (rx_ns: the receive time on the shell's monotonic
// clock, 0 when unknown); a future, stale or jumping sample is rejected and counted, and so
// is one with a NaN, flagged or out-of-range field (ranges: EstimatorSettings). A rejected
// sample gives no kite/state sample (state_published false) and leaves the stream reference
// where it was, so the next good sample is accepted. A new epoch of the stream (the sender
// restarted: InputGuard kNewEpoch) restarts the filter and the identifier's window; the
// identified parameters stay.
// Allocation-free, noexcept, time from the stamps only.
#pragma once

#include "cascade/cascade_settings.hpp"
#include "cascade/messages.hpp"
#include "estimation/identifier.hpp"
#include "estimation/state_estimator.hpp"
#include "guard/input_guard.hpp"

namespace kite::cascade {

struct EstimatorOutput {
  KiteStateMsg state;            // kite/state of this sample (when state_published)
  bool state_published = false;  // false: the sample was rejected, nothing to publish
  bool params_updated = false;   // a new model/parameters sample this step
  ModelParametersMsg params;     // latest parameters (initial guess until the first update)
  estimation::IdentifierEvent event = estimation::IdentifierEvent::kNone;
};

class EstimatorCore {
 public:
  // Settings must validate (the config loader checks them).
  EstimatorCore(const estimation::EstimatorSettings& est, const estimation::IdentifierSettings& id,
                const CascadeSettings& cascade);

  const EstimatorOutput& step(const MeasurementMsg& m, double delta_applied,
                              std::uint64_t rx_ns = 0) noexcept;

  const EstimatorOutput& output() const noexcept { return out_; }
  // The model/parameters sample to publish at start (initial guess, update_count 0).
  ModelParametersMsg initial_parameters() const noexcept;
  const estimation::StateEstimator& estimator() const noexcept { return est_; }
  const estimation::OnlineIdentifier& identifier() const noexcept { return id_; }
  // kite/measurement samples rejected, by reason (stamp/sequence and field checks).
  const guard::InputGuard& input_guard() const noexcept { return guard_; }
  // The guard of kite/measurement: 100 Hz stream, stamps of the system's clock.
  static guard::GuardSettings measurement_guard();

 private:
  CascadeSettings cascade_;
  estimation::StateEstimator est_;
  estimation::OnlineIdentifier id_;
  guard::InputGuard guard_;
  estimation::KiteStateEstimate prev_;
  bool have_prev_ = false;
  EstimatorOutput out_;
};

}  // namespace kite::cascade
