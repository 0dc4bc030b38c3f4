#include "mpc/mpc_settings.hpp"

#include <cmath>

namespace kite::mpc {
namespace {

std::string bad(const char* field, double value, const char* range) {
  return param::range_error(std::string("mpc.") + field, value, range);
}

bool pos(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

std::string MpcSettings::validate() const {
  if (!pos(ts) || ts > 1.0) return bad("ts", ts, "in (0, 1] s");
  if (std::string e = param::check(*this, "mpc"); !e.empty()) return e;
  if (!(theta_max > theta_min)) {
    return bad("theta_max_rad", theta_max,
               ("> mpc.theta_min_rad = " + param::format_number(theta_min)).c_str());
  }
  if (!(phi_max > phi_min)) {
    return bad("phi_max_rad", phi_max,
               ("> mpc.phi_min_rad = " + param::format_number(phi_min)).c_str());
  }
  if (!std::isfinite(s_linear) || s_linear < 0.0) return bad("s_linear", s_linear, ">= 0");
  if (!pos(l_r)) return bad("l_r", l_r, "> 0 rad/s");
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
