#include "mpc/mpc_settings.hpp"

#include <cmath>
#include <sstream>

namespace kite::mpc {
namespace {

std::string bad(const char* field, double value, const char* range) {
  std::ostringstream os;
  os << "mpc." << field << " = " << value << ": must be " << range;
  return os.str();
}

bool pos(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

std::string MpcSettings::validate() const {
  if (!pos(ts) || ts > 1.0) return bad("ts", ts, "in (0, 1] s");
  if (horizon < 1 || horizon > kMaxHorizon) return bad("horizon", horizon, "in [1, 128]");
  for (int i = 0; i < 2; ++i) {
    if (!pos(q(i))) return bad(i == 0 ? "q[0]" : "q[1]", q(i), "> 0");
    if (!pos(q_terminal(i))) {
      return bad(i == 0 ? "q_terminal[0]" : "q_terminal[1]", q_terminal(i), "> 0");
    }
    if (!pos(s(i))) return bad(i == 0 ? "s[0]" : "s[1]", s(i), "> 0");
    if (!pos(s_terminal(i))) {
      return bad(i == 0 ? "s_terminal[0]" : "s_terminal[1]", s_terminal(i), "> 0");
    }
  }
  if (!pos(r)) return bad("r", r, "> 0");
  if (!std::isfinite(s_linear) || s_linear < 0.0) return bad("s_linear", s_linear, ">= 0");
  if (!pos(l_m) || l_m >= M_PI) return bad("l_m", l_m, "in (0, pi) rad");
  if (!pos(l_r)) return bad("l_r", l_r, "> 0 rad/s");
  if (!std::isfinite(theta_min) || theta_min <= -M_PI / 2) {
    return bad("theta_min", theta_min, "in (-pi/2, theta_max)");
  }
  if (!std::isfinite(theta_max) || theta_max >= M_PI / 2 || theta_max <= theta_min) {
    return bad("theta_max", theta_max, "in (theta_min, pi/2)");
  }
  if (!std::isfinite(phi_min) || phi_min < -M_PI) {
    return bad("phi_min", phi_min, "in [-pi, phi_max)");
  }
  if (!std::isfinite(phi_max) || phi_max > M_PI || phi_max <= phi_min) {
    return bad("phi_max", phi_max, "in (phi_min, pi]");
  }
  if (search_back < 0 || search_back > 100000) return bad("search_back", search_back, ">= 0 steps");
  if (search_forward < 1 || search_forward > 100000) {
    return bad("search_forward", search_forward, ">= 1 steps");
  }
  if (!pos(relock_distance)) return bad("relock_distance", relock_distance, "> 0 rad");
  if (!std::isfinite(heading_weight) || heading_weight < 0.0) {
    return bad("heading_weight", heading_weight, ">= 0");
  }
  if (std::string e = ipm.validate(); !e.empty()) return "mpc.ipm: " + e;
  return {};
}

}  // namespace kite::mpc
