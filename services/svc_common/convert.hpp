// Conversion between the DDS types (idl/, kite_msgs) and the plain messages of the cascade
// cores (common/cascade/messages.hpp). Field by field, units unchanged (SI, radians).
//
// The one non-trivial mapping is the heading command's plan: the cascade carries the
// absolute commands gamma_cmd_{k+i}; the IDL carries u_opt_i = gamma_cmd_{k+i} -
// gamma*_{l+i} (deviation from the reference heading, eq. 10) and du_opt_i = Ts x rate.
// Both directions need the reference path the command was solved on (path_version).
// The per-cycle conversions do not allocate once the IDL sequences have reserved their
// bound (reserve_bounds()).
#pragma once

#include "cascade/messages.hpp"
#include "dds/messages.hpp"
#include "sim/kite_plant.hpp"
#include "tracking/hold_plan.hpp"

namespace kite::svc {

void reserve_bounds(kite_msgs::HeadingCommand& m);
void reserve_bounds(kite_msgs::ReferencePath& m);
void reserve_bounds(kite_msgs::HoldPlan& m);

void to_msg(const kite_msgs::Header& in, cascade::Header* out);
void to_idl(const cascade::Header& in, kite_msgs::Header* out);

void to_msg(const kite_msgs::Measurement& in, cascade::MeasurementMsg* out);
void to_idl(const cascade::MeasurementMsg& in, kite_msgs::Measurement* out);

void to_msg(const kite_msgs::KiteState& in, cascade::KiteStateMsg* out);
void to_idl(const cascade::KiteStateMsg& in, kite_msgs::KiteState* out);

void to_msg(const kite_msgs::ModelParameters& in, cascade::ModelParametersMsg* out);
void to_idl(const cascade::ModelParametersMsg& in, kite_msgs::ModelParameters* out);

void to_msg(const kite_msgs::TrackingLimits& in, cascade::TrackingLimitsMsg* out);
void to_idl(const cascade::TrackingLimitsMsg& in, kite_msgs::TrackingLimits* out);

// Allocates (slow topic).
void to_msg(const kite_msgs::ReferencePath& in, cascade::ReferencePathMsg* out);
void to_idl(const cascade::ReferencePathMsg& in, kite_msgs::ReferencePath* out);

// `path`: the reference the command was solved on (nullptr: u_opt carries the absolute
// plan; only when no path exists, i.e. the command is not valid anyway).
void to_idl(const cascade::HeadingCommandMsg& in, const planner::ReferencePath* path,
            kite_msgs::HeadingCommand* out);
void to_msg(const kite_msgs::HeadingCommand& in, const planner::ReferencePath* path, double ts,
            cascade::HeadingCommandMsg* out);

void to_msg(const kite_msgs::SteeringCommand& in, cascade::SteeringCommandMsg* out);
void to_idl(const cascade::SteeringCommandMsg& in, kite_msgs::SteeringCommand* out);
// The plan of the steering command `header` (steering/hold_plan); no allocation once the
// sequence is reserved (reserve_bounds).
void to_idl(const tracking::HoldPlan& in, const kite_msgs::Header& header,
            kite_msgs::HoldPlan* out);

// The simulator's truth as sim/truth (idl/sim_truth.idl): header.stamp_ns = `stamp_ns`
// (the sample's stamp on the system clock), header.seq = `seq` (the frame's sequence).
void to_idl(const sim::Truth& in, uint64_t stamp_ns, uint64_t seq, kite_msgs::SimTruth* out);

}  // namespace kite::svc

namespace kite::svc {

// The last two reference paths by version, so that a heading command solved on the path
// just replaced still converts exactly (u_opt <-> absolute plan). Setup reserves; add()
// allocates only if a path is longer than any before (slow topic).
class PathStore {
 public:
  void add(const kite_msgs::ReferencePath& p) {
    current_ = 1 - current_;
    to_msg(p, &slots_[current_]);
    valid_[current_] = true;
  }
  const cascade::ReferencePathMsg* latest() const {
    return valid_[current_] ? &slots_[current_] : nullptr;
  }
  // The path of this version, else the latest (nullptr when none).
  const planner::ReferencePath* find(std::uint32_t version) const {
    for (int i = 0; i < 2; ++i) {
      if (valid_[i] && slots_[i].version == version) return &slots_[i].path;
    }
    return valid_[current_] ? &slots_[current_].path : nullptr;
  }

 private:
  cascade::ReferencePathMsg slots_[2];
  bool valid_[2] = {false, false};
  int current_ = 0;
};

}  // namespace kite::svc
