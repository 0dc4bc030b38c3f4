// Header stamping for service shells (never inside a core: cores take stamps from the
// samples they are given, DESIGN.md rule 2).
//
// Clock: CLOCK_REALTIME in ns, the same clock in every process and, with PTP/NTP, on
// every host, so one-way latency = receive now_ns() - header.publish_stamp_ns.
//
//   kite_msgs::KiteState out;
//   kite::dds::derive_header(out.header(), meas.header());  // stamp_ns and seq of the input
//   writer->write(out);                                     // sets publish_stamp_ns
#pragma once

#include "kite_msgs/header.h"

#include <cstdint>

namespace kite::dds {

// [ns] CLOCK_REALTIME now.
uint64_t now_ns();

// out.stamp_ns / out.seq := in's (the measurement the output derives from).
inline void derive_header(kite_msgs::Header& out, const kite_msgs::Header& in) {
  out.stamp_ns(in.stamp_ns());
  out.seq(in.seq());
}

// publish_stamp_ns := now_ns().
inline void stamp_publish(kite_msgs::Header& h) { h.publish_stamp_ns(now_ns()); }

}  // namespace kite::dds
