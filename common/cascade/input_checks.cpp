#include "cascade/input_checks.hpp"

#include <cmath>
#include <sstream>

namespace kite::cascade {

namespace {
std::string range(const std::string& name, double v, const char* allowed) {
  std::ostringstream o;
  o << name << " = " << v << ": must be " << allowed;
  return o.str();
}
bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }
}  // namespace

std::string model_params_error(const model::ModelParams& p, const std::string& prefix) {
  if (!in(p.K, -kMaxAbsK, kMaxAbsK) || p.K == 0.0) {
    return range(prefix + "K", p.K, "non-zero, |K| <= 50 rad/(s m)");
  }
  if (!in(p.t_d, 0.0, kMaxDeadTime)) return range(prefix + "t_d", p.t_d, "in [0, 2] s");
  if (!in(p.v, 0.0, kMaxSpeed) || p.v == 0.0) return range(prefix + "v", p.v, "in (0, 200] m/s");
  if (!in(p.r, 0.0, kMaxLineLength) || p.r == 0.0) {
    return range(prefix + "r", p.r, "in (0, 5000] m");
  }
  return {};
}

std::string state_error(const KiteStateMsg& s) {
  if (!in(s.theta, -M_PI / 2, M_PI / 2)) return range("theta", s.theta, "in [-pi/2, pi/2] rad");
  if (!in(s.phi, -M_PI, M_PI)) return range("phi", s.phi, "in [-pi, pi] rad");
  if (!in(s.gamma, -M_PI, M_PI)) return range("gamma", s.gamma, "in [-pi, pi] rad");
  if (!in(s.r, 0.0, kMaxLineLength) || s.r == 0.0) return range("r", s.r, "in (0, 5000] m");
  if (!in(s.v_theta_phi, 0.0, kMaxSpeed)) {
    return range("v_theta_phi", s.v_theta_phi, "in [0, 200] m/s");
  }
  if (!std::isfinite(s.theta_dot) || !std::isfinite(s.phi_dot) || !std::isfinite(s.r_dot)) {
    return "a rate is not finite";
  }
  if (!in(static_cast<double>(s.quality), 0.0, 1.0)) {
    return range("quality", static_cast<double>(s.quality), "in [0, 1]");
  }
  if (s.status > kEstimateInvalid) return range("status", s.status, "an ESTIMATE_* value");
  return {};
}

std::string limits_error(const TrackingLimitsMsg& l) {
  if (!l.valid) return {};
  if (!(std::isfinite(l.c0) && l.c0 != 0.0)) return range("c0", l.c0, "finite and non-zero m/rad");
  if (!(std::isfinite(l.l_r) && l.l_r > 0.0)) return range("l_r", l.l_r, "finite and > 0 rad/s");
  if (!(std::isfinite(l.l_m) && l.l_m > 0.0)) return range("l_m", l.l_m, "finite and > 0 rad");
  return {};
}

}  // namespace kite::cascade
