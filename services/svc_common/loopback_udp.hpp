// The hardware-link socket pair on loopback (docs/hardware-link.md): the sender of
// kite_sim and the receiver of sensor_acquisition. Both are bound to 127.0.0.1 before the
// first datagram, so that no UDP socket of the project is ever on 0.0.0.0 (a sendto on an
// unbound socket would bind it there).
#pragma once

#include <netinet/in.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace kite::svc {

class LoopbackUdpSender {
 public:
  LoopbackUdpSender() = default;
  LoopbackUdpSender(const LoopbackUdpSender&) = delete;
  LoopbackUdpSender& operator=(const LoopbackUdpSender&) = delete;
  ~LoopbackUdpSender() { close(); }
  // Bound to 127.0.0.1 (ephemeral port), sending to 127.0.0.1:`port`. Empty if fine.
  std::string open(int port);
  // Best effort, as the link itself (a lost datagram is a lost frame).
  void send(const uint8_t* data, size_t n) const;
  void close();

 private:
  int fd_ = -1;
  sockaddr_in dest_{};
};

class LoopbackUdpReceiver {
 public:
  LoopbackUdpReceiver() = default;
  LoopbackUdpReceiver(const LoopbackUdpReceiver&) = delete;
  LoopbackUdpReceiver& operator=(const LoopbackUdpReceiver&) = delete;
  ~LoopbackUdpReceiver() { close(); }
  // Non-blocking, bound to 127.0.0.1:`port`. Empty if fine, else the error naming the port.
  std::string open(int port);
  // Waits up to `timeout_ms` for a datagram; true if one is ready (or an error woke it).
  bool wait(int timeout_ms) const;
  // One datagram into `buf` (truncated to `size`): its length, or -1 when none is ready.
  long receive(uint8_t* buf, size_t size) const;
  void close();

 private:
  int fd_ = -1;
};

}  // namespace kite::svc
