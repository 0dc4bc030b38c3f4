// The declaration of a setting: key, unit and allowed range, written once beside the
// settings struct of the library that owns it. The default is the field's initialiser.
//
// A library declares its settings with one function template beside the struct:
//   template <class F>
//   void for_each_param(MpcSettings& s, F&& f) {  // a plain overload, not a template on S
//     f(param::open_closed("ts", 0.0, 1.0, "s"), s.ts);
//     f(param::flag("warm_start"), s.ipm.warm_start);
//   }
// and derives its validate() from it (param::check(*this, "prefix") plus the rules between
// fields). The config binds the same declaration generically (config/param_binder.hpp):
// adding a key is one line in for_each_param (and its default in config/default.yaml).
//
// Fields may be double, int, bool, a fixed-size list of doubles (std::array, an Eigen
// vector: every element in the range), an enum (param::Names<E> lists its spellings) or
// std::string (no range). Header-only, no dependency: no library links the config for it.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <type_traits>
#include <utility>

namespace kite::param {

inline constexpr double kInf = HUGE_VAL;

// One declared key. The range is [min, max] with either end open; +/-kInf: no bound.
struct Spec {
  const char* key;
  const char* unit;  // printed after the range ("s", "rad", "" for none)
  double min;
  double max;
  bool min_open;
  bool max_open;
};

constexpr Spec closed(const char* key, double lo, double hi, const char* unit = "") {
  return Spec{key, unit, lo, hi, false, false};
}
constexpr Spec open(const char* key, double lo, double hi, const char* unit = "") {
  return Spec{key, unit, lo, hi, true, true};
}
constexpr Spec closed_open(const char* key, double lo, double hi, const char* unit = "") {
  return Spec{key, unit, lo, hi, false, true};
}
constexpr Spec open_closed(const char* key, double lo, double hi, const char* unit = "") {
  return Spec{key, unit, lo, hi, true, false};
}
constexpr Spec positive(const char* key, const char* unit = "") {
  return Spec{key, unit, 0.0, kInf, true, false};
}
constexpr Spec non_negative(const char* key, const char* unit = "") {
  return Spec{key, unit, 0.0, kInf, false, false};
}
constexpr Spec at_least(const char* key, double lo, const char* unit = "") {
  return Spec{key, unit, lo, kInf, false, false};
}
constexpr Spec any(const char* key, const char* unit = "") {
  return Spec{key, unit, -kInf, kInf, false, false};
}
// A bool or a string: no range.
constexpr Spec flag(const char* key) { return Spec{key, "", -kInf, kInf, false, false}; }

// The spellings of an enum key: Names<Mode>{spec, {{"fixed", Mode::kFixed}, ...}}.
template <class E, std::size_t N>
struct Names {
  Spec spec;
  std::pair<const char*, E> names[N];
};

inline bool has_min(const Spec& s) { return s.min != -kInf; }
inline bool has_max(const Spec& s) { return s.max != kInf; }

// Finite and inside the range.
inline bool contains(const Spec& s, double v) {
  if (!std::isfinite(v)) return false;
  const bool lo = s.min_open ? v > s.min : v >= s.min;
  const bool hi = s.max_open ? v < s.max : v <= s.max;
  return lo && hi;
}

// Shortest decimal form that reads back to the same double ("0.01", "1e+05").
inline std::string format_number(double v) {
  char buf[32];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof(buf), "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// "[1, 128] steps", "> 0 s", "any finite number rad".
inline std::string describe(const Spec& s) {
  std::string out;
  if (has_min(s) && has_max(s)) {
    out = std::string(s.min_open ? "(" : "[") + format_number(s.min) + ", " + format_number(s.max) +
          (s.max_open ? ")" : "]");
  } else if (has_min(s)) {
    out = std::string(s.min_open ? "> " : ">= ") + format_number(s.min);
  } else if (has_max(s)) {
    out = std::string(s.max_open ? "< " : "<= ") + format_number(s.max);
  } else {
    out = "any finite number";
  }
  if (s.unit[0] != '\0') out += std::string(" ") + s.unit;
  return out;
}

// The one message of a value outside its range: "<key> = <value>: must be <allowed>", used
// by every settings struct's validate() (keys relative to the struct, or with a prefix).
inline std::string range_error(const std::string& key, double value, const std::string& allowed) {
  return key + " = " + format_number(value) + ": must be " + allowed;
}

namespace detail {

template <class T, class = void>
struct IsList : std::false_type {};
template <class T>
struct IsList<T, std::void_t<decltype(std::declval<T&>()[0]), decltype(std::declval<T&>().size())>>
    : std::true_type {};

std::string join(const char* prefix, const char* key);

// Records the first field outside its declared range.
struct Checker {
  const char* prefix;
  std::string* error;
  void operator()(const Spec& s, double& v) const {
    if (error->empty() && !contains(s, v)) {
      *error = range_error(join(prefix, s.key), v, describe(s));
    }
  }
  void operator()(const Spec& s, int& v) const {
    if (error->empty() && !contains(s, v)) {
      *error = range_error(join(prefix, s.key), v, describe(s));
    }
  }
  void operator()(const Spec&, bool&) const {}
  void operator()(const Spec&, std::string&) const {}
  template <class E, std::size_t N>
  void operator()(const Names<E, N>&, E&) const {}
  template <class V, std::enable_if_t<IsList<V>::value, int> = 0>
  void operator()(const Spec& s, V& v) const {
    for (int i = 0; i < static_cast<int>(v.size()); ++i) {
      if (error->empty() && !contains(s, v[i])) {
        *error =
            range_error(join(prefix, s.key) + "[" + std::to_string(i) + "]", v[i], describe(s));
      }
    }
  }
};

inline std::string join(const char* prefix, const char* key) {
  if (prefix == nullptr || prefix[0] == '\0') return key;
  return std::string(prefix) + "." + key;
}

}  // namespace detail

// The first declared field of `s` outside its range, as range_error(prefix.key, ...); empty
// when every field is inside. for_each_param(s, f) is found by argument-dependent lookup.
template <class S>
std::string check(const S& s, const char* prefix = "") {
  std::string error;
  S copy = s;  // for_each_param hands out mutable references
  for_each_param(copy, detail::Checker{prefix, &error});
  return error;
}

}  // namespace kite::param
