// SmithSettings::validate apart from the predictor, so that a program that only validates
// settings (the config) does not link the tracking loop.
#include "tracking/smith_predictor.hpp"

#include <cmath>

namespace kite::tracking {
namespace {

bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }

using param::range_error;

}  // namespace

std::string SmithSettings::validate() const {
  if (!finite_positive(ts) || ts > 1.0) return range_error("ts", ts, "(0, 1] s");
  if (std::string e = param::check(*this); !e.empty()) return e;
  if (t_d_max / ts > 100000.0) return range_error("t_d_max", t_d_max, "<= 1e5 ts s");
  return {};
}

}  // namespace kite::tracking
