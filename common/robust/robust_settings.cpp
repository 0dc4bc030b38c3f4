// RobustSettings::validate apart from the analysis, so that a program that only validates
// settings (the config) does not link the robust analysis.
#include "robust/robust_analysis.hpp"

#include <cmath>

namespace kite::robust {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }

using param::range_error;

}  // namespace

std::string RobustSettings::validate(bool check_c0) const {
  if (!std::isfinite(K) || K == 0.0) return range_error("K", K, "finite and non-zero [rad/(s m)]");
  if (!finite_positive(t_d) || t_d > 10.0) return range_error("t_d", t_d, "(0, 10] s");
  if (std::string e = param::check(*this); !e.empty()) return e;
  if (!finite_positive(l_m) || l_m >= kPi) return range_error("l_m", l_m, "(0, pi) rad");
  if (check_c0) {
    if (!std::isfinite(C0) || C0 == 0.0) return range_error("C0", C0, "finite and non-zero m/rad");
    if (C0 * K <= 0.0) {
      return range_error("C0", C0, "the sign of K (C0 K > 0, else the nominal loop is unstable)");
    }
  }
  return {};
}

}  // namespace kite::robust
