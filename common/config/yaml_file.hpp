// The bounded YAML input of config_reader.hpp for a tool that reads its own YAML keys (e.g.
// `kite-analyze mpc --config`): a regular file of at most kMaxFileBytes, opened without
// blocking, at most kMaxDepth levels, no recursive alias, at most kMaxNodes nodes with the
// aliases expanded. yaml-cpp's YAML::LoadFile has none of these bounds.
#pragma once

#include "config/config_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <string>

namespace kite::config {

// On failure *err names `option` and `path` (or the file and the line) and says why.
bool load_yaml_file(const std::string& path, const std::string& option, YAML::Node* out,
                    ConfigError* err);

}  // namespace kite::config
