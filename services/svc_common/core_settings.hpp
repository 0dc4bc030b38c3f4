// The settings of every cascade core, taken from the validated system config, so that all
// services (and kite-fly) fly with the same numbers. One place: when SystemConfig grows a
// section for a core, only core_settings.cpp changes.
#pragma once

#include "cascade/cascade_settings.hpp"
#include "config/system_config.hpp"
#include "estimation/identifier.hpp"
#include "estimation/state_estimator.hpp"
#include "mpc/mpc_settings.hpp"
#include "planner/figure_eight.hpp"
#include "robust/robust_analysis.hpp"
#include "tracking/smith_predictor.hpp"

namespace kite::svc {

struct CoreSettings {
  estimation::EstimatorSettings estimator;
  estimation::IdentifierSettings identifier;
  planner::PlannerSettings planner;
  robust::RobustSettings robust;
  robust::GridSettings grid;
  cascade::CascadeSettings cascade;
  mpc::MpcSettings mpc;
  tracking::SmithSettings smith;
};

CoreSettings core_settings(const config::SystemConfig& c);

}  // namespace kite::svc
