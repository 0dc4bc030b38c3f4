// All kite_msgs types with their PubSubTypes, and the Writer/Reader aliases of every
// registry topic, so that a service writes
//
//   auto w = kite::dds::KiteStateWriter::create(participant, kite::dds::kKiteState);
//
// instead of spelling out both template arguments.
#pragma once

#include "dds/endpoint.hpp"
#include "kite_msgs/headerPubSubTypes.h"
#include "kite_msgs/heading_commandPubSubTypes.h"
#include "kite_msgs/healthPubSubTypes.h"
#include "kite_msgs/hold_planPubSubTypes.h"
#include "kite_msgs/kite_statePubSubTypes.h"
#include "kite_msgs/measurementPubSubTypes.h"
#include "kite_msgs/model_parametersPubSubTypes.h"
#include "kite_msgs/ownershipPubSubTypes.h"
#include "kite_msgs/reference_pathPubSubTypes.h"
#include "kite_msgs/sim_truthPubSubTypes.h"
#include "kite_msgs/steering_commandPubSubTypes.h"
#include "kite_msgs/tracking_limitsPubSubTypes.h"

namespace kite::dds {

using MeasurementWriter = Writer<kite_msgs::Measurement, kite_msgs::MeasurementPubSubType>;
using MeasurementReader = Reader<kite_msgs::Measurement, kite_msgs::MeasurementPubSubType>;
using KiteStateWriter = Writer<kite_msgs::KiteState, kite_msgs::KiteStatePubSubType>;
using KiteStateReader = Reader<kite_msgs::KiteState, kite_msgs::KiteStatePubSubType>;
using ModelParametersWriter =
    Writer<kite_msgs::ModelParameters, kite_msgs::ModelParametersPubSubType>;
using ModelParametersReader =
    Reader<kite_msgs::ModelParameters, kite_msgs::ModelParametersPubSubType>;
using ReferencePathWriter = Writer<kite_msgs::ReferencePath, kite_msgs::ReferencePathPubSubType>;
using ReferencePathReader = Reader<kite_msgs::ReferencePath, kite_msgs::ReferencePathPubSubType>;
using TrackingLimitsWriter = Writer<kite_msgs::TrackingLimits, kite_msgs::TrackingLimitsPubSubType>;
using TrackingLimitsReader = Reader<kite_msgs::TrackingLimits, kite_msgs::TrackingLimitsPubSubType>;
using HeadingCommandWriter = Writer<kite_msgs::HeadingCommand, kite_msgs::HeadingCommandPubSubType>;
using HeadingCommandReader = Reader<kite_msgs::HeadingCommand, kite_msgs::HeadingCommandPubSubType>;
using SteeringCommandWriter =
    Writer<kite_msgs::SteeringCommand, kite_msgs::SteeringCommandPubSubType>;
using SteeringCommandReader =
    Reader<kite_msgs::SteeringCommand, kite_msgs::SteeringCommandPubSubType>;
using HoldPlanWriter = Writer<kite_msgs::HoldPlan, kite_msgs::HoldPlanPubSubType>;
using HoldPlanReader = Reader<kite_msgs::HoldPlan, kite_msgs::HoldPlanPubSubType>;
using SimTruthWriter = Writer<kite_msgs::SimTruth, kite_msgs::SimTruthPubSubType>;
using SimTruthReader = Reader<kite_msgs::SimTruth, kite_msgs::SimTruthPubSubType>;
using HealthWriter = Writer<kite_msgs::Health, kite_msgs::HealthPubSubType>;
using HealthReader = Reader<kite_msgs::Health, kite_msgs::HealthPubSubType>;
using OwnershipWriter = Writer<kite_msgs::OwnershipRequest, kite_msgs::OwnershipRequestPubSubType>;
using OwnershipReader = Reader<kite_msgs::OwnershipRequest, kite_msgs::OwnershipRequestPubSubType>;

// Bounds of the IDL sequences. fastddsgen 2.3 does NOT enforce them when serialising:
// producers must stay within them (readers of a bounded type may drop larger samples).
inline constexpr std::size_t kMaxPathPoints = 4096;    // ReferencePath.points
inline constexpr std::size_t kMaxHorizon = 128;        // HeadingCommand sequences
inline constexpr std::size_t kMaxHealthTopics = 16;    // Health.deadlines
inline constexpr std::size_t kMaxHoldPlanPoints = 96;  // HoldPlan.delta

}  // namespace kite::dds
