// The IDL texts of idl/*.idl, bundled (includes inlined) and embedded at build time by
// kite_idl_embed: the omgidl Schema data of the recordings (docs/mcap.md).
#pragma once

#include <string>

namespace kite::recorder {

// Self-contained IDL text of `file` (e.g. "kite_state.idl"), nullptr if not embedded.
const char* embedded_idl(const std::string& file);

// The IDL file that defines a project type: "kite_msgs::KiteState" -> "kite_state.idl".
// nullptr for an unknown type.
inline const char* idl_file_of(const std::string& type_name) {
  struct Entry {
    const char* type;
    const char* file;
  };
  static const Entry kTable[] = {
      {"kite_msgs::Measurement", "measurement.idl"},
      {"kite_msgs::KiteState", "kite_state.idl"},
      {"kite_msgs::ModelParameters", "model_parameters.idl"},
      {"kite_msgs::ReferencePath", "reference_path.idl"},
      {"kite_msgs::TrackingLimits", "tracking_limits.idl"},
      {"kite_msgs::HeadingCommand", "heading_command.idl"},
      {"kite_msgs::SteeringCommand", "steering_command.idl"},
      {"kite_msgs::HoldPlan", "hold_plan.idl"},
      {"kite_msgs::SimTruth", "sim_truth.idl"},
      {"kite_msgs::Health", "health.idl"},
      {"kite_msgs::OwnershipRequest", "ownership.idl"},
  };
  for (const Entry& e : kTable) {
    if (type_name == e.type) return e.file;
  }
  return nullptr;
}

}  // namespace kite::recorder
