// PlannerSettings::validate apart from the planner, so that a program that only validates
// settings (the config) does not link the path planner.
#include "planner/figure_eight.hpp"

#include <cmath>

namespace kite::planner {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool finite(double x) { return std::isfinite(x); }

using param::range_error;

}  // namespace

std::string PlannerSettings::validate() const {
  if (!finite(ts) || ts <= 0.0 || ts > 1.0) return range_error("ts", ts, "(0, 1] s");
  if (std::string e = param::check(*this); !e.empty()) return e;
  if (!finite(l_m) || l_m <= 0.5 * kPi || l_m >= kPi) {
    return range_error("l_m", l_m, "(pi/2, pi) rad");
  }
  if (theta_max <= theta_min) return range_error("theta_max", theta_max, "> theta_min");
  if (theta_c <= theta_min || theta_c >= theta_max) {
    return range_error("theta_c", theta_c, "(theta_min, theta_max) rad");
  }
  if (phi_max <= phi_min) return range_error("phi_max", phi_max, "> phi_min");
  if (phi_c <= phi_min || phi_c >= phi_max) {
    return range_error("phi_c", phi_c, "(phi_min, phi_max) rad");
  }
  const double n = 2.0 * kPi / (omega * ts);
  if (n < 8.0 || n > max_points) {
    return range_error("omega", omega, "such that 8 <= 2 pi/(omega ts) <= max_points");
  }
  return {};
}

}  // namespace kite::planner
