// Range checks of numeric command-line options, for CLI11's ->check(): a value outside the
// allowed interval is a command-line error naming the option ("--duration: -5 is not a
// finite number in [0, 86400] s"), exit 2 before anything starts (DESIGN rule 5).
//
//   app.add_option("--duration", d, "flight duration [s]")->check(kite::cli::finite_range(0, 86400,
//   "s"));
//
// CLI::Range alone is not enough for floating-point options: every comparison with NaN is
// false, so `--rate nan` passed it. Integer options keep CLI::Range (a non-integer, or a
// negative value for an unsigned option, does not convert and is refused by CLI11).
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace kite::cli {

// Finite and within [lo, hi] (inclusive); `unit` is only printed.
inline CLI::Validator finite_range(double lo, double hi, const std::string& unit = "") {
  auto fmt = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%g", v);
    return std::string(buf);
  };
  const std::string allowed =
      "[" + fmt(lo) + ", " + fmt(hi) + "]" + (unit.empty() ? "" : " " + unit);
  CLI::Validator v(
      [lo, hi, allowed](std::string& input) -> std::string {
        double x = 0.0;
        if (!CLI::detail::lexical_cast(input, x) || !std::isfinite(x) || x < lo || x > hi) {
          return input + " is not a finite number in " + allowed;
        }
        return {};
      },
      "FLOAT in " + allowed);
  return v;
}

// A finite number >= lo (an upper bound that only guards against overflow is not a rule).
inline CLI::Validator finite_at_least(double lo, const std::string& unit = "") {
  CLI::Validator v(
      [lo, unit](std::string& input) -> std::string {
        double x = 0.0;
        if (!CLI::detail::lexical_cast(input, x) || !std::isfinite(x) || x < lo) {
          char buf[32];
          std::snprintf(buf, sizeof(buf), "%g", lo);
          return input + " is not a finite number >= " + buf + (unit.empty() ? "" : " " + unit);
        }
        return {};
      },
      "FLOAT >= " + std::to_string(lo));
  return v;
}

// A finite number > 0.
inline CLI::Validator positive(const std::string& unit = "") {
  CLI::Validator v(
      [unit](std::string& input) -> std::string {
        double x = 0.0;
        if (!CLI::detail::lexical_cast(input, x) || !std::isfinite(x) || !(x > 0.0)) {
          return input + " is not a finite number > 0" + (unit.empty() ? "" : " " + unit);
        }
        return {};
      },
      "FLOAT > 0");
  return v;
}

// Any finite number (for options whose range is checked by the core they configure, which
// names the option in its own error).
inline CLI::Validator finite() {
  return CLI::Validator(
      [](std::string& input) -> std::string {
        double x = 0.0;
        if (!CLI::detail::lexical_cast(input, x) || !std::isfinite(x)) {
          return input + " is not a finite number";
        }
        return {};
      },
      "FLOAT");
}

}  // namespace kite::cli
