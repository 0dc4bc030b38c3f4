#include "svc_common/core_settings.hpp"

namespace kite::svc {

CoreSettings core_settings(const config::SystemConfig& c) {
  CoreSettings s;
  s.estimator = c.estimator;
  s.identifier = c.identifier_settings();
  s.planner = c.planner_settings();
  s.robust = c.robust_settings();
  s.cascade = c.cascade_settings();
  s.mpc = c.mpc_settings();
  s.smith = c.smith_settings();
  return s;
}

}  // namespace kite::svc
