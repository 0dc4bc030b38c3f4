// IpmSettings::validate apart from the solver, so that a program that only validates settings
// (the config) does not link the solver's instantiations.
#include "qp/ipm_settings.hpp"

namespace kite::qp {

std::string IpmSettings::validate() const {
  if (max_iterations < 1 || max_iterations > 1000) return "max_iterations must be in [1, 1000]";
  if (!(tol_primal > 0.0 && tol_primal < 1.0)) return "tol_primal must be in (0, 1)";
  if (!(tol_dual > 0.0 && tol_dual < 1.0)) return "tol_dual must be in (0, 1)";
  if (!(tol_gap > 0.0 && tol_gap < 1.0)) return "tol_gap must be in (0, 1)";
  if (!(step_fraction >= 0.5 && step_fraction < 1.0)) return "step_fraction must be in [0.5, 1)";
  if (!(init_slack > 0.0 && init_slack < 1e6)) return "init_slack must be in (0, 1e6)";
  if (!(init_dual > 0.0 && init_dual < 1e6)) return "init_dual must be in (0, 1e6)";
  if (!(warm_floor > 0.0 && warm_floor < 1e6)) return "warm_floor must be in (0, 1e6)";
  if (!(warm_mu >= 0.0 && warm_mu < 1e6)) return "warm_mu must be in [0, 1e6)";
  if (warm_max_iterations < 1 || warm_max_iterations > 1000) {
    return "warm_max_iterations must be in [1, 1000]";
  }
  if (!(warm_min_step >= 0.0 && warm_min_step < 1.0)) return "warm_min_step must be in [0, 1)";
  return "";
}

}  // namespace kite::qp
