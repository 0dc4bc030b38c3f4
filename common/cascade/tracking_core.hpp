// Tracking core (service `tracking_loop`): Smith predictor (paper eq. 5) from the heading
// command to the steering delta, with the fallbacks of issue 5, every cycle.
//
// step(now, state, command): `now_ns` is the stamp of the current measurement (the clock);
// `state` the latest kite/state (nullptr: none yet), `command` the latest heading command
// (nullptr: none yet). Staleness is measured from the stamps, never the wall clock:
//  - state fresh (age <= state_timeout_s) but ESTIMATE_INITIALIZING (the estimator is alive,
//    its filter not converged yet: start-up, restart) -> STARTING: delta = 0 (neutral), the
//    predictor's input history is cleared; the header is the state's. Not a fault.
//  - state missing, older than state_timeout_s or otherwise not usable -> FAULT: delta = 0
//    (neutral), the predictor's input history is cleared.
//  - command missing or older than guidance_timeout_s -> FALLBACK: follow the last MPC plan
//    sample by sample (plan[j], j = age/Ts), after its end turn towards the safe heading
//    (the zenith) at safe_heading_rate and hold it.
//  - else NORMAL: the command's plan sample for the current stamp (plan[0] when the command
//    is of this very stamp, plan[1] when the tracking loop runs on the next sample before
//    guidance has answered), so the tracking loop never waits for guidance.
// set_limits (C0), set_params (K, t_d) take effect without a bump (SmithPredictor).
// Allocation-free, noexcept.
#pragma once

#include "cascade/cascade_settings.hpp"
#include "cascade/messages.hpp"
#include "tracking/smith_predictor.hpp"

#include <string>

namespace kite::cascade {

class TrackingCore {
 public:
  TrackingCore(const tracking::SmithSettings& smith, const CascadeSettings& cascade);

  // Rejected (returns the reason, nothing changes) when the values are invalid.
  std::string set_limits(const TrackingLimitsMsg& limits);
  std::string set_params(const ModelParametersMsg& params);

  const SteeringCommandMsg& step(std::uint64_t now_ns, const KiteStateMsg* state,
                                 const HeadingCommandMsg* command) noexcept;

  const SteeringCommandMsg& output() const noexcept { return out_; }
  const tracking::SmithPredictor& smith() const noexcept { return smith_; }

 private:
  CascadeSettings cascade_;
  tracking::SmithSettings smith_settings_;
  tracking::SmithPredictor smith_;
  tracking::SmithParams params_;
  bool in_fault_ = true;
  double gamma_fallback_ = 0.0;  // heading command of the safe fallback while turning
  bool fallback_turning_ = false;
  double last_gamma_cmd_ = 0.0;  // [rad] heading tracked in the previous cycle
  SteeringCommandMsg out_;
};

}  // namespace kite::cascade
