// Planner core (service `path_planner`): on a model/parameters update, the robust analysis of
// the Smith predictor (paper section 2.2, appendix A) and the figure-of-eight reference
// (sections 2.1, 3.2).
//
// step(params):
//  0. cautious start (CascadeSettings::cautious_start): while params.valid is false (no
//     accepted identification) the uncertainty of the robust analysis is the whole plausible
//     range (cautious_model()), not dK_rel, dtd_rel of the robust settings.
//  1. C0: policy kRobustStabilityMax: c0_margin x the largest C0 with robust stability
//     (|W_m T0| < 1 for dK_rel, dtd_rel uncertainty), then l_r = the largest satisfying (9);
//     policy kMaximiseLr: the robustly stable C0 maximising l_r of (9). l_r capped at l_r_max.
//  2. the path: planner::plan_adaptive with rate bound path_rate_fraction x l_r; omega* for the
//     width path_width_rad: planner::omega_for_width at the first plan, then rescaled from the
//     last plan (width ~ (v/r)/omega*: one plan per update instead of ~20), unless the path
//     would turn faster than the rate bound.
//  3. outputs TrackingLimitsMsg and ReferencePathMsg with path_id + 1.
// The headings of the recent N are kept across updates (planner::ShapeCache: bit-identical,
// ~6 amplitude roots per update saved); an update with the K, t_d of the previous one (v, r
// only, after a rejected fit) reuses its limits (the robust analysis depends on K, t_d only).
// On failure (limits below l_r_min, path refused) the previous path/limits stay in force and
// the output says why (error).
// Input trust: every model/parameters sample passes an InputGuard (stamp, sequence; rx_ns the
// shell's monotonic receive time, 0 unknown) and model_params_error (input_checks.hpp); a
// rejected one changes nothing, says why in error and is counted (input_guard()). The
// configured initial guess (update_count 0, stamp 0) bypasses the stamp rule. Allocates (not on the
// 10 ms path). Deterministic.
#pragma once

#include "cascade/cascade_settings.hpp"
#include "cascade/messages.hpp"
#include "guard/input_guard.hpp"
#include "planner/figure_eight.hpp"
#include "robust/robust_analysis.hpp"

#include <string>

namespace kite::cascade {

struct PlannerOutput {
  bool limits_updated = false;
  bool path_updated = false;
  std::string error;  // why an update was not produced ("" when both were)
  TrackingLimitsMsg limits;
  ReferencePathMsg path;
};

class PlannerCore {
 public:
  // `robust`: dK_rel, dtd_rel, b_e, l_m (K, t_d, C0 are set per update).
  PlannerCore(const planner::PlannerSettings& planner, const robust::RobustSettings& robust,
              const robust::GridSettings& grid, const CascadeSettings& cascade);

  const PlannerOutput& step(const ModelParametersMsg& params, std::uint64_t rx_ns = 0);
  const guard::InputGuard& input_guard() const { return guard_; }

  const PlannerOutput& output() const { return out_; }

 private:
  planner::PlannerSettings planner_;
  robust::RobustSettings robust_;
  robust::GridSettings grid_;
  CascadeSettings cascade_;
  std::uint32_t next_id_ = 1;
  // The last plan, to rescale omega* for the width without iterating (the size ~ (v/r)/omega*).
  bool have_plan_ = false;
  double last_omega_ = 0.0, last_vr_ = 0.0, last_width_ = 0.0;
  // Computes the tracking limits for p.K, p.t_d into the cache below (header left unset,
  // valid = false and limits_error_ set when they cannot be found).
  // `cautious`: the cautious start (CascadeSettings::cautious_start, no accepted
  // identification yet): dK_rel, dtd_rel of cautious_model() instead of the robust settings'.
  void update_limits(const model::ModelParams& p, bool cautious);
  // The limits of the last update and the K, t_d they were computed for.
  bool have_limits_ = false;
  bool limits_cautious_ = false;
  double limits_K_ = 0.0, limits_t_d_ = 0.0;
  TrackingLimitsMsg limits_cache_;
  std::string limits_error_;
  // Headings of the recent point counts N (they do not depend on the model parameters).
  planner::ShapeCache shapes_;
  PlannerOutput out_;
  guard::InputGuard guard_;
};

}  // namespace kite::cascade
