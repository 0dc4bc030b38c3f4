// The send queue of one viewer client: what the server thread has for a WebSocket
// session and the session has not written yet. Bounded in messages and bytes; it never
// makes anyone wait (DESIGN rule: a slow client never slows the flight):
// - a periodic-topic sample (droppable) that does not fit evicts the oldest queued
//   droppable message: a slow reader is decimated and still sees the newest data;
// - control messages (serverInfo, advertise, status) and the samples of the config
//   topics (reference path, limits, parameters, health) are not dropped; if they alone
//   overflow twice the bounds the client is to be disconnected (kOverflow);
// - a write that has been pending longer than the stall timeout marks the client stalled:
//   the server closes it (a client that connects and never reads).
// Pure: times are given by the caller (steady clock, ns). Not thread-safe: the server
// thread owns it.
#pragma once

#include "viewer/foxglove.hpp"

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

namespace kite::viewer {

struct Outgoing {
  std::shared_ptr<const std::string> payload;   // shared by every client it goes to
  uint8_t prefix[kMessageDataPrefixSize] = {};  // Message Data header when binary
  bool binary = false;                          // binary Message Data, else a text frame
  bool droppable = false;                       // a periodic sample: may be decimated
  size_t bytes() const {
    return (payload ? payload->size() : 0) + (binary ? kMessageDataPrefixSize : 0);
  }
};

class ClientQueue {
 public:
  enum class Push { kQueued, kEvictedOld, kDroppedNew, kOverflow };

  ClientQueue(size_t max_messages, size_t max_bytes)
      : max_messages_(max_messages), max_bytes_(max_bytes) {}

  Push push(Outgoing m);
  bool empty() const { return q_.empty(); }
  size_t size() const { return q_.size(); }
  size_t bytes() const { return bytes_; }
  // Moves the front out (the caller keeps it alive while it is written).
  Outgoing pop();

  uint64_t dropped() const { return dropped_; }
  uint64_t queued_total() const { return queued_total_; }

  // Stall detection of the one write in flight.
  void write_started(uint64_t now_ns) {
    in_flight_ = true;
    write_start_ns_ = now_ns;
  }
  void write_done() { in_flight_ = false; }
  bool stalled(uint64_t now_ns, uint64_t timeout_ns) const {
    // A write started after `now_ns` (the caller's clock reading is older) is not late.
    return in_flight_ && now_ns > write_start_ns_ && now_ns - write_start_ns_ > timeout_ns;
  }

 private:
  bool fits(size_t extra_bytes) const {
    return q_.size() + 1 <= max_messages_ && bytes_ + extra_bytes <= max_bytes_;
  }
  size_t max_messages_;
  size_t max_bytes_;
  std::deque<Outgoing> q_;
  size_t bytes_ = 0;
  uint64_t dropped_ = 0;
  uint64_t queued_total_ = 0;
  bool in_flight_ = false;
  uint64_t write_start_ns_ = 0;
};

}  // namespace kite::viewer
