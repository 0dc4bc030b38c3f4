#include "hwlink/link_settings.hpp"

#include <cmath>
#include <sstream>

namespace kite::hwlink {

namespace {

std::string number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

std::string LinkSettings::validate() const {
  std::string e;
  auto add = [&e](const std::string& msg) {
    if (!e.empty()) e += "; ";
    e += msg;
  };
  for_each_setting(*this, [&](const SettingSpec& spec, const auto& v) {
    const double x = static_cast<double>(v);
    if (!(x >= spec.min && x <= spec.max)) {
      add(std::string(spec.key) + " = " + number(x) + ": must be in [" + number(spec.min) + ", " +
          number(spec.max) + "] " + spec.unit);
    }
  });
  if (!(frame_period_s > 0.0 && std::isfinite(frame_period_s))) {
    add("frame_period_s = " + number(frame_period_s) + ": must be > 0 s");
    return e;
  }
  if (e.empty() && max_gap_s < 2.0 * frame_period_s) {
    add("max_gap_s = " + number(max_gap_s) + ": must be >= 2 frame periods (" +
        number(2.0 * frame_period_s) + " s)");
  }
  if (e.empty() && clock_tolerance_s < frame_period_s) {
    add("clock_tolerance_s = " + number(clock_tolerance_s) + ": must be >= one frame period (" +
        number(frame_period_s) + " s)");
  }
  if (e.empty() && clock_tolerance_s >= max_gap_s) {
    add("clock_tolerance_s = " + number(clock_tolerance_s) +
        ": must be < max_gap_s = " + number(max_gap_s));
  }
  return e;
}

std::uint32_t LinkSettings::max_step_frames() const {
  return static_cast<std::uint32_t>(std::ceil(max_gap_s / frame_period_s - 1e-9));
}

}  // namespace kite::hwlink
