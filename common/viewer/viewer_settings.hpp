// Settings of kite-viewer (services/viewer): where its HTTP + WebSocket server listens and
// the per-client limits that keep a slow browser or Foxglove from costing the flight
// anything. One declaration of each key: bound by config::bind(..., ViewerSettings*)
// (common/config/system_config.cpp) from the `viewer` section of config/default.yaml.
//
// | key                        | unit     | range          | default   |
// |----------------------------|----------|----------------|-----------|
// | viewer.address             | IPv4     | unicast, local | 127.0.0.1 |
// | viewer.port                | -        | 1024..65535    | 8765      |
// | viewer.max_clients         | clients  | 1..64          | 16        |
// | viewer.queue_messages      | messages | 8..100000      | 512       |
// | viewer.queue_bytes         | bytes    | 64 KiB..256 MiB| 4 MiB     |
// | viewer.stall_timeout_s     | s        | 0.5..600       | 5         |
// | viewer.max_request_bytes   | bytes    | 256..1 MiB     | 65536     |
// | viewer.json_rate_hz        | Hz       | 1..1000        | 50        |
//
// Another address than loopback only by explicit config; an address that is not one of
// this host's is refused by the service before any DDS entity exists (is_local_address).
#pragma once

#include <cstdint>
#include <string>

namespace kite::viewer {

// The allowed ranges, used by the config binder and by validate() alike.
struct ViewerLimits {
  static constexpr int kPortMin = 1024, kPortMax = 65535;
  static constexpr int kClientsMin = 1, kClientsMax = 64;
  static constexpr int kQueueMessagesMin = 8, kQueueMessagesMax = 100000;
  static constexpr int64_t kQueueBytesMin = 64 << 10, kQueueBytesMax = int64_t{256} << 20;
  static constexpr double kStallMin = 0.5, kStallMax = 600.0;
  static constexpr int64_t kRequestMin = 256, kRequestMax = 1 << 20;
  static constexpr double kJsonRateMin = 1.0, kJsonRateMax = 1000.0;
};

struct ViewerSettings {
  std::string address = "127.0.0.1";  // [IPv4] listening address of HTTP and WebSocket
  uint16_t port = 8765;               // [-] TCP port (Foxglove's default)
  int max_clients = 16;               // [clients] WebSocket sessions at once; more get HTTP 503
  // Per-client send queue. When a client reads slower than the data arrives, the oldest
  // queued messages of the periodic topics are dropped (decimation); a client whose
  // pending write has not completed for stall_timeout_s is disconnected.
  int queue_messages = 512;           // [messages]
  int64_t queue_bytes = 4 << 20;      // [bytes]
  double stall_timeout_s = 5.0;       // [s]
  int64_t max_request_bytes = 65536;  // [bytes] largest HTTP request / WebSocket message read
  double json_rate_hz = 50.0;         // [Hz] the json/* twins of the 100 Hz topics, at most

  // "" when valid, else the first problem naming the key.
  std::string validate() const;
};

// A dotted-quad unicast IPv4 address (no 0.0.0.0, multicast, broadcast or host names).
bool is_unicast_ipv4(const std::string& a);

}  // namespace kite::viewer

namespace kite::viewer {

// True if `a` is an IPv4 address of one of this host's interfaces (getifaddrs), i.e. one a
// server can bind to. Reads the host's state: called by the service, not by a core.
bool is_local_address(const std::string& a);

}  // namespace kite::viewer
