// Test-local scenario binder (the project's loader lives in common/config): reads the
// `sim:` section of a scenario file onto SimSettings through for_each_field, so that the
// tests and kite-sim-check check that every key of the file maps 1:1 onto a field.
#pragma once

#include "sim/sim_settings.hpp"

#include <yaml-cpp/yaml.h>

#include <map>
#include <sstream>
#include <string>
#include <type_traits>

namespace kite::sim::testing {

inline void flatten(const YAML::Node& n, const std::string& prefix,
                    std::map<std::string, YAML::Node>* out) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      std::string key = prefix;
      if (!key.empty()) key += '.';
      key += k;
      flatten(kv.second, key, out);
    }
  } else {
    (*out)[prefix] = n;
  }
}

// Returns "" on success, else the first problem naming the key. *keys counts bound keys.
inline std::string load_scenario(const std::string& path, SimSettings* s, int* keys = nullptr) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const std::exception& e) {
    return path + ": " + e.what();
  }
  if (!root["sim"]) return path + ": no top-level `sim:` section";
  std::map<std::string, YAML::Node> leaves;
  flatten(root["sim"], "", &leaves);
  std::string err;
  int bound = 0;
  for_each_field(*s, [&](const char* key, auto& field) {
    auto it = leaves.find(key);
    if (it == leaves.end() || !err.empty()) return;
    try {
      field = it->second.as<std::remove_reference_t<decltype(field)>>();
      ++bound;
    } catch (const std::exception&) {
      err = path + ": sim." + key + " has the wrong type";
    }
    leaves.erase(it);
  });
  if (err.empty() && !leaves.empty()) err = path + ": unknown key sim." + leaves.begin()->first;
  if (keys != nullptr) *keys = bound;
  return err;
}

// Every field as text, for comparing two settings field by field.
inline std::map<std::string, std::string> to_text(const SimSettings& s) {
  std::map<std::string, std::string> out;
  for_each_field(s, [&](const char* key, const auto& field) {
    std::ostringstream os;
    os.precision(17);
    os << field;
    out[key] = os.str();
  });
  return out;
}

}  // namespace kite::sim::testing
