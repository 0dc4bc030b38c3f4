#include "hwlink/convert.hpp"

namespace kite::hwlink {

Frame to_frame(const sim::SensorSample& s, std::uint64_t stamp_offset_ns) {
  Frame f;
  f.seq = s.sequence;
  f.stamp_ns = stamp_offset_ns + static_cast<std::uint64_t>(s.stamp_ns);
  f.elevation_counts = angle_to_counts(s.theta_rad);
  f.azimuth_counts = angle_to_counts(s.phi_rad);
  f.line_length_m = static_cast<float>(s.r_m);
  f.line_force_n = static_cast<float>(s.force_n);
  f.reel_speed_mps = static_cast<float>(s.reel_speed_mps);
  return f;
}

void to_measurement(const Sample& s, std::uint64_t header_seq, cascade::MeasurementMsg* out) {
  out->header.stamp_ns = s.stamp_ns;
  out->header.seq = header_seq;
  out->frame_seq = s.seq;
  out->theta = s.elevation_rad;
  out->phi = s.azimuth_rad;
  out->r = s.line_length_m;
  out->line_force = s.line_force_n;
  out->reel_speed = s.reel_speed_mps;
  out->theta_valid = out->phi_valid = out->r_valid = out->line_force_valid = out->reel_speed_valid =
      true;
}

}  // namespace kite::hwlink
