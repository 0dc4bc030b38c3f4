// The two conversions at the ends of the hardware link, written once: the simulator's
// sensor sample to a frame (kite_sim, kite-fly) and a validated frame to the cascade's
// measurement message (sensor_acquisition, kite-fly). Units unchanged (SI, radians); the
// frame quantises the angles to encoder counts and the rest to float32
// (docs/hardware-link.md).
#pragma once

#include "cascade/messages.hpp"
#include "hwlink/frame.hpp"
#include "sim/kite_plant.hpp"

#include <cstdint>

namespace kite::hwlink {

// stamp_offset_ns: added to the sample's sim-time stamp (kite_sim: the sender's clock at
// start; kite-fly: 0).
Frame to_frame(const sim::SensorSample& s, std::uint64_t stamp_offset_ns = 0);

// header.stamp_ns = the sensor stamp, header.seq = header_seq (the receiver's count),
// frame_seq = the link's sequence number; every value valid.
void to_measurement(const Sample& s, std::uint64_t header_seq, cascade::MeasurementMsg* out);

}  // namespace kite::hwlink
