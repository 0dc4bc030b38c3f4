// Binds a settings struct generically from its declaration (param/param.hpp): every field
// that for_each_param(settings, f) hands out is read from `prefix.key` with the declared
// range and unit, so the binder, validate() and the default cannot disagree.
//   bind_params(r, "mpc", &config.mpc);   // then r.add_validation("mpc", config.mpc.validate())
#pragma once

#include "config/config_reader.hpp"
#include "param/param.hpp"

#include <array>
#include <climits>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

namespace kite::config {

inline Range<double> to_range(const param::Spec& s) {
  Range<double> r;
  if (param::has_min(s)) r.min = s.min;
  if (param::has_max(s)) r.max = s.max;
  r.min_open = param::has_min(s) && s.min_open;
  r.max_open = param::has_max(s) && s.max_open;
  return r;
}

// Integer keys: an open end moves to the next integer.
inline Range<int> to_int_range(const param::Spec& s) {
  Range<int> r;
  if (param::has_min(s)) r.min = static_cast<int>(std::ceil(s.min)) + (s.min_open ? 1 : 0);
  if (param::has_max(s)) r.max = static_cast<int>(std::floor(s.max)) - (s.max_open ? 1 : 0);
  return r;
}

struct ParamBinder {
  ConfigReader& r;
  std::string prefix;

  std::string key(const param::Spec& s) const { return join_key(prefix, s.key); }
  void operator()(const param::Spec& s, double& v) const { r.get(key(s), &v, to_range(s), s.unit); }
  void operator()(const param::Spec& s, int& v) const {
    r.get(key(s), &v, to_int_range(s), s.unit);
  }
  void operator()(const param::Spec& s, bool& v) const { r.get(key(s), &v); }
  void operator()(const param::Spec& s, std::string& v) const { r.get(key(s), &v); }
  template <class E, std::size_t N>
  void operator()(const param::Names<E, N>& n, E& v) const {
    std::vector<std::pair<std::string, E>> names;
    for (const auto& p : n.names) names.emplace_back(p.first, p.second);
    r.get_enum(key(n.spec), &v, names);
  }
  // A fixed-size list of doubles (std::array, an Eigen vector).
  template <class V, std::enable_if_t<param::detail::IsList<V>::value, int> = 0>
  void operator()(const param::Spec& s, V& v) const {
    std::vector<double> x;
    x.reserve(static_cast<std::size_t>(v.size()));
    for (int i = 0; i < static_cast<int>(v.size()); ++i) x.push_back(v[i]);
    const std::size_t n = x.size();
    if (r.get(key(s), &x, SizeRange{n, n}, to_range(s), s.unit) && x.size() == n) {
      for (std::size_t i = 0; i < n; ++i) v[static_cast<int>(i)] = x[i];
    }
  }
};

// Reads every declared field of *settings under prefix (for_each_param by ADL).
template <class S>
void bind_params(ConfigReader& r, const std::string& prefix, S* settings) {
  for_each_param(*settings, ParamBinder{r, prefix});
}

}  // namespace kite::config
